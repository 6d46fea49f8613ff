// The added-mass test of partitioned coupling (Causin, Gerbeau and Nobile 2005; Foerster, Wall
// and Ramm 2007): a light rigid piston on a spring carries a water column in a tank. The water
// moves with the piston as one block, so its added mass is the column's mass, rho A per metre.
// With the piston's mass m_s well under it, the explicit (staggered) scheme is unstable: each
// step multiplies the piston's acceleration by about -m_a / (m_s + c dt + k dt^2) (3.7 here).
// The implicit schemes (Aitken, IQN-ILS) converge every step and settle the piston at the
// static deflection (water weight + piston weight) / k.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "common/serial.hpp"
#include "coupling/simulation.hpp"
#include "structure/fixed_target.hpp"

namespace gannet::coupling {
namespace {

constexpr double kRho = 1000.0;           // water, kg/m^3
constexpr double kG = 9.81;               // gravity, m/s^2 (downwards)
constexpr double kH = 0.01;               // particle spacing, m
constexpr int kColumns = 10;              // particles across the tank
constexpr int kRows = 10;                 // particles up the column
constexpr double kWidth = kColumns * kH;  // tank width, m
constexpr double kDt = 1e-3;              // s

// The piston: mass, spring and damper per metre of depth.
constexpr double kLightPiston = 0.5;  // kg/m: m_s / m_a = 0.05
constexpr double kHeavyPiston =
    20.0;                            // kg/m: m_a / (m_s + c dt + k dt^2) = 0.43, explicit is stable
constexpr double kStiffness = 1e5;   // N/m per m
constexpr double kDamping = 2000.0;  // N s/m per m: about critical, 2 sqrt(k (m_s + m_a))

/// Nodes from `a` to `b`, m, at most h apart.
void add_line(structure::WallGeometry& g, Vec2 a, Vec2 b, double h, bool first) {
  const int n = std::max(1, static_cast<int>(std::ceil(norm(b - a) / h - 1e-9)));
  for (int k = first ? 0 : 1; k <= n; ++k) {
    const double s = static_cast<double>(k) / n;
    g.x.push_back(a.x + s * (b.x - a.x)), g.y.push_back(a.y + s * (b.y - a.y));
    g.vx.push_back(0.0), g.vy.push_back(0.0);
  }
}

/// A fixed straight wall, for the tank's sides.
class SideWall final : public structure::FixedTarget {
 public:
  SideWall(std::string name, Vec2 a, Vec2 b, double h) : FixedTarget(std::move(name)) {
    add_line(wall_, a, b, h, true);
  }
  std::size_t recover_penetration(const std::vector<double>&, const std::vector<double>&,
                                  std::vector<double>&, std::vector<double>&,
                                  double) const override {
    return 0;  // the water rests against the sides; nothing crosses them here
  }
};

/// A horizontal rigid piston from (0, 0) to (kWidth, 0) at rest, moving vertically: displacement
/// u (m, up), velocity v (m/s), on a spring and a damper, under gravity and the fluid's load.
/// Backward Euler: (m_s + c dt + k dt^2) v' = m_s v + dt (F - k u - m_s g), u' = u + dt v'.
class Piston final : public structure::Target {
 public:
  /// @param mass per metre, kg/m; @param h node spacing, m
  Piston(double mass, double h) : mass_(mass) {
    add_line(rest_, {0.0, 0.0}, {kWidth, 0.0}, h, true);
  }

  const std::string& name() const override { return name_; }
  structure::WallGeometry wall() const override {
    structure::WallGeometry g = rest_;
    for (std::size_t i = 0; i < g.x.size(); ++i) g.y[i] += u_, g.vy[i] = v_;
    return g;
  }
  void set_loads(const std::vector<double>& fx, const std::vector<double>& fy) override {
    if (fx.size() != rest_.x.size() || fy.size() != rest_.x.size())
      throw std::invalid_argument("piston loads");
    force_ = 0.0;
    for (double f : fy) force_ += f;
  }
  std::size_t recover_penetration(const std::vector<double>&, const std::vector<double>&,
                                  std::vector<double>& x, std::vector<double>& y,
                                  double clearance) const override {
    std::size_t moved = 0;
    for (std::size_t i = 0; i < x.size(); ++i)
      if (x[i] > 0.0 && x[i] < kWidth && y[i] < u_ && y[i] > u_ - kWidth)
        y[i] = u_ + clearance, ++moved;
    return moved;
  }
  void advance(double dt) override {
    v_ = (mass_ * v_ + dt * (force_ - kStiffness * u_ - mass_ * kG)) /
         (mass_ + kDamping * dt + kStiffness * dt * dt);
    u_ += dt * v_;
  }
  void save_state() override { saved_u_ = u_, saved_v_ = v_; }
  void restore_state() override { u_ = saved_u_, v_ = saved_v_; }
  void write_state(serial::Writer& out) const override {
    out("u", u_), out("v", v_), out("force", force_);
  }
  void read_state(serial::Reader& in) override { in("u", u_), in("v", v_), in("force", force_); }
  std::vector<structure::Reported> report() const override {
    return {{"u", u_}, {"v", v_}, {"fy", force_}};
  }

  double displacement() const { return u_; }  ///< m
  double force() const { return force_; }     ///< N/m

 private:
  std::string name_ = "piston";
  double mass_;  ///< kg/m
  structure::WallGeometry rest_;
  double u_ = 0.0, v_ = 0.0;  ///< m, m/s
  double saved_u_ = 0.0, saved_v_ = 0.0;
  double force_ = 0.0;  ///< the fluid's vertical force, N/m
};

struct PistonRun {
  bool threw = false;
  std::string error;
  std::vector<double> u;          ///< piston displacement after each step, m
  std::vector<int> iterations;    ///< coupling iterations of each step
  std::vector<double> residuals;  ///< coupling residual of each step
  std::vector<bool> flags;        ///< whether each step converged
  bool converged = true;          ///< every step converged
  double area = 0.0;              ///< the fluid's area at the end, m^2
  double side_fy = 0.0;           ///< vertical force on the side walls at the end, N/m
  double piston_fy = 0.0;         ///< the fluid's force on the piston at the end, N/m
  double seconds = 0.0;           ///< wall time
};

PistonRun run(Scheme scheme, int steps, double mass = kLightPiston, int max_iterations = 20) {
  fluid::FluidDef fd;
  fd.density = kRho;
  fd.viscosity = 1e-3;
  fd.spacing = kH;
  fd.gravity = {0.0, -kG};
  fd.contact_distance = 0.6;  // particles sit h/2 from the walls
  fd.scaling_velocity = std::sqrt(kG * kRows * kH);
  fd.domain = {{-0.1, -0.1}, {0.2, 0.2}};
  // The side walls stop h/2 above the piston, so the channel's corners are gaps between two
  // targets. Walls that hold the fluid at their nodes close them; walls the fluid slides along
  // (free slip, the modelled no slip) let the column drain through them, as a real gap would.
  fd.wall_condition = fluid::WallCondition::no_slip_nodal;
  fluid::Particles P;
  for (int j = 0; j < kRows; ++j)
    for (int i = 0; i < kColumns; ++i) P.push_back((i + 0.5) * kH, (j + 0.5) * kH, 0.0, 0.0);

  std::vector<std::unique_ptr<structure::Target>> targets;
  targets.push_back(
      std::make_unique<SideWall>("left", Vec2{0.0, kRows * kH}, Vec2{0.0, 0.5 * kH}, kH));
  targets.push_back(std::make_unique<Piston>(mass, kH));
  targets.push_back(
      std::make_unique<SideWall>("right", Vec2{kWidth, 0.5 * kH}, Vec2{kWidth, kRows * kH}, kH));
  const auto* piston = static_cast<const Piston*>(targets[1].get());

  CouplingDef cd;
  cd.scheme = scheme;
  cd.dt = kDt;
  cd.end_time = steps * kDt;
  cd.max_retries = 2;
  cd.max_iterations = max_iterations;
  Simulation sim(cd, fluid::FluidSolver(fd, std::move(P)), std::move(targets));
  PistonRun r;
  const auto start = std::chrono::steady_clock::now();
  sim.initialize();
  try {
    while (sim.is_ongoing()) {
      const StepReport rep = sim.advance();
      r.u.push_back(piston->displacement());
      r.iterations.push_back(rep.coupling_iterations);
      r.residuals.push_back(rep.coupling_residual);
      r.converged = r.converged && rep.coupling_converged;
      r.flags.push_back(rep.coupling_converged);
    }
  } catch (const NumericalError& e) {
    r.threw = true;
    r.error = e.what();
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.area = sim.fluid().area();
  for (std::size_t k : {0u, 2u}) {
    const auto* side = static_cast<const structure::FixedTarget*>(sim.targets()[k].get());
    r.side_fy += side->force().y;
  }
  r.piston_fy = piston->force();
  return r;
}

/// The static deflection of the piston under the water's weight and its own, m (negative: down).
double static_deflection(double area, double mass = kLightPiston) {
  return -(kRho * kG * area + mass * kG) / kStiffness;
}

std::string join(const std::vector<int>& v) {
  std::string s;
  for (int i : v) s += std::to_string(i) + " ";
  return s;
}

constexpr int kSteps = 100;  // 0.1 s: ten time constants 1 / omega, omega = sqrt(k / (m_s + m_a))

TEST(CouplingAddedMass, ExplicitSchemeIsUnstable) {
  // Over 30 steps the staggered scheme either throws (a failure that halving dt does not cure:
  // halving makes m_s + c dt + k dt^2 smaller, so it is worse) or lets the piston's motion grow
  // past 10 times the static deflection.
  const PistonRun r = run(Scheme::explicit_staggered, 30);
  double largest = 0.0;
  for (double u : r.u) largest = std::max(largest, std::abs(u));
  const double u_static = std::abs(static_deflection(kWidth * (kRows - 0.5) * kH));
  EXPECT_TRUE(r.threw || largest > 10.0 * u_static)
      << "largest |u| " << largest << " m after " << r.u.size() << " steps; static " << u_static
      << " m";
  std::printf("explicit: piston displacement per step, m:");
  for (double u : r.u) std::printf(" %.3e", u);
  std::printf("\n%s\n", r.error.c_str());
  RecordProperty("steps_before_failure", static_cast<int>(r.u.size()));
  RecordProperty("error", r.error);
}

TEST(CouplingAddedMass, ExplicitSchemeIsStableWithAHeavyPiston) {
  // The control: with m_s = 20 kg/m (twice the added mass) the same staggered scheme is stable
  // and settles within 2% of the static deflection in 150 steps (damping ratio 0.58).
  const PistonRun r = run(Scheme::explicit_staggered, 150, kHeavyPiston);
  ASSERT_FALSE(r.threw) << r.error;
  const double u_static = static_deflection(r.area, kHeavyPiston);
  EXPECT_NEAR(r.u.back(), u_static, 0.02 * std::abs(u_static));
  for (int i : r.iterations) EXPECT_EQ(i, 1);
  std::printf("heavy piston, explicit: u_end %.6e m, static %.6e m\n", r.u.back(), u_static);
}

TEST(CouplingAddedMass, ImplicitSchemesConvergeAndSettleAtTheStaticDeflection) {
  // Both implicit schemes converge at every step (relative interface residual 1e-6 within 20
  // iterations) and end within 1% of the static deflection (the weight of the water of the
  // fluid's area, and of the piston, over k); the last 10 steps move the piston by under 0.5%
  // of it. IQN-ILS, reusing the columns of the last 5 steps, needs fewer iterations in all.
  const PistonRun a = run(Scheme::implicit_aitken, kSteps);
  const PistonRun q = run(Scheme::iqn_ils, kSteps);
  for (const PistonRun* r : {&a, &q}) {
    ASSERT_FALSE(r->threw) << r->error;
    ASSERT_EQ(r->u.size(), static_cast<std::size_t>(kSteps));
    EXPECT_TRUE(r->converged) << "iterations per step: " << join(r->iterations);
    const double u_static = static_deflection(r->area);
    EXPECT_NEAR(r->u.back(), u_static, 0.01 * std::abs(u_static))
        << "piston force " << r->piston_fy << " N/m, sides " << r->side_fy << " N/m, water weight "
        << kRho * kG * r->area << " N/m";
    EXPECT_LT(std::abs(r->u.back() - r->u[kSteps - 11]), 0.005 * std::abs(u_static));
  }
  int total_a = 0, total_q = 0;
  for (int i : a.iterations) total_a += i;
  for (int i : q.iterations) total_q += i;
  EXPECT_LT(total_q, total_a);
  std::printf("iterations per step, implicit (Aitken): %s\n", join(a.iterations).c_str());
  std::printf("iterations per step, iqn_ils:           %s\n", join(q.iterations).c_str());
  std::printf("total %d vs %d; u_end %.6e / %.6e m, static %.6e m; %.2f s and %.2f s\n", total_a,
              total_q, a.u.back(), q.u.back(), static_deflection(q.area), a.seconds, q.seconds);
  RecordProperty("aitken_iterations", total_a);
  RecordProperty("iqn_ils_iterations", total_q);
}

TEST(CouplingAddedMass, AStepThatDoesNotConvergeIsReported) {
  // With at most 2 iterations, Aitken cannot reach 1e-6 (it needs 3 or 4 here): each step is
  // kept, reported with 2 iterations, its residual above the tolerance and converged = false.
  const PistonRun r = run(Scheme::implicit_aitken, 5, kLightPiston, 2);
  ASSERT_FALSE(r.threw) << r.error;
  ASSERT_EQ(r.u.size(), 5u);
  for (std::size_t s = 0; s < r.u.size(); ++s) {
    EXPECT_EQ(r.iterations[s], 2) << "step " << s + 1;
    EXPECT_GT(r.residuals[s], 1e-6) << "step " << s + 1;
    EXPECT_FALSE(r.flags[s]) << "step " << s + 1;
  }
}

}  // namespace
}  // namespace gannet::coupling
