// The volume bookkeeping and the mass correction (fluid/volume_correction.hpp) on meshes built
// over hand-placed blocks of particles.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "fluid/mesh.hpp"
#include "fluid/volume_correction.hpp"
#include "fluid_fixtures.hpp"

using namespace gannet::fluid;
using namespace gannet::fluid::fixtures;

namespace {

constexpr double kH = 0.001;  // m

Mesh mesh_of(const Particles& P) {
  return build_mesh(P.x, P.y, {}, {}, {}, MeshParams{kH, 1.2, 0.4});
}

// Appends the particles of Q to P.
void append(Particles& P, const Particles& Q) {
  for (std::size_t i = 0; i < Q.size(); ++i) P.push_back(Q.x[i], Q.y[i], Q.vx[i], Q.vy[i]);
}

// The reference volume and the area of each fragment, m^2.
std::vector<double> by_fragment(const Mesh& mesh, const std::vector<double>& v) {
  std::vector<double> out(mesh.fragment_count, 0.0);
  for (std::size_t i = 0; i < v.size(); ++i)
    if (mesh.fragment[i] >= 0) out[mesh.fragment[i]] += v[i];
  return out;
}

}  // namespace

// The shares of a block's particles add up to its area, (nx - 1)(ny - 1) h^2, and so do the
// lumped nodal areas. Reference: the block's area; tolerance 1e-12 relative (round-off).
TEST(FluidVolumeCorrection, SharesAddUpToTheArea) {
  const Particles P = block(8, 6, kH, 0.0, 0.0);
  const Mesh mesh = mesh_of(P);
  const double area = 7 * 5 * kH * kH;
  EXPECT_NEAR(mesh_area(mesh, P.x, P.y, {}, {}), area, 1e-12 * area);
  EXPECT_NEAR(total(owned_volumes(mesh, P.x, P.y, {}, {})), area, 1e-12 * area);
  EXPECT_NEAR(total(nodal_areas(P, mesh, WallNodes{}, kH)), area, 1e-12 * area);
}

// A body whose reference volumes exceed its area A by a fraction d: the target rate is
// clamp(-beta (A - V) / A, +-kMaxVolumeCorrection) = clamp(beta d), the rate moves from the
// last one (0) by kCorrectionSmoothing towards it, the particles carry the rate as their
// dilatation, and the elements' area changes add up to rate * A. Reference: those formulas;
// tolerance 1e-12 relative (round-off of the sums over the fragment).
TEST(FluidVolumeCorrection, RatesCorrectAKnownDeficit) {
  const double beta = 0.2;
  for (const double d : {0.01, -0.005, 0.1}) {  // the last one is clamped
    Particles P = block(10, 10, kH, 0.0, 0.0);
    const Mesh mesh = mesh_of(P);
    const std::vector<double> owned = owned_volumes(mesh, P.x, P.y, {}, {});
    const double A = total(owned);
    for (std::size_t i = 0; i < P.size(); ++i) P.volume[i] = owned[i] * (1.0 + d);
    const double V = total(P.volume);
    const std::vector<double> change =
        volume_corrections(P, mesh, WallNodes{}, beta, fragments_by_id(P, mesh));
    const double target =
        std::clamp(-beta * (A - V) / A, -kMaxVolumeCorrection, kMaxVolumeCorrection);
    const double rate = kCorrectionSmoothing * target;
    SCOPED_TRACE(d);
    ASSERT_EQ(change.size(), mesh.triangles.size());
    EXPECT_NEAR(total(change), rate * A, 1e-12 * std::abs(rate * A));
    for (double s : P.dilatation) EXPECT_NEAR(s, rate, 1e-12 * std::abs(rate));
    EXPECT_NEAR(total(P.volume), V, 1e-12 * V);  // one body, no spray: the volumes stay
  }
  // No correction (beta = 0): no area change.
  Particles P = block(4, 4, kH, 0.0, 0.0);
  const Mesh mesh = mesh_of(P);
  for (double& v : P.volume) v = kH * kH;
  for (double c : volume_corrections(P, mesh, WallNodes{}, 0.0, {})) EXPECT_EQ(c, 0.0);
}

// A correction already under way (the particles' dilatation s0) moves on towards the target by
// kCorrectionSmoothing: rate = s0 + kCorrectionSmoothing (target - s0). Tolerance 1e-12 relative.
TEST(FluidVolumeCorrection, RateIsSmoothedFromTheLastOne) {
  Particles P = block(10, 10, kH, 0.0, 0.0);
  const Mesh mesh = mesh_of(P);
  const std::vector<double> owned = owned_volumes(mesh, P.x, P.y, {}, {});
  const double A = total(owned), s0 = 1e-3, beta = 0.5, d = 0.004;
  for (std::size_t i = 0; i < P.size(); ++i)
    P.volume[i] = owned[i] * (1.0 + d), P.dilatation[i] = s0;
  const double V = total(P.volume);
  const std::vector<double> change = volume_corrections(P, mesh, WallNodes{}, beta, {});
  const double target =
      std::clamp(-beta * (A - V) / A, -kMaxVolumeCorrection, kMaxVolumeCorrection);
  const double rate = s0 + kCorrectionSmoothing * (target - s0);
  EXPECT_NEAR(total(change), rate * A, 1e-12 * rate * A);
}

// Spray settling: a lone particle that left the domain (kInElement from the last step, in no
// element now) leaves its reference volume to the nearest body, and a spray fragment (3 x 3
// particles, fewer than kSprayParticles) whose reference volume is 1.5 times its area keeps its
// area and passes the rest on. The body gains both; the total is unchanged. Reference: those
// sums; tolerance 1e-12 relative.
TEST(FluidVolumeCorrection, SpraySettlesOnTheNearestBody) {
  Particles P = block(10, 10, kH, 0.0, 0.0);  // the body
  append(P, block(3, 3, kH, 20 * kH, 0.0));   // a spray fragment
  P.push_back(40 * kH, 0.0, 0.0, 0.0);        // a lone particle
  const Mesh mesh = mesh_of(P);
  ASSERT_EQ(mesh.fragment_count, 2);
  const std::size_t lone = P.size() - 1;
  ASSERT_EQ(mesh.fragment[lone], -1);
  const std::vector<double> owned = owned_volumes(mesh, P.x, P.y, {}, {});
  const int body = mesh.fragment[0], spray = mesh.fragment[100];
  for (std::size_t i = 0; i < P.size(); ++i)
    P.volume[i] = mesh.fragment[i] == spray ? 1.5 * owned[i] : owned[i];
  P.volume[lone] = kH * kH;
  P.flags[lone] = kInElement;
  const double before = total(P.volume);
  const std::vector<double> area = by_fragment(mesh, owned);

  settle_spray_volumes(P, mesh, owned);
  const std::vector<double> reference = by_fragment(mesh, P.volume);
  EXPECT_EQ(P.volume[lone], 0.0);
  EXPECT_NEAR(reference[spray], area[spray], 1e-12 * area[spray]);
  EXPECT_NEAR(reference[body], area[body] + kH * kH + 0.5 * area[spray], 1e-12 * area[body]);
  EXPECT_NEAR(total(P.volume), before, 1e-12 * before);
}

// Sharing at a split: two bodies (10 x 10 and 8 x 6 particles) that were one fragment of the
// last mesh, with reference volumes 1.2 and 0.9 times their areas, share their total in
// proportion to their areas. Reference: V_f = (V_1 + V_2) A_f / (A_1 + A_2); tolerance 1e-12
// relative.
TEST(FluidVolumeCorrection, SplitSharesTheVolumeByArea) {
  Particles P = block(10, 10, kH, 0.0, 0.0);
  append(P, block(8, 6, kH, 15 * kH, 0.0));
  const Mesh mesh = mesh_of(P);
  ASSERT_EQ(mesh.fragment_count, 2);
  const std::vector<double> owned = owned_volumes(mesh, P.x, P.y, {}, {});
  const int first = mesh.fragment[0];
  for (std::size_t i = 0; i < P.size(); ++i)
    P.volume[i] = owned[i] * (mesh.fragment[i] == first ? 1.2 : 0.9);
  FragmentsById previous;
  for (std::size_t i = 0; i < P.size(); ++i) previous.emplace(P.id[i], 0);  // one parent
  const double before = total(P.volume);
  const std::vector<double> area = by_fragment(mesh, owned);

  share_volume_at_splits(P, mesh, owned, previous);
  const std::vector<double> reference = by_fragment(mesh, P.volume);
  for (int f = 0; f < 2; ++f)
    EXPECT_NEAR(reference[f], before * area[f] / (area[0] + area[1]), 1e-12 * before) << f;
  EXPECT_NEAR(total(P.volume), before, 1e-12 * before);

  // Two bodies that come from two fragments of the last mesh keep their own volumes. Exact.
  for (std::size_t i = 0; i < P.size(); ++i) previous[P.id[i]] = mesh.fragment[i];
  for (std::size_t i = 0; i < P.size(); ++i) P.volume[i] *= 1.0 + 0.1 * (mesh.fragment[i] == first);
  const std::vector<double> uneven = P.volume;
  share_volume_at_splits(P, mesh, owned, previous);
  EXPECT_EQ(P.volume, uneven);
}

// Particles without a reference volume (< 0) get their share of the mesh, or h^2 outside it;
// the others keep theirs. Exact (the same sums).
TEST(FluidVolumeCorrection, MissingVolumesAreTheShares) {
  Particles P = block(5, 5, kH, 0.0, 0.0);
  P.push_back(30 * kH, 0.0, 0.0, 0.0);  // outside every element
  const Mesh mesh = mesh_of(P);
  const std::vector<double> owned = owned_volumes(mesh, P.x, P.y, {}, {});
  P.volume[3] = 7.0;
  set_missing_volumes(P, mesh, WallNodes{}, kH);
  EXPECT_EQ(P.volume[3], 7.0);
  EXPECT_EQ(P.volume[0], owned[0]);
  EXPECT_EQ(P.volume[12], owned[12]);
  EXPECT_EQ(P.volume.back(), kH * kH);
  EXPECT_EQ(P.dilatation.size(), P.size());
}
