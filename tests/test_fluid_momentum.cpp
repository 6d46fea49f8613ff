// The momentum the particles carry between steps (fluid/momentum.hpp): the per-fragment shift of
// u^n, and a whole impact whose impulse on the wall and momentum left add up to the initial
// momentum.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/error.hpp"
#include "fluid/fluid_solver.hpp"
#include "fluid/momentum.hpp"
#include "fluid/volume_correction.hpp"
#include "fluid_fixtures.hpp"

using namespace gannet::fluid;
using namespace gannet::fluid::fixtures;

namespace {
constexpr double kH = 0.001;  // m
}  // namespace

// A block of 8 x 8 particles and, apart, a lone triangle of three (spray). Each particle carries a
// mass that is not its lumped mass on this mesh. The spray keeps its velocities, and with them
// the momentum of its lumped masses; the shift gives the block, with one velocity for all its
// particles, the momentum it carries and the spray's surplus. Reference: sum M v of all the
// particles, which the lumped masses then hold; 1e-12 relative.
TEST(FluidMomentum, ShiftGivesTheBulkItsCarriedMomentumAndTheSpraySurplus) {
  Particles P = block(8, 8, kH, 0.0, 0.0, 3.0, -1.0);
  for (double x : {0.02, 0.021}) P.push_back(x, 0.0, 5.0, 0.0);
  P.push_back(0.0205, 0.0008, 5.0, 0.0);
  for (std::size_t i = 0; i < P.size(); ++i) P.vx[i] += 0.1 * static_cast<double>(i % 5);
  const Mesh mesh = build_mesh(P.x, P.y, {}, {}, {}, MeshParams{kH, 1.2, 0.4});
  ASSERT_EQ(mesh.fragment_count, 2);
  const std::vector<double> m = lumped_masses(mesh, P.x, P.y, kRho);
  for (std::size_t i = 0; i < P.size(); ++i)
    P.mass[i] = m[i] * (1.0 + 0.01 * static_cast<double>(i % 7));
  NodalFields f;
  f.un.assign(P.size(), 0.0), f.vn.assign(P.size(), 0.0);
  const std::vector<int> to = surplus_destinations(P, mesh);
  const int bulk = mesh.fragment[0], spray = mesh.fragment[P.size() - 1];
  ASSERT_NE(bulk, spray);
  EXPECT_EQ(to[bulk], bulk);  // a body keeps its own
  EXPECT_EQ(to[spray], bulk);
  shift_to_carried_momentum(f, mesh, P, m, to);
  double carried_x = 0.0, carried_y = 0.0, held_x = 0.0, held_y = 0.0;
  double spray_surplus_x = 0.0;  // N s/m
  for (std::size_t i = 0; i < P.size(); ++i) {
    carried_x += P.mass[i] * P.vx[i], carried_y += P.mass[i] * P.vy[i];
    held_x += m[i] * f.un[i], held_y += m[i] * f.vn[i];
    if (mesh.fragment[i] != bulk) {
      EXPECT_EQ(f.un[i], P.vx[i]) << i;  // spray: no shift
      EXPECT_EQ(f.vn[i], P.vy[i]) << i;
      spray_surplus_x += (P.mass[i] - m[i]) * P.vx[i];
      continue;
    }
    EXPECT_NEAR(f.un[i] - P.vx[i], f.un[0] - P.vx[0], 1e-12) << i;  // one shift for all
  }
  EXPECT_GT(std::abs(spray_surplus_x), 1e-4 * std::abs(carried_x));  // the case tests the hand-off
  EXPECT_NEAR(held_x, carried_x, 1e-12 * std::abs(carried_x));
  EXPECT_NEAR(held_y, carried_y, 1e-12 * std::abs(carried_y));
}

// A block 15 h wide and 60 h tall hits a plate at 10 m/s and spreads over it, with particles added,
// removed and merged, and spray: the plate's impulse plus the fluid's momentum stays the initial
// momentum. Before the particles carried their masses, the remeshing lost 2-3% of it on an
// impact. Tolerance: 0.2% of rho A u0 at every step, vertically and horizontally (the block is
// symmetric and both horizontal terms are ~0). Since spray hands its surplus momentum to the
// nearest body, the vertical balance holds to 1e-6 (measured 4.1e-7; the horizontal one 4.1e-4).
TEST(FluidMomentum, ImpactImpulseAndMomentumLeftAddUpToTheInitialMomentum) {
  const double u0 = 10.0, dt = kH / (3 * u0);
  FluidSolver fluid(water(kH, u0), block(16, 61, kH, -0.0075, kH, 0.0, -u0));
  const WallNodes walls = polyline({{-0.1, 0.0}, {0.1, 0.0}}, kH);
  fluid.initialize(walls);
  const double p0 = fluid.momentum().y;  // N s/m, negative: downwards
  ASSERT_NEAR(p0, -kRho * fluid.area() * u0, 1e-9 * std::abs(p0));
  double impulse_x = 0.0, impulse_y = 0.0;  // on the fluid, N s/m
  double worst = 0.0;
  for (int k = 0; k < 150; ++k) {
    double used = dt;
    for (double d = dt;; d *= 0.5) {  // a failed step leaves the state unchanged: retry at dt/2
      try {
        fluid.step(d, walls);
        used = d;
        break;
      } catch (const gannet::NumericalError& e) {
        ASSERT_GT(d, dt / 16) << "step " << k << " fails at dt/16: " << e.what();
      }
    }
    for (std::size_t j = 0; j < walls.size(); ++j)
      impulse_x -= used * fluid.wall_loads().fx[j], impulse_y -= used * fluid.wall_loads().fy[j];
    const gannet::Vec2 m = fluid.momentum();
    EXPECT_NEAR(m.y - impulse_y, p0, 2e-3 * std::abs(p0)) << "step " << k;
    EXPECT_NEAR(m.x - impulse_x, 0.0, 2e-3 * std::abs(p0)) << "step " << k;
    worst = std::max(worst, std::abs((m.y - impulse_y) / p0 - 1.0));
  }
  std::printf("largest |balance - 1| over the steps: %.2e\n", worst);
  EXPECT_LT(worst, 1e-6);
}
