// Particle quality control (fluid/particle_quality.hpp): the add and remove rules on meshes
// built over hand-placed lattices of particles, and what they do with the reference volumes.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "fluid/mesh.hpp"
#include "fluid/particle_quality.hpp"
#include "fluid/volume_correction.hpp"
#include "fluid_fixtures.hpp"

using namespace gannet::fluid;
using namespace gannet::fluid::fixtures;

namespace {

constexpr double kH = 0.001;  // m

Mesh mesh_of(const Particles& P, const WallNodes& w = WallNodes{}) {
  return build_mesh(P.x, P.y, w.x, w.y, w.segments, MeshParams{kH, 1.2, 0.4});
}

// Water at spacing kH whose particle additions are off (omega so large that no element or edge
// is too large), unless a test asks for them.
FluidDef no_additions() {
  FluidDef def = water(kH, 1.0);
  def.omega = 100.0;
  return def;
}

// Gives every particle its share of the mesh as its reference volume.
void set_shares(Particles& P, const Mesh& mesh, const WallNodes& w = WallNodes{}) {
  P.volume = owned_volumes(mesh, P.x, P.y, w.x, w.y);
}

// The index of the particle at (x, y), or -1.
int find(const Particles& P, double x, double y) {
  for (std::size_t i = 0; i < P.size(); ++i)
    if (std::abs(P.x[i] - x) < 1e-12 && std::abs(P.y[i] - y) < 1e-12) return static_cast<int>(i);
  return -1;
}

}  // namespace

// Of an interior and a free-surface particle closer than gamma h (0.4 h < 0.5 h), the interior one
// goes and the free-surface one keeps its place and takes the other's volume. Exact: one removed,
// the kept particle unmoved, its volume the sum of both (one addition).
TEST(FluidParticleQuality, CloseInteriorParticleGoesTheSurfaceOneStays) {
  Particles P = block(6, 6, kH, 0.0, 0.0);
  const int surface = find(P, 2 * kH, 0.0), interior = find(P, 2 * kH, kH);
  P.y[interior] = 0.4 * kH;
  const Mesh mesh = mesh_of(P);
  ASSERT_TRUE(mesh.free_surface[surface]);
  ASSERT_FALSE(mesh.free_surface[interior]);
  set_shares(P, mesh);
  const double volume = total(P.volume), merged = P.volume[surface] + P.volume[interior];
  const ParticleChanges c = improve_particles(P, mesh, WallNodes{}, no_additions());
  EXPECT_EQ(c.removed, 1);
  EXPECT_EQ(c.added, 0);
  EXPECT_EQ(c.at_wall, 0);
  ASSERT_EQ(P.size(), 35u);
  const int kept = find(P, 2 * kH, 0.0);
  ASSERT_GE(kept, 0);
  EXPECT_EQ(P.volume[kept], merged);
  EXPECT_NEAR(total(P.volume), volume, 1e-12 * volume);  // round-off of the sum's order
}

// Two free-surface particles closer than gamma h merge into one at their volume-weighted
// centroid, with the sum of the masses they carry and their mass-weighted velocity: the pair's
// volume, first moment, mass and momentum are kept. Reference: those sums and weighted means,
// to 1e-15 m and 1e-14 relative (round-off).
TEST(FluidParticleQuality, CloseSurfaceParticlesMergeKeepingVolumeAndMomentum) {
  Particles P = block(6, 6, kH, 0.0, 0.0);
  const int a = find(P, kH, 0.0), b = find(P, 2 * kH, 0.0);
  P.x[b] = 1.4 * kH;
  P.vx[a] = 1.0, P.vx[b] = 3.0, P.vy[b] = -2.0;
  const Mesh mesh = mesh_of(P);
  ASSERT_TRUE(mesh.free_surface[a] && mesh.free_surface[b]);
  set_shares(P, mesh);
  const double va = P.volume[a], vb = P.volume[b], merged = va + vb;
  // The masses they carry from the last step are not in proportion to their volumes.
  const double ma = 1.1 * kRho * va, mb = 0.8 * kRho * vb;  // kg/m
  P.mass[a] = ma, P.mass[b] = mb;
  const double x = (va * kH + vb * 1.4 * kH) / merged;
  const double px = ma * 1.0 + mb * 3.0, py = mb * -2.0;  // momentum, N s/m
  const ParticleChanges c = improve_particles(P, mesh, WallNodes{}, no_additions());
  EXPECT_EQ(c.removed, 1);
  ASSERT_EQ(P.size(), 35u);
  const int kept = std::min(a, b);  // the other is removed
  EXPECT_NEAR(P.x[kept], x, 1e-15);
  EXPECT_NEAR(P.y[kept], 0.0, 1e-15);
  EXPECT_EQ(P.volume[kept], merged);
  EXPECT_EQ(P.mass[kept], ma + mb);
  EXPECT_NEAR(P.mass[kept] * P.vx[kept], px, 1e-14 * std::abs(px));
  EXPECT_NEAR(P.mass[kept] * P.vy[kept], py, 1e-14 * std::abs(py));
}

// A mirror-symmetric lattice stays symmetric through particle quality: the two mirror images of
// a close pair merge into mirror images, whatever the particles' order. Reference: the
// mirror image of every particle, to 1e-15 m.
TEST(FluidParticleQuality, CloseMirrorPairsMergeIntoMirrorImages) {
  Particles P = block(7, 6, kH, -3.0 * kH, 0.0);  // columns at -3h .. 3h
  const int left = find(P, -2.0 * kH, 2.0 * kH), right = find(P, 2.0 * kH, 2.0 * kH);
  P.x[left] = -1.45 * kH, P.x[right] = 1.45 * kH;  // each 0.45 h from its neighbour nearer the axis
  P.vx[left] = -1.0, P.vx[right] = 1.0;
  const Mesh mesh = mesh_of(P);
  set_shares(P, mesh);
  improve_particles(P, mesh, WallNodes{}, no_additions());
  ASSERT_EQ(P.size(), 40u);
  for (std::size_t i = 0; i < P.size(); ++i) {
    double nearest = 1.0;
    for (std::size_t j = 0; j < P.size(); ++j)
      nearest = std::min(nearest, std::hypot(P.x[j] + P.x[i], P.y[j] - P.y[i]));
    EXPECT_LT(nearest, 1e-15) << i;
  }
}

// An element larger than (1 + omega) h^2 / 2 (an equilateral triangle of side 1.45 h, of area
// 0.910 h^2 > 0.75 h^2; its edges are under (1 + omega) h) gets a particle at its centroid, with
// the mean velocity, pressure and dilatation of its corners. Splitting the triangle at its
// centroid cuts each corner's share from A/3 to 2A/9, so each gives A/9 of its volume (its
// volume equals its share here) and the new particle holds A/3: the total is unchanged.
// Reference: those fractions of A; tolerance 1e-12 relative.
TEST(FluidParticleQuality, LargeElementGetsAParticleAtItsCentroid) {
  const double s = 1.45 * kH;
  Particles P;
  P.push_back(0.0, 0.0, 1.0, 0.0, 30.0);
  P.push_back(s, 0.0, 2.0, 0.0, 60.0);
  P.push_back(0.5 * s, 0.5 * std::sqrt(3.0) * s, 3.0, 3.0, 90.0);
  P.dilatation = {1e-4, 1e-4, 1e-4};
  const Mesh mesh = mesh_of(P);
  ASSERT_EQ(mesh.triangles.size(), 1u);
  set_shares(P, mesh);
  const double A = mesh_area(mesh, P.x, P.y, {}, {});
  FluidDef def = water(kH, 1.0);
  def.omega = 0.5;
  const ParticleChanges c = improve_particles(P, mesh, WallNodes{}, def);
  EXPECT_EQ(c.added, 1);
  EXPECT_EQ(c.removed, 0);
  ASSERT_EQ(P.size(), 4u);
  EXPECT_NEAR(P.x[3], 0.5 * s, 1e-15);
  EXPECT_NEAR(P.y[3], std::sqrt(3.0) / 6.0 * s, 1e-15);
  EXPECT_NEAR(P.vx[3], 2.0, 1e-15);
  EXPECT_NEAR(P.vy[3], 1.0, 1e-15);
  EXPECT_NEAR(P.p[3], 60.0, 1e-12);
  EXPECT_EQ(P.dilatation[3], 1e-4);
  EXPECT_NEAR(P.volume[3], A / 3.0, 1e-12 * A);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(P.volume[k], 2.0 * A / 9.0, 1e-12 * A) << k;
  EXPECT_NEAR(total(P.volume), A, 1e-12 * A);
}

// A hand-built mesh over a no-slip wall along y = 0 (wall nodes 4, 5, 6 at x = 0, h, 2h) and
// four particles: 0 at (h/2, 0.05 h), under the clearance kWallClearance h = 0.1 h, and 1, 2, 3
// at 0.9 h above the wall nodes. Particle 0 alone is removed, at the wall, and its reference
// volume goes to the particles it shared triangles with, an equal part per triangle and
// particle: 1 and 2 share two triangles with it each, so each takes half. So does its mass
// (fluid/momentum.hpp), with its momentum: the receivers' velocity becomes the mass-weighted
// mean. Exact counts; the volumes, masses and velocities to 4 ulps (EXPECT_DOUBLE_EQ: the
// round-off of one sum).
TEST(FluidParticleQuality, ParticleAtTheWallIsRemovedAndItsVolumeHandedOn) {
  Particles P;
  P.push_back(0.5 * kH, 0.05 * kH, 0.0, 0.0);
  for (double x : {0.0, kH, 2 * kH}) P.push_back(x, 0.9 * kH, 0.0, 0.0);
  P.volume = {1.0 * kH * kH, 2.0 * kH * kH, 3.0 * kH * kH, 4.0 * kH * kH};
  P.mass = {1e-3, 2e-3, 3e-3, 4e-3};  // kg/m
  P.vy = {-4.0, -1.0, -1.0, -1.0};    // m/s: the removed one runs into the wall
  const WallNodes walls = polyline({{0.0, 0.0}, {2 * kH, 0.0}}, kH);
  ASSERT_EQ(walls.size(), 3u);
  Mesh mesh;
  mesh.particle_count = 4, mesh.wall_count = 3;
  mesh.triangles = {{4, 5, 0}, {4, 0, 1}, {0, 5, 2}, {0, 2, 1}, {5, 6, 3}, {5, 3, 2}};
  mesh.free_surface.assign(7, 0), mesh.in_element.assign(7, 1);

  std::vector<char> keep(P.size(), 1);
  EXPECT_EQ(remove_at_wall(P, mesh, walls, kWallClearance * kH, keep), 1);
  EXPECT_EQ(keep, (std::vector<char>{0, 1, 1, 1}));
  std::vector<char> wider(P.size(), 1);  // the free-slip clearance, 0.4 h, removes no more here
  EXPECT_EQ(remove_at_wall(P, mesh, walls, kSlipWallClearance * kH, wider), 1);

  const ParticleChanges c = improve_particles(P, mesh, walls, no_additions());
  EXPECT_EQ(c.at_wall, 1);
  EXPECT_EQ(c.removed, 1);
  EXPECT_EQ(c.added, 0);
  ASSERT_EQ(P.size(), 3u);
  EXPECT_EQ(P.y, (std::vector<double>{0.9 * kH, 0.9 * kH, 0.9 * kH}));
  const std::array<double, 3> expected{2.5 * kH * kH, 3.5 * kH * kH, 4.0 * kH * kH};
  for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(P.volume[k], expected[k]) << k;
  // Its mass goes the same way, and its momentum with it: the receivers slow down.
  const std::array<double, 3> mass{2.5e-3, 3.5e-3, 4e-3}, vy{-1.6, -(3e-3 + 2e-3) / 3.5e-3, -1.0};
  for (int k = 0; k < 3; ++k) {
    EXPECT_DOUBLE_EQ(P.mass[k], mass[k]) << k;
    EXPECT_DOUBLE_EQ(P.vy[k], vy[k]) << k;
  }
}

// Above a convex corner of a wall no segment's strip holds a particle, so a particle straight
// above the apex of a roof-shaped wall, 0.05 h from it, is caught by its distance to the wall
// node; one 0.5 h above is not. Exact counts.
TEST(FluidParticleQuality, ParticleAboveAConvexCornerIsRemoved) {
  Particles P;
  P.push_back(0.0, 0.05 * kH, 0.0, 0.0);
  P.push_back(0.0, 0.5 * kH, 0.0, 0.0);
  const WallNodes walls = polyline({{-kH, -0.5 * kH}, {0.0, 0.0}, {kH, -0.5 * kH}}, 2 * kH);
  ASSERT_EQ(walls.size(), 3u);
  Mesh mesh;
  mesh.particle_count = 2, mesh.wall_count = 3;
  mesh.triangles = {{2, 3, 0}, {3, 4, 0}, {2, 0, 1}, {0, 4, 1}};
  mesh.free_surface.assign(5, 0), mesh.in_element.assign(5, 1);
  std::vector<char> keep(P.size(), 1);
  EXPECT_EQ(remove_at_wall(P, mesh, walls, kWallClearance * kH, keep), 1);
  EXPECT_EQ(keep, (std::vector<char>{0, 1}));
}

// Particles outside the domain box go, the others stay in order. Exact.
TEST(FluidParticleQuality, OutsideTheBoxIsRemoved) {
  Particles P;
  for (double x : {-2.0, -0.5, 0.0, 0.5, 1.5}) P.push_back(x, 0.0, 0.0, 0.0);
  EXPECT_EQ(remove_outside(P, gannet::Box{{-1.0, -1.0}, {1.0, 1.0}}), 2);
  EXPECT_EQ(P.x, (std::vector<double>{-0.5, 0.0, 0.5}));
}
