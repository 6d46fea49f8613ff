#include "coupling/simulation.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/error.hpp"
#include "common/serial.hpp"
#include "coupling/aitken.hpp"
#include "coupling/iqn_ils.hpp"
#include "fluid/fluid_checkpoint.hpp"

namespace gannet::coupling {

namespace {

/// The floor of |H(x)| in the relative residual, per interface entry, multiple of h: a wall
/// that moved less than a millionth of a spacing counts as still.
constexpr double kResidualFloor = 1e-6;

/// A step after which the fluid's area is under this fraction both of its area before the step
/// and of its reference volume has destroyed fluid: a move far too long for the speed, whose
/// particles all crossed a wall and were put back on it (the cases of cases/ keep both ratios
/// within 1% at every step).
constexpr double kMinAreaRatio = 0.5;

constexpr struct {
  Scheme scheme;
  std::string_view name;
} kSchemeNames[] = {{Scheme::one_way, "one_way"},
                    {Scheme::explicit_staggered, "explicit"},
                    {Scheme::implicit_aitken, "implicit"},
                    {Scheme::iqn_ils, "iqn_ils"}};

bool is_implicit(Scheme s) {
  return s == Scheme::implicit_aitken || s == Scheme::iqn_ils;
}

}  // namespace

std::string_view scheme_name(Scheme scheme) {
  for (const auto& s : kSchemeNames)
    if (s.scheme == scheme) return s.name;
  throw std::logic_error("scheme_name: unknown scheme");
}

std::optional<Scheme> scheme_from_name(std::string_view name) {
  for (const auto& s : kSchemeNames)
    if (s.name == name) return s.scheme;
  return std::nullopt;
}

Simulation::Simulation(const CouplingDef& def, fluid::FluidSolver fluid,
                       std::vector<std::unique_ptr<structure::Target>> targets)
    : def_(def), fluid_(std::move(fluid)), targets_(std::move(targets)), dt_try_(def.dt) {
  GANNET_ASSERT(def.dt > 0.0 && def.end_time > 0.0 && def.hold_steps >= 0);
  if (def.scheme == Scheme::implicit_aitken) {
    accelerator_ = std::make_unique<Aitken>(AitkenDef{def.omega});
  } else if (def.scheme == Scheme::iqn_ils) {
    IqnIlsDef q;
    q.initial_omega = def.omega;
    q.reuse = def.reuse;
    accelerator_ = std::make_unique<IqnIls>(q);
  }
  GANNET_ASSERT(!is_implicit(def.scheme) ||
                (def.tolerance > 0.0 && def.tolerance < 1.0 && def.max_iterations >= 1));
}

Simulation::~Simulation() = default;

fluid::WallNodes Simulation::gather_walls() const {
  fluid::WallNodes w;
  for (std::size_t k = 0; k < targets_.size(); ++k) {
    const structure::WallGeometry g = targets_[k]->wall();
    const int first = static_cast<int>(w.size());
    const int n = static_cast<int>(g.x.size());
    w.x.insert(w.x.end(), g.x.begin(), g.x.end());
    w.y.insert(w.y.end(), g.y.begin(), g.y.end());
    w.vx.insert(w.vx.end(), g.vx.begin(), g.vx.end());
    w.vy.insert(w.vy.end(), g.vy.begin(), g.vy.end());
    w.owner.insert(w.owner.end(), g.x.size(), static_cast<int>(k));
    for (int i = 0; i + 1 < n; ++i) w.segments.push_back({first + i, first + i + 1});
    if (g.closed && n > 2) w.segments.push_back({first + n - 1, first});
  }
  return w;
}

void Simulation::scatter_loads() {
  const fluid::WallLoads& loads = fluid_.wall_loads();
  for (std::size_t k = 0; k < targets_.size(); ++k) {
    const auto b = static_cast<std::ptrdiff_t>(offsets_[k]),
               e = static_cast<std::ptrdiff_t>(offsets_[k + 1]);
    targets_[k]->set_loads({loads.fx.begin() + b, loads.fx.begin() + e},
                           {loads.fy.begin() + b, loads.fy.begin() + e});
  }
}

std::size_t Simulation::recover_penetration() {
  // Every target puts back the particles that crossed its wall in the move just made, a
  // quarter spacing off the wall: outside the fluid's own wall clearance, so they stay.
  const double clearance = 2.5 * fluid::kWallClearance * fluid_.def().spacing;
  return fluid_.recover_last_move([&](const std::vector<double>& x0, const std::vector<double>& y0,
                                      std::vector<double>& x, std::vector<double>& y) {
    std::size_t moved = 0;
    for (const auto& t : targets_) {
      moved += t->recover_penetration(x0, y0, x, y, clearance);
      for (std::size_t i = 0; i < x.size(); ++i)
        if (!std::isfinite(x[i]) || !std::isfinite(y[i]))
          throw NumericalError(fmt::format(
              "target '{}' put a particle back at a non-finite position, from ({:.6g}, {:.6g}) m",
              t->name(), x0[i], y0[i]));
    }
    return moved;
  });
}

InterfaceVector Simulation::read_interface() const {
  const std::size_t n = offsets_.back();
  InterfaceVector out(4 * n);
  for (std::size_t k = 0; k < targets_.size(); ++k) {
    const structure::WallGeometry g = targets_[k]->wall();
    const std::size_t first = offsets_[k], count = offsets_[k + 1] - first;
    if (g.x.size() != count || g.y.size() != count || g.vx.size() != count || g.vy.size() != count)
      throw std::logic_error(
          fmt::format("target '{}' changed its number of wall nodes from {} to {}",
                      targets_[k]->name(), count, g.x.size()));
    for (std::size_t i = 0; i < count; ++i) {
      const std::size_t j = first + i;
      out[2 * j] = g.x[i] - wall_layout_.x[j];
      out[2 * j + 1] = g.y[i] - wall_layout_.y[j];
      out[2 * (n + j)] = def_.dt * g.vx[i];
      out[2 * (n + j) + 1] = def_.dt * g.vy[i];
      if (!std::isfinite(out[2 * j]) || !std::isfinite(out[2 * j + 1]) ||
          !std::isfinite(out[2 * (n + j)]) || !std::isfinite(out[2 * (n + j) + 1]))
        throw NumericalError(
            fmt::format("target '{}' gave a non-finite position or velocity at its wall node {}",
                        targets_[k]->name(), i));
    }
  }
  return out;
}

InterfaceVector Simulation::predict_interface(double dt) const {
  InterfaceVector x = read_interface();
  const std::size_t n = offsets_.back();
  const double ratio = dt / def_.dt;  // velocity entries are v times the nominal dt
  for (std::size_t j = 0; j < 2 * n; ++j) x[j] += ratio * x[2 * n + j];
  return x;
}

fluid::WallNodes Simulation::walls_of(const InterfaceVector& x) const {
  const std::size_t n = offsets_.back();
  GANNET_ASSERT(x.size() == 4 * n);
  fluid::WallNodes w = wall_layout_;
  for (std::size_t j = 0; j < n; ++j) {
    w.x[j] = wall_layout_.x[j] + x[2 * j];
    w.y[j] = wall_layout_.y[j] + x[2 * j + 1];
    w.vx[j] = x[2 * (n + j)] / def_.dt;
    w.vy[j] = x[2 * (n + j) + 1] / def_.dt;
    if (!std::isfinite(w.x[j]) || !std::isfinite(w.y[j]) || !std::isfinite(w.vx[j]) ||
        !std::isfinite(w.vy[j]))
      throw NumericalError(fmt::format("the coupling iterate of wall node {} is not finite", j));
  }
  return w;
}

fluid::StepStats Simulation::exchange(double dt, const fluid::WallNodes& walls) {
  const fluid::StepStats stats = fluid_.step(dt, walls);
  scatter_loads();
  for (auto& t : targets_) t->advance(dt);
  return stats;
}

void Simulation::restore_checkpoints() {
  fluid_.restore_state(checkpoint_);
  for (auto& t : targets_) t->restore_state();
}

void Simulation::initialize() {
  offsets_.assign(1, 0);
  for (const auto& t : targets_) offsets_.push_back(offsets_.back() + t->wall().x.size());
  wall_layout_ = gather_walls();
  residual_floor_ =
      kResidualFloor * fluid_.def().spacing * std::sqrt(static_cast<double>(interface_size()));
  fluid_.initialize(wall_layout_);
  scatter_loads();
}

StepReport Simulation::step_explicit(double dt) {
  StepReport report;
  report.coupling_iterations = 1;
  if (def_.scheme == Scheme::one_way) {
    report.fluid = exchange(dt, gather_walls());
  } else {
    const InterfaceVector x = predict_interface(dt);
    report.fluid = exchange(dt, walls_of(x));
    report.coupling_residual = relative_residual(x, read_interface(), residual_floor_);
  }
  report.penetrations = recover_penetration();
  return report;
}

StepReport Simulation::step_implicit(double dt) {
  // Block Gauss-Seidel from the checkpoints at t^n: the fluid steps with the iterate's wall,
  // the targets advance under its loads and answer H(x); the accelerator proposes the next x.
  StepReport report;
  InterfaceVector x = predict_interface(dt);
  accelerator_->begin_step();
  for (int k = 1;; ++k) {
    if (k > 1) restore_checkpoints();
    report.fluid = exchange(dt, walls_of(x));
    const InterfaceVector h = read_interface();
    const double residual = relative_residual(x, h, residual_floor_);
    report.coupling_iterations = k;
    report.coupling_residual = residual;
    if (residual <= def_.tolerance || k >= def_.max_iterations) {
      report.coupling_converged = residual <= def_.tolerance;
      accelerator_->end_step(x, h);
      break;
    }
    x = accelerator_->next(x, h);
  }
  report.penetrations = recover_penetration();
  return report;
}

void Simulation::check_step(const StepReport& r, double area_before) const {
  const double area = fluid_.area(), reference = fluid_.reference_volume();
  if (!std::isfinite(area))
    throw NumericalError(fmt::format("the fluid's area after the step is {}", area));
  if (area < kMinAreaRatio * area_before && area < kMinAreaRatio * reference)
    throw NumericalError(fmt::format(
        "the fluid's area fell from {:.6g} to {:.6g} m^2 in the step (its reference volume is "
        "{:.6g} m^2), {} particles put back across a wall: the step destroyed fluid",
        area_before, area, reference, r.penetrations));
  const double energy = fluid_.kinetic_energy();
  if (!std::isfinite(energy))
    throw NumericalError(fmt::format("the fluid's kinetic energy after the step is {}", energy));
}

StepReport Simulation::advance() {
  // The step ends the run when what is left fits in it; when what is left is between one and
  // one and a half steps, the last two steps share it, so that no step is a sliver of the end
  // (the PSPG terms carry tau/dt; docs/design.md).
  const double remaining = def_.end_time - time_;
  double dt = std::min(dt_try_, def_.dt);
  if (remaining <= dt * (1.0 + 1e-12)) {
    dt = remaining + 1e-15 * def_.end_time;
  } else if (remaining < 1.5 * dt) {
    dt = 0.5 * remaining;
  }
  std::vector<std::string> failures;
  const double area_before = fluid_.area();
  for (int attempt = 0; attempt <= def_.max_retries; ++attempt, dt *= 0.5) {
    // A step too short to move the time on would be retried for ever at the same time.
    if (!(time_ + dt > time_)) {
      failures.push_back(fmt::format("dt = {:.4g} s no longer moves t = {:.17g} s", dt, time_));
      break;
    }
    checkpoint_ = fluid_.save_state();
    for (auto& t : targets_) t->save_state();
    try {
      StepReport report = is_implicit(def_.scheme) ? step_implicit(dt) : step_explicit(dt);
      check_step(report, area_before);
      time_ += dt;
      report.step = ++steps_;
      report.time = time_;
      report.dt = dt;
      report.retries = attempt;
      report.failures = std::move(failures);
      // A step that needed a retry sets the dt that worked; that dt is kept for hold_steps
      // accepted steps, then doubles, and so on up to the nominal dt (a failure near the
      // corner of an impact tends to recur at once, and each failed attempt costs a remesh,
      // the assemblies and up to picard_max_iterations solves).
      if (attempt > 0) {
        dt_try_ = dt, hold_ = def_.hold_steps;
      } else if (hold_ > 0) {
        --hold_;
      }
      if (hold_ == 0 && dt_try_ < def_.dt)
        dt_try_ = std::min(def_.dt, 2.0 * dt_try_), hold_ = def_.hold_steps;
      return report;
    } catch (const NumericalError& e) {
      // Both sides go back to t^n; the reused columns of IQN-ILS belong to the failed path.
      restore_checkpoints();
      if (accelerator_) accelerator_->reset();
      failures.push_back(fmt::format("dt = {:.4g} s: {}", dt, e.what()));
    }
  }
  throw NumericalError(fmt::format("step {} from t = {:.6g} s failed {} times:\n  {}", steps_ + 1,
                                   time_, failures.size(), fmt::join(failures, "\n  ")));
}

bool Simulation::is_ongoing() const {
  return time_ < def_.end_time * (1.0 - 1e-12);
}

void Simulation::finalize() {}

void Simulation::write_checkpoint(serial::Writer& out) const {
  out("time", time_), out("dt_try", dt_try_), out("hold", hold_), out("steps", steps_);
  fluid::write_checkpoint(out, fluid_);
  out("targets", static_cast<std::uint64_t>(targets_.size()));
  for (const auto& t : targets_) {
    out("target", t->name());
    t->write_state(out);
  }
  out("accelerator", accelerator_ != nullptr);
  if (accelerator_) accelerator_->write_state(out);
}

void Simulation::read_checkpoint(serial::Reader& in) {
  in("time", time_), in("dt_try", dt_try_), in("hold", hold_), in("steps", steps_);
  fluid::read_checkpoint(in, fluid_);
  if (fluid_.walls().size() != offsets_.back())
    in.fail(fmt::format("the fluid has {} wall nodes, the targets {}", fluid_.walls().size(),
                        offsets_.back()));
  std::uint64_t count = 0;
  in("targets", count);
  if (count != targets_.size())
    in.fail(fmt::format("{} targets, not the case's {}", count, targets_.size()));
  for (const auto& t : targets_) {
    std::string name;
    in("target", name);
    if (name != t->name())
      in.fail(fmt::format("target '{}' where the case has '{}'", name, t->name()));
    t->read_state(in);
  }
  bool has_accelerator = false;
  in("accelerator", has_accelerator);
  if (has_accelerator != (accelerator_ != nullptr))
    in.fail("the coupling scheme differs from the case's");
  if (accelerator_) accelerator_->read_state(in);
}

}  // namespace gannet::coupling
