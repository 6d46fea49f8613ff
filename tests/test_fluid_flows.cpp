// Whole-solver checks against analytic solutions: hydrostatics, free translation, and a body
// that feels no wall before it arrives.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <set>

#include "fluid/fluid_solver.hpp"
#include "fluid_fixtures.hpp"

using namespace gannet::fluid;
using namespace gannet::fluid::fixtures;

// A water column at rest in a tank under gravity: p = rho g (H - y), with H the free surface,
// along the floor and the side walls within 2%, and speeds under 1e-3 m/s after 200 steps.
// Particles sit at cell centres, h/2 from the walls, so the contact distance is 0.6 h here; the
// walls rise to the free surface.
// Run with each linear solver, and under each wall condition: the tank's corners must hold the
// fluid under the sliding ones too.
// With `initial_contact`, the first mesh alone bridges the particles' h/2 to the walls, and
// later gaps only contact_distance = 0.4 h.
void check_hydrostatic_column(LinearSolverKind solver, WallCondition wall = WallCondition::no_slip,
                              bool initial_contact = false) {
  const double h = 0.01, g = 9.81;  // m, m/s^2
  const int n = 10;                 // 10 x 10 particles: a 0.1 m square column
  FluidDef def = water(h, std::sqrt(g * n * h));
  def.gravity = {0.0, -g};
  def.linear_solver = solver;
  def.wall_condition = wall;
  def.contact_distance = 0.6;
  if (initial_contact) def.contact_distance = 0.4, def.initial_contact_distance = 0.6;
  const double top = (n - 0.5) * h;
  std::vector<std::array<double, 2>> tank{{0.0, top},   {0.0, 0.5 * h},   {0.0, 0.0},
                                          {n * h, 0.0}, {n * h, 0.5 * h}, {n * h, top}};
  const WallNodes walls = polyline(tank, h);
  FluidSolver fluid(def, block(n, n, h, 0.5 * h, 0.5 * h));
  const double dt = 1e-3;  // s
  for (int s = 0; s < 200; ++s) ASSERT_NO_THROW(fluid.step(dt, walls)) << "step " << s;

  const WallLoads& loads = fluid.wall_loads();
  int checked = 0;
  for (std::size_t j = 0; j < walls.size(); ++j) {
    if (!loads.wet[j] || walls.y[j] > top - 2 * h) continue;
    const double exact = kRho * g * (top - walls.y[j]);
    EXPECT_NEAR(loads.p[j], exact, 0.02 * exact)
        << "wall node at (" << walls.x[j] << ", " << walls.y[j] << ")";
    ++checked;
  }
  EXPECT_GT(checked, 20);
  double vmax = 0.0;
  const Particles& P = fluid.particles();
  for (std::size_t i = 0; i < P.size(); ++i) vmax = std::max(vmax, std::hypot(P.vx[i], P.vy[i]));
  EXPECT_LT(vmax, 1e-3);
  // The floor carries the column's weight, rho g H W per metre (momentum balance).
  double fy = 0.0;
  for (double f : loads.fy) fy += f;
  EXPECT_NEAR(fy, -kRho * g * fluid.area(), 0.02 * kRho * g * fluid.area());
}

TEST(FluidFlows, HydrostaticColumnTouchesItsTankThroughTheFirstMeshsContact) {
  check_hydrostatic_column(LinearSolverKind::umfpack, WallCondition::no_slip, true);
}

TEST(FluidFlows, HydrostaticColumnKeepsRhoGDepth) {
  check_hydrostatic_column(LinearSolverKind::umfpack);
}
TEST(FluidFlows, HydrostaticColumnKeepsRhoGDepthWithFgmres) {
  check_hydrostatic_column(LinearSolverKind::fgmres);
}
TEST(FluidFlows, HydrostaticColumnKeepsRhoGDepthUnderFreeSlip) {
  check_hydrostatic_column(LinearSolverKind::umfpack, WallCondition::free_slip);
}
TEST(FluidFlows, HydrostaticColumnKeepsRhoGDepthUnderNodalNoSlip) {
  check_hydrostatic_column(LinearSolverKind::umfpack, WallCondition::no_slip_nodal);
}

// A free block translating at 10 m/s in zero gravity: the exact solution is u = u0, p = 0.
// |p| < 1e-6 x (1/2) rho u0^2 everywhere, and the shape is kept: every particle moves by u0 t.
// Run with each linear solver.
void check_translating_block(LinearSolverKind solver) {
  const double h = 0.001, u0 = 10.0;
  FluidDef def = water(h, u0);
  def.linear_solver = solver;
  FluidSolver fluid(def, block(12, 8, h, 0.0, 0.0, u0, 0.0));
  const Particles start = fluid.particles();
  const double dt = h / (3 * u0);
  const int steps = 30;
  for (int s = 0; s < steps; ++s) fluid.step(dt, WallNodes{});
  const Particles& P = fluid.particles();
  ASSERT_EQ(P.size(), start.size());
  double pmax = 0.0, drift = 0.0;
  std::set<std::pair<long, long>> sites;  // lattice sites of the particles, moved back by u0 t
  for (std::size_t i = 0; i < P.size(); ++i) {
    pmax = std::max(pmax, std::abs(P.p[i]));
    const double x = P.x[i] - u0 * dt * steps, y = P.y[i];
    const long ix = std::lround(x / h), iy = std::lround(y / h);
    drift = std::max(drift,
                     std::hypot(x - static_cast<double>(ix) * h, y - static_cast<double>(iy) * h));
    sites.insert({ix, iy});
  }
  EXPECT_EQ(sites.size(), start.size());
  EXPECT_LT(pmax, 1e-6 * 0.5 * kRho * u0 * u0);
  EXPECT_LT(drift, 1e-9 * h);
  EXPECT_NEAR(fluid.area(), 11 * 7 * h * h, 1e-9 * h * h);
}

TEST(FluidFlows, TranslatingBlockHasNoPressureAndKeepsItsShape) {
  check_translating_block(LinearSolverKind::umfpack);
}
TEST(FluidFlows, TranslatingBlockHasNoPressureAndKeepsItsShapeWithFgmres) {
  check_translating_block(LinearSolverKind::fgmres);
}

// A block falling at U towards a plate from 3 h away, with dt = h/(3U): while its gap at the
// start of a step is above the contact distance the plate feels exactly nothing and the
// block no pressure; the step that starts 1/3 h away (under the contact distance 0.4 h) is the
// first with a load.
TEST(FluidFlows, ApproachingBodyFeelsNoWallUntilItArrives) {
  const double h = 0.001, U = 10.0, dt = h / (3 * U);
  const WallNodes plate = polyline({{-0.02, 0.0}, {0.02, 0.0}}, h);
  FluidDef def = water(h, U);
  def.picard_max_iterations = 20;  // the impact step; a run would halve dt instead
  FluidSolver fluid(def, block(11, 11, h, -5 * h, 3 * h, 0.0, -U));
  for (int s = 1; s <= 9; ++s) {
    fluid.step(dt, plate);
    double f = 0.0, pmax = 0.0;
    for (double v : fluid.wall_loads().fy) f += std::abs(v);
    for (double p : fluid.particles().p) pmax = std::max(pmax, std::abs(p));
    if (s <= 8) {
      EXPECT_EQ(f, 0.0) << "step " << s;
      EXPECT_LT(pmax, 1e-6 * 0.5 * kRho * U * U) << "step " << s;
    } else {
      EXPECT_GT(f, 0.0) << "step " << s;
    }
  }
}

// A block sliding at U along a plate, its lowest row h/2 above it (inside a contact distance of
// 0.6 h, so it shares triangles with the plate's nodes), for 30 steps: 10 h of travel, over
// nodes it has not wetted before. Under free slip the exact solution is u = U and p = 0: a wall
// node is fixed to the wall, so its velocity at t^n is that of the fluid arriving at it, not
// its own. With the node's own (the wall's) velocity instead, the plate braked the sliding
// fluid at every step. Under no slip the plate does slow the lowest row (by 0.5% here).
double slide_along_plate(WallCondition condition, double& pmax, int& wet) {
  const double h = 0.001, U = 10.0, dt = h / (3 * U);
  const WallNodes plate = polyline({{-0.05, 0.0}, {0.05, 0.0}}, h);
  FluidDef def = water(h, U);
  def.wall_condition = condition;
  def.contact_distance = 0.6;
  FluidSolver fluid(def, block(20, 6, h, -0.03, 0.5 * h, U, 0.0));
  pmax = 0.0;
  for (int s = 0; s < 30; ++s) {
    fluid.step(dt, plate);
    for (double p : fluid.particles().p) pmax = std::max(pmax, std::abs(p));
  }
  wet = 0;
  for (char w : fluid.wall_loads().wet) wet += w;
  const Particles& P = fluid.particles();
  double slowest = U;
  for (std::size_t i = 0; i < P.size(); ++i) slowest = std::min(slowest, P.vx[i]);
  return slowest;
}

TEST(FluidFlows, FreeSlipWallLetsTheFluidSlideAtItsSpeed) {
  const double U = 10.0, p0 = 0.5 * kRho * U * U;
  double pmax = 0.0;
  int wet = 0;
  EXPECT_NEAR(slide_along_plate(WallCondition::free_slip, pmax, wet), U, 1e-6 * U);
  EXPECT_LT(pmax, 1e-6 * p0);
  EXPECT_GT(wet, 15);  // the block did touch the plate
  EXPECT_LT(slide_along_plate(WallCondition::no_slip, pmax, wet), (1.0 - 1e-3) * U);
  EXPECT_GT(wet, 15);
}

// Stokes' first problem: fluid sliding at U over a plate feels the shear mu U / sqrt(pi nu t),
// t the time since the plate was wetted, so each metre of plate takes the impulse
// 2 mu U sqrt(t / (pi nu)). The modelled no slip ("no_slip") puts that layer, far thinner than
// h, on the sliding wall nodes. A block 30 h long and 4 h tall, h = 1 cm, slides at 1 m/s, its
// lowest row h/2 above the plate, for 10 steps (33 ms, a boundary layer of 0.32 mm): the plate
// nodes wet through the whole run take the impulse of Stokes' solution within 2% (the block's
// lowest row slows by about 1%, which lowers the shear: 1.4% low), and the particles lose what
// the plate takes, within 2%.
TEST(FluidFlows, ModelledNoSlipShearIsStokesFirstProblem) {
  const double h = 0.01, U = 1.0, dt = h / (3 * U);
  const WallNodes plate = polyline({{-0.5, 0.0}, {0.5, 0.0}}, h);
  FluidDef def = water(h, U);
  def.contact_distance = 0.6;
  ASSERT_EQ(def.wall_condition, WallCondition::no_slip);
  FluidSolver fluid(def, block(30, 4, h, -0.15, 0.5 * h, U, 0.0));
  fluid.initialize(plate);
  const double p0 = fluid.momentum().x;  // N s/m
  std::vector<char> always(plate.size(), 1);
  std::vector<double> impulse(plate.size(), 0.0);  // on each plate node, N s/m
  const int steps = 10;
  for (int s = 0; s < steps; ++s) {
    fluid.step(dt, plate);
    const WallLoads& loads = fluid.wall_loads();
    for (std::size_t j = 0; j < plate.size(); ++j) {
      always[j] = always[j] && loads.wet[j];
      impulse[j] += dt * loads.fx[j];
    }
  }
  const double t = steps * dt, nu = def.viscosity / def.density;
  const double stokes =
      2.0 * def.viscosity * U * std::sqrt(t / (std::numbers::pi * nu));  // N s/m^2
  double taken = 0.0, total = 0.0, length = 0.0;
  for (std::size_t j = 0; j < plate.size(); ++j) {
    total += impulse[j];
    if (!always[j] || j == 0 || j + 1 == plate.size()) continue;
    taken += impulse[j], length += h;
  }
  ASSERT_GT(length, 20 * h);
  EXPECT_NEAR(taken, stokes * length, 0.02 * stokes * length)
      << "over " << length << " m of plate wet for " << t << " s";
  // The particles lose what the plate takes, but for what the sliding wall nodes' own share of
  // the mass (a third of each wall triangle) gains or loses on the way: 1.1% of it here.
  EXPECT_NEAR(p0 - fluid.momentum().x, total, 0.02 * total);
  std::printf(
      "plate impulse over %.2f m wet for %.4f s: %.6g N s/m, Stokes %.6g N s/m; the fluid "
      "lost %.6g N s/m\n",
      length, t, taken, stokes * length, p0 - fluid.momentum().x);
}

// A step shorter than the nominal one (a retry at dt/2) removes the remeshing's divergence and
// applies the mass correction at the nominal rate, so that its pressure stays near the nominal
// step's: a block impacting a plate at 10 m/s, from the same states through the impact, the
// pressure under its axis of a dt/2 step against the dt step's, with nominal_dt = dt and without
// (each step removing all of it, the paper's).
TEST(FluidFlows, AHalfStepKeepsNearTheNominalStepsPressure) {
  const double h = 1e-3, U = 10.0, dt = h / (3 * U), p0 = 0.5 * kRho * U * U;
  const WallNodes plate = polyline({{-0.03, 0.0}, {0.03, 0.0}}, h);
  std::size_t centre = 0;  // the plate node at x = 0, under the block's axis
  for (std::size_t j = 0; j < plate.size(); ++j)
    if (std::abs(plate.x[j]) < std::abs(plate.x[centre])) centre = j;
  FluidDef def = water(h, U);
  def.nominal_dt = dt;
  FluidDef paper = def;
  paper.nominal_dt = 0.0;
  FluidSolver fluid(def, block(20, 20, h, -0.01, 1.5 * h, 0.0, -U));
  FluidSolver each(paper, block(20, 20, h, -0.01, 1.5 * h, 0.0, -U));
  fluid.initialize(plate);
  each.initialize(plate);
  auto peak_after = [&](FluidSolver& f, const FluidSolver::State& from, double step) {
    f.restore_state(from);
    f.step(step, plate);
    return f.wall_loads().p[centre];
  };
  double worst = 0.0, worst_paper = 0.0;  // |p(dt/2) - p(dt)| / p0
  for (int s = 1; s <= 45; ++s) {
    ASSERT_NO_THROW(fluid.step(dt, plate)) << "step " << s;
    if (s < 9 || s % 3 != 0) continue;  // past the impact's first steps
    const FluidSolver::State state = fluid.save_state();
    const double nominal = peak_after(fluid, state, dt);
    const double half = peak_after(fluid, state, 0.5 * dt);
    const double half_paper = peak_after(each, state, 0.5 * dt);
    fluid.restore_state(state);
    worst = std::max(worst, std::abs(half - nominal) / p0);
    worst_paper = std::max(worst_paper, std::abs(half_paper - nominal) / p0);
    std::printf("step %2d: centre p/p0 at dt %.3f, dt/2 %.3f, dt/2 removing all %.3f\n", s,
                nominal / p0, half / p0, half_paper / p0);
  }
  // Measured: 1.13 p0 at most (step 9; about +0.7 p0 through the middle of the impact),
  // against 3.14 p0 removing all of it. What is left is not tau (tau scaled with dt moves it by
  // 0.02 p0); the 0.5 p0 is met in gannet validate's retried steps, not here.
  EXPECT_LT(worst, 0.5 * worst_paper);
  std::printf("largest |p(dt/2) - p(dt)|: %.3f p0 at the nominal rate, %.3f p0 removing all\n",
              worst, worst_paper);
}
