// The Picard iterations' parts (fluid/picard.hpp): the update with Aitken's relaxation, the
// convergence flag and the failure of a last iteration, and the midpoint configuration, on
// hand-built numberings of a few nodes.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "common/error.hpp"
#include "fluid/picard.hpp"
#include "fluid_fixtures.hpp"

using namespace gannet::fluid;
using namespace gannet::fluid::fixtures;

namespace {

constexpr double kH = 0.001;  // m

// n particles, all in an element, each with its two velocity unknowns (2i, 2i + 1) and no
// pressure unknown; a solution vector is then the velocities (u0, v0, u1, v1, ...), m/s.
struct Nodes {
  Particles P;
  Mesh mesh;
  DofMap dofs;
  explicit Nodes(int n) {
    for (int i = 0; i < n; ++i) P.push_back(i * kH, 0.0, 0.0, 0.0);
    mesh.particle_count = static_cast<std::size_t>(n);
    mesh.in_element.assign(n, 1);
    dofs.nodes.resize(n);
    for (int i = 0; i < n; ++i) dofs.nodes[i].u = {2 * i, 2 * i + 1};
    dofs.count = 2 * n;
    dofs.is_pressure.assign(2 * n, 0);
  }
};

PicardState zero_state(std::size_t n) {
  PicardState it;
  it.ux.assign(n, 0.0), it.uy.assign(n, 0.0), it.pr.assign(n, 0.0);
  it.rx.assign(n, 0.0), it.ry.assign(n, 0.0), it.rx_old.assign(n, 0.0), it.ry_old.assign(n, 0.0);
  return it;
}

}  // namespace

// The second update r = (0.25, 0) after the first r_old = (1, 0) at omega 0.5: num = r_old.(r -
// r_old) = -0.75, den = |r - r_old|^2 = 0.5625, and Aitken's factor -0.5 num / den = 2/3 lies in
// [0.1, 1]. The iterate moves by 2/3 of the update. Reference: those sums; tolerance 1e-15.
TEST(FluidPicard, AitkenFactorOfAKnownPairOfUpdates) {
  Nodes n(1);
  PicardState it = zero_state(1);
  it.omega = 0.5, it.rx_old = {1.0};
  Eigen::VectorXd sol(2);
  sol << 0.25, 0.0;
  const FluidDef def = water(kH, 1.0);
  update_picard(it, n.mesh, n.dofs, sol, def, n.P, 0.0, 1);
  EXPECT_NEAR(it.omega, 2.0 / 3.0, 1e-15);
  EXPECT_FALSE(it.converged);
  EXPECT_NEAR(it.increment, 1.0, 1e-15);  // |r| / |u| with u = sol
  EXPECT_NEAR(it.ux[0], 0.25 * 2.0 / 3.0, 1e-15);
  EXPECT_EQ(it.last_relax, it.omega);
  EXPECT_EQ(it.rx_old[0], 0.25);  // the update just made, for the next factor

  // A factor out of bounds is clamped: r = -1 after r_old = 1 gives -0.5 * -2 / 4 = 0.25; and
  // r = 0.9 after 1 gives 0.5 * 0.1 / 0.01 = 5, clamped to 1. The first iteration (k = 0)
  // forms no factor.
  for (const auto& [r, omega] : {std::pair{-1.0, 0.25}, std::pair{0.9, 1.0}}) {
    PicardState s = zero_state(1);
    s.omega = 0.5, s.rx_old = {1.0};
    sol << r, 0.0;
    update_picard(s, n.mesh, n.dofs, sol, def, n.P, 0.0, 1);
    EXPECT_NEAR(s.omega, omega, 1e-15) << r;
  }
  PicardState first = zero_state(1);
  first.omega = 0.5;
  update_picard(first, n.mesh, n.dofs, sol, def, n.P, 0.0, 0);
  EXPECT_EQ(first.omega, 0.5);
}

// An update smaller than picard_tolerance relative to the velocity converges, and a converged
// update is taken whole (no relaxation): the iterate is the solve's own. Exact.
TEST(FluidPicard, ConvergedUpdateIsTakenWhole) {
  Nodes n(2);
  PicardState it = zero_state(2);
  it.ux = {1.0, 2.0}, it.uy = {0.0, -1.0}, it.omega = 0.3;
  Eigen::VectorXd sol(4);
  sol << 1.0 + 1e-9, 0.0, 2.0, -1.0;
  FluidDef def = water(kH, 1.0);
  def.picard_tolerance = 1e-6;
  update_picard(it, n.mesh, n.dofs, sol, def, n.P, 0.0, 0);
  EXPECT_TRUE(it.converged);
  EXPECT_LT(it.increment, 1e-6);
  EXPECT_EQ(it.last_relax, 1.0);
  EXPECT_EQ(it.ux[0], 1.0 + 1e-9);
  EXPECT_EQ(it.uy[1], -1.0);
}

// The last allowed iteration (k + 1 == picard_max_iterations) that has not converged throws
// NumericalError, naming the largest change and where; an earlier one does not.
TEST(FluidPicard, NonConvergedLastIterationThrows) {
  Nodes n(2);
  FluidDef def = water(kH, 1.0);
  def.picard_max_iterations = 3;
  Eigen::VectorXd sol(4);
  sol << 1.0, 0.0, 5.0, 0.0;
  PicardState early = zero_state(2);
  EXPECT_NO_THROW(update_picard(early, n.mesh, n.dofs, sol, def, n.P, 0.0, 1));
  PicardState last = zero_state(2);
  try {
    update_picard(last, n.mesh, n.dofs, sol, def, n.P, 0.0, 2);
    FAIL() << "no NumericalError";
  } catch (const gannet::NumericalError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("did not converge in 3"), std::string::npos) << what;
    EXPECT_NE(what.find("largest change 5 m/s near (0.001, 0) m"), std::string::npos) << what;
  }
}

// The operators' configuration is x^n + (dt/2) u for particles and the mean of the two wall
// positions for wall nodes. Reference: those formulas; tolerance 1e-18 m (round-off).
TEST(FluidPicard, MidpointConfiguration) {
  Particles P;
  P.push_back(0.0, 0.0, 0.0, 0.0);
  WallNodes old_walls = polyline({{0.0, -kH}, {kH, -kH}}, kH), walls = old_walls;
  walls.y = {-0.5 * kH, -0.5 * kH};
  PicardState it = zero_state(3);
  it.ux[0] = 2.0, it.uy[0] = -4.0;
  NodalFields f;
  f.x.resize(3), f.y.resize(3), f.un.resize(3), f.vn.resize(3);
  const double dt = 1e-4;
  set_midpoint_configuration(f, P, it, old_walls, walls, dt);
  EXPECT_NEAR(f.x[0], 1e-4, 1e-18);
  EXPECT_NEAR(f.y[0], -2e-4, 1e-18);
  EXPECT_NEAR(f.x[2], kH, 1e-18);
  EXPECT_NEAR(f.y[1], -0.75 * kH, 1e-18);
}
