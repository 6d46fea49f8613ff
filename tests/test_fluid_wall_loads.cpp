// The wall loads (fluid/wall_loads.hpp): the reaction at each wall node of one hand-built
// triangle, two wall nodes and one particle.
#include <gtest/gtest.h>

#include <cmath>

#include "fluid/wall_loads.hpp"
#include "fluid_fixtures.hpp"

using namespace gannet::fluid;
using namespace gannet::fluid::fixtures;

namespace {

constexpr double kL = 0.002, kHeight = 0.001;  // m: the wall segment and the particle's height

// Particle 0 at (L/2, H) over wall nodes 1 and 2 at (0, 0) and (L, 0): one counter-clockwise
// triangle {1, 2, 0} of area A = L H / 2.
struct Triangle {
  Mesh mesh;
  NodalFields f = [] {
    NodalFields n;
    n.x = {0.5 * kL, 0.0, kL}, n.y = {kHeight, 0.0, 0.0}, n.un = {0.0, 0.0, 0.0};
    n.vn = {0.0, 0.0, 0.0};
    return n;
  }();
  WallLoads loads;
  Triangle() {
    mesh.particle_count = 1, mesh.wall_count = 2;
    mesh.triangles = {{1, 2, 0}};
    mesh.in_element.assign(3, 1);
    loads.fx.assign(2, 0.0);
  }
};

ElementParams params() {
  return ElementParams{kRho, 1e-3, 0.0, 0.0, 1.0, 1e-4};
}

}  // namespace

// A uniform pressure p0 at rest: the momentum rows' residual is -(div w, p0) = -p0 A grad N_a,
// so the load at wall node a is p0 A grad N_a: at (0, 0), p0/2 (-H, -L/2); at (L, 0),
// p0/2 (H, -L/2). The nodes are wet and report p0. Reference: that closed form; tolerance
// 1e-12 relative.
TEST(FluidWallLoads, UniformPressureGivesTheGalerkinReactions) {
  Triangle T;
  const double p0 = 1e4;  // Pa
  const std::vector<double> zero(3, 0.0), p(3, p0);
  compute_loads(T.mesh, T.f, params(), zero, zero, p, 0, T.loads);
  const double scale = p0 * kL;
  EXPECT_NEAR(T.loads.fx[0], -0.5 * p0 * kHeight, 1e-12 * scale);
  EXPECT_NEAR(T.loads.fy[0], -0.25 * p0 * kL, 1e-12 * scale);
  EXPECT_NEAR(T.loads.fx[1], 0.5 * p0 * kHeight, 1e-12 * scale);
  EXPECT_NEAR(T.loads.fy[1], -0.25 * p0 * kL, 1e-12 * scale);
  EXPECT_EQ(T.loads.wet, (std::vector<char>{1, 1}));
  EXPECT_EQ(T.loads.p, (std::vector<double>{p0, p0}));
}

// A uniform velocity change U over dt, no pressure: only the lumped mass acts (a uniform
// velocity has no strain), and each wall node feels -rho (A/3) U / dt. Reference: that closed
// form; tolerance 1e-12 relative.
TEST(FluidWallLoads, UniformAccelerationGivesTheLumpedInertia) {
  Triangle T;
  const double U = 2.0;  // m/s, along x, from rest
  const std::vector<double> ux(3, U), zero(3, 0.0);
  compute_loads(T.mesh, T.f, params(), ux, zero, zero, 0, T.loads);
  const double A = 0.5 * kL * kHeight, expected = -kRho * A / 3.0 * U / params().dt;
  for (int j = 0; j < 2; ++j) {
    EXPECT_NEAR(T.loads.fx[j], expected, 1e-12 * std::abs(expected)) << j;
    EXPECT_NEAR(T.loads.fy[j], 0.0, 1e-12 * std::abs(expected)) << j;
  }
}

// A wall node in no element is dry: no load, p = 0.
TEST(FluidWallLoads, DryNodeHasNoLoad) {
  Triangle T;
  T.mesh.triangles.clear();
  T.mesh.in_element = {1, 0, 0};
  const std::vector<double> zero(3, 0.0), p(3, 5.0);
  compute_loads(T.mesh, T.f, params(), zero, zero, p, 0, T.loads);
  EXPECT_EQ(T.loads.fx, (std::vector<double>{0.0, 0.0}));
  EXPECT_EQ(T.loads.wet, (std::vector<char>{0, 0}));
  EXPECT_EQ(T.loads.p, (std::vector<double>{0.0, 0.0}));
}
