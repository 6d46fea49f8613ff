// Checkpoints of the coupling loop (coupling/simulation.hpp). With fixed targets every scheme is
// the one-way scheme: the interface residual is exactly 0 after the first iteration, so the
// implicit schemes stop there, and the states are bit for bit the same. A NumericalError after
// the fluid step (here from a target's advance) goes to the retry with dt/2 from the
// checkpoints of both sides at t^n, so the run equals the fluid stepped by hand with those steps.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "common/serial.hpp"
#include "coupling/simulation.hpp"
#include "structure/rigid_plate.hpp"

namespace gannet::coupling {
namespace {

constexpr double kH = 1e-3;                  // particle spacing, m
constexpr double kSpeed = 5.0;               // the block's initial speed, m/s (downwards)
constexpr double kDt = kH / (3.0 * kSpeed);  // s

fluid::FluidDef water() {
  fluid::FluidDef d;
  d.spacing = kH;
  d.scaling_velocity = kSpeed;
  d.gravity = {0.0, -9.81};
  d.domain = {{-0.05, -0.05}, {0.05, 0.05}};
  return d;
}

/// A 10 x 10 block of water, its lowest row 1.2 h above y = 0, falling at kSpeed.
fluid::Particles block() {
  fluid::Particles P;
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 10; ++i) P.push_back((i - 4.5) * kH, (j + 1.2) * kH, 0.0, -kSpeed);
  return P;
}

std::vector<std::unique_ptr<structure::Target>> plate() {
  structure::RigidPlateDef d;
  d.name = "plate";
  d.start = {-0.02, 0.0};
  d.end = {0.02, 0.0};
  d.node_spacing = kH;
  std::vector<std::unique_ptr<structure::Target>> t;
  t.push_back(std::make_unique<structure::RigidPlate>(d));
  return t;
}

struct Outcome {
  fluid::Particles particles;
  fluid::WallLoads loads;
  std::vector<StepReport> reports;
};

Outcome run(Scheme scheme, int steps, std::vector<std::unique_ptr<structure::Target>> targets,
            fluid::Particles particles = block()) {
  CouplingDef def;
  def.scheme = scheme;
  def.dt = kDt;
  def.end_time = 1.0;  // far away: the test counts the steps
  Simulation sim(def, fluid::FluidSolver(water(), std::move(particles)), std::move(targets));
  sim.initialize();
  Outcome o;
  for (int s = 0; s < steps; ++s) o.reports.push_back(sim.advance());
  o.particles = sim.fluid().particles();
  o.loads = sim.fluid().wall_loads();
  return o;
}

TEST(CouplingCheckpoints, WithAFixedTargetEverySchemeIsTheOneWayScheme) {
  // 40 steps of a block hitting a rigid plate: contact, spreading, particles added and removed,
  // penetration recovery. Every scheme gives the one-way particles and loads exactly; the
  // implicit ones converge at their first iteration with a residual of exactly 0.
  const int steps = 40;
  const Outcome ref = run(Scheme::one_way, steps, plate());
  double fy = 0.0;
  for (double f : ref.loads.fy) fy += f;
  ASSERT_LT(fy, -1.0) << "the block must press on the plate at the end (N/m)";
  for (const StepReport& r : ref.reports) {
    EXPECT_EQ(r.coupling_iterations, 1);
    EXPECT_EQ(r.coupling_residual, 0.0);
  }
  for (Scheme scheme : {Scheme::explicit_staggered, Scheme::implicit_aitken, Scheme::iqn_ils}) {
    SCOPED_TRACE(std::string(scheme_name(scheme)));
    const Outcome o = run(scheme, steps, plate());
    EXPECT_EQ(o.particles.x, ref.particles.x);
    EXPECT_EQ(o.particles.y, ref.particles.y);
    EXPECT_EQ(o.particles.vx, ref.particles.vx);
    EXPECT_EQ(o.particles.vy, ref.particles.vy);
    EXPECT_EQ(o.particles.p, ref.particles.p);
    EXPECT_EQ(o.loads.fx, ref.loads.fx);
    EXPECT_EQ(o.loads.fy, ref.loads.fy);
    for (std::size_t s = 0; s < o.reports.size(); ++s) {
      EXPECT_EQ(o.reports[s].coupling_iterations, 1) << "step " << s + 1;
      EXPECT_EQ(o.reports[s].coupling_residual, 0.0) << "step " << s + 1;
      EXPECT_TRUE(o.reports[s].coupling_converged);
      EXPECT_EQ(o.reports[s].penetrations, ref.reports[s].penetrations);
    }
  }
}

/// A fixed wall far below the fluid whose advance() throws NumericalError at its `fail_at`-th
/// call (and at its fail_also_-th): a target failing after the fluid has stepped.
class FlakyWall final : public structure::Target {
 public:
  explicit FlakyWall(int fail_at) : fail_at_(fail_at) {
    for (int i = 0; i <= 10; ++i) {
      wall_.x.push_back(-0.01 + 0.002 * i), wall_.y.push_back(-0.04);
      wall_.vx.push_back(0.0), wall_.vy.push_back(0.0);
    }
  }
  const std::string& name() const override { return name_; }
  structure::WallGeometry wall() const override { return wall_; }
  void set_loads(const std::vector<double>&, const std::vector<double>&) override {}
  std::size_t recover_penetration(const std::vector<double>&, const std::vector<double>&,
                                  std::vector<double>&, std::vector<double>&,
                                  double) const override {
    return 0;
  }
  void advance(double) override {
    ++calls_;
    if (calls_ == fail_at_ || calls_ == fail_also_)
      throw NumericalError("the flaky wall failed on purpose");
  }
  void save_state() override { ++saves_; }
  void restore_state() override { ++restores_; }
  void write_state(serial::Writer& out) const override { out("calls", calls_); }
  void read_state(serial::Reader& in) override { in("calls", calls_); }
  std::vector<structure::Reported> report() const override { return {}; }

  int saves_ = 0, restores_ = 0;
  int fail_also_ = 0;  ///< a second call of advance() that throws, 0 for none

 private:
  std::string name_ = "flaky";
  structure::WallGeometry wall_;
  int fail_at_;
  int calls_ = 0;
};

/// A 6 x 6 block of particles far above the flaky wall, moving at (1, -kSpeed) m/s.
fluid::Particles free_block() {
  fluid::Particles P;
  for (int j = 0; j < 6; ++j)
    for (int i = 0; i < 6; ++i) P.push_back(i * kH, 0.01 + j * kH, 1.0, -kSpeed);
  return P;
}

/// The free block beside a flaky wall that throws at its `fail_at`-th advance (and its
/// `fail_also`-th), coupled by `def` with dt = kDt, initialized; `flaky`, when given, gets the
/// wall.
std::unique_ptr<Simulation> flaky_simulation(CouplingDef def, int fail_at, int fail_also = 0,
                                             const FlakyWall** flaky = nullptr) {
  auto wall = std::make_unique<FlakyWall>(fail_at);
  wall->fail_also_ = fail_also;
  if (flaky) *flaky = wall.get();
  std::vector<std::unique_ptr<structure::Target>> targets;
  targets.push_back(std::move(wall));
  def.dt = kDt;
  auto sim = std::make_unique<Simulation>(def, fluid::FluidSolver(water(), free_block()),
                                          std::move(targets));
  sim->initialize();
  return sim;
}

/// The fluid stepped by hand with the given time steps, s, beside the flaky wall at rest.
fluid::FluidSolver stepped_by_hand(const fluid::Particles& P, std::initializer_list<double> dts) {
  fluid::FluidSolver reference(water(), P);
  FlakyWall w(0);
  const structure::WallGeometry g = w.wall();
  fluid::WallNodes walls;
  walls.x = g.x, walls.y = g.y, walls.vx = g.vx, walls.vy = g.vy;
  walls.owner.assign(g.x.size(), 0);
  for (int i = 0; i + 1 < static_cast<int>(g.x.size()); ++i) walls.segments.push_back({i, i + 1});
  reference.initialize(walls);
  for (double dt : dts) reference.step(dt, walls);
  return reference;
}

TEST(CouplingCheckpoints, AFailureAfterTheFluidStepIsRetriedFromBothCheckpoints) {
  // A free block (no contact) and a wall whose 3rd advance throws. Step 3 is retried with
  // dt/2 from the fluid's checkpoint at t^n (the failed attempt had already stepped the fluid)
  // and the target's; dt/2 is then kept for hold_steps = 2 accepted steps, and step 6 grows
  // back to dt: the particles equal the fluid stepped by hand with dt, dt, dt/2, dt/2, dt/2,
  // dt, dt, bit for bit, in every scheme.
  const fluid::Particles P = free_block();
  const fluid::FluidSolver reference =
      stepped_by_hand(P, {kDt, kDt, 0.5 * kDt, 0.5 * kDt, 0.5 * kDt, kDt, kDt});
  for (Scheme scheme :
       {Scheme::one_way, Scheme::explicit_staggered, Scheme::implicit_aitken, Scheme::iqn_ils}) {
    SCOPED_TRACE(std::string(scheme_name(scheme)));
    CouplingDef def;
    def.scheme = scheme;
    def.end_time = 1.0;
    def.hold_steps = 2;
    const FlakyWall* flaky = nullptr;
    const auto sim = flaky_simulation(def, 3, 0, &flaky);
    std::vector<StepReport> reports;
    for (int s = 0; s < 7; ++s) reports.push_back(sim->advance());
    EXPECT_EQ(reports[2].retries, 1);
    ASSERT_EQ(reports[2].failures.size(), 1u);  // what the run prints for the retried step
    EXPECT_NE(reports[2].failures[0].find("the flaky wall failed on purpose"), std::string::npos);
    EXPECT_TRUE(reports[3].failures.empty());
    EXPECT_EQ(reports[2].dt, 0.5 * kDt);
    EXPECT_EQ(reports[3].dt, 0.5 * kDt);  // held
    EXPECT_EQ(reports[4].dt, 0.5 * kDt);  // held
    EXPECT_EQ(reports[5].dt, kDt);        // grown back
    EXPECT_EQ(reports[3].retries, 0);
    EXPECT_EQ(flaky->saves_, 8);     // one per attempt
    EXPECT_EQ(flaky->restores_, 1);  // the failed attempt only: fixed targets need one iteration
    EXPECT_EQ(sim->fluid().particles().x, reference.particles().x);
    EXPECT_EQ(sim->fluid().particles().y, reference.particles().y);
    EXPECT_EQ(sim->fluid().particles().vy, reference.particles().vy);
    EXPECT_DOUBLE_EQ(sim->time(), 5.5 * kDt);
  }
}

TEST(CouplingCheckpoints, WithoutAHoldTheStepAfterARetryGrowsBackAtOnce) {
  // hold_steps = 0: the rule before the hold, dt doubles on the step after the retried one.
  const fluid::FluidSolver reference =
      stepped_by_hand(free_block(), {kDt, kDt, 0.5 * kDt, kDt, kDt});
  CouplingDef def;
  def.end_time = 1.0;
  def.hold_steps = 0;
  const auto sim = flaky_simulation(def, 3);
  std::vector<StepReport> reports;
  for (int s = 0; s < 5; ++s) reports.push_back(sim->advance());
  EXPECT_EQ(reports[2].dt, 0.5 * kDt);
  EXPECT_EQ(reports[3].dt, kDt);
  EXPECT_EQ(sim->fluid().particles().x, reference.particles().x);
  EXPECT_EQ(sim->fluid().particles().y, reference.particles().y);
  EXPECT_DOUBLE_EQ(sim->time(), 4.5 * kDt);
}

TEST(CouplingCheckpoints, AStepRetriedTwiceGrowsBackOneHalvingAtATime) {
  // Two halvings (the 3rd and 4th advances throw): dt/4 for the retried step and
  // hold_steps = 1 more, then dt/2 for hold_steps = 1 step, then dt.
  CouplingDef def;
  def.end_time = 1.0;
  def.hold_steps = 1;
  const auto sim = flaky_simulation(def, 3, 4);
  std::vector<double> dts;
  for (int s = 0; s < 7; ++s) dts.push_back(sim->advance().dt);
  EXPECT_EQ(dts, (std::vector<double>{kDt, kDt, 0.25 * kDt, 0.25 * kDt, 0.5 * kDt, kDt, kDt}));
}

TEST(CouplingCheckpoints, TheLastStepsShareWhatIsLeftInsteadOfASliver) {
  // End at 5.01 dt: four steps of dt, then the 1.01 dt left goes in two steps of 0.505 dt, not
  // in one of dt and a sliver of 0.01 dt (tau/dt = 150 in the PSPG terms). The run ends on the
  // end time.
  CouplingDef def;
  def.end_time = 5.01 * kDt;
  const auto sim = flaky_simulation(def, 0);
  std::vector<double> dts;
  while (sim->is_ongoing()) dts.push_back(sim->advance().dt);
  ASSERT_EQ(dts.size(), 6u);
  for (int s = 0; s < 4; ++s) EXPECT_EQ(dts[s], kDt);
  EXPECT_NEAR(dts[4], 0.505 * kDt, 1e-12 * kDt);
  EXPECT_NEAR(dts[5], 0.505 * kDt, 1e-12 * kDt);
  EXPECT_NEAR(sim->time(), def.end_time, 1e-12 * def.end_time);
}

}  // namespace
}  // namespace gannet::coupling
