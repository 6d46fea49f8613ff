#include "coupling/simulation.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>

#include "common/error.hpp"

namespace gannet::coupling {

Simulation::Simulation(const CouplingDef& def, fluid::FluidSolver fluid,
                       std::vector<std::unique_ptr<structure::Target>> targets)
    : def_(def), fluid_(std::move(fluid)), targets_(std::move(targets)), dt_try_(def.dt) {
  GANNET_ASSERT(def.dt > 0.0 && def.end_time > 0.0);
}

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
    const auto b = static_cast<std::ptrdiff_t>(offsets_[k]), e = static_cast<std::ptrdiff_t>(offsets_[k + 1]);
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
    for (const auto& t : targets_) moved += t->recover_penetration(x0, y0, x, y, clearance);
    return moved;
  });
}

void Simulation::initialize() {
  offsets_.assign(1, 0);
  for (const auto& t : targets_) offsets_.push_back(offsets_.back() + t->wall().x.size());
  fluid_.initialize(gather_walls());
  scatter_loads();
}

StepReport Simulation::advance() {
  // The one-way scheme: the fixed targets give their walls, the fluid steps, the loads go back.
  const double dt_nominal = std::min(def_.dt, def_.end_time - time_ + 1e-15 * def_.end_time);
  double dt = std::min(dt_try_, dt_nominal);
  std::vector<std::string> failures;
  for (int attempt = 0; attempt <= def_.max_retries; ++attempt, dt *= 0.5) {
    for (auto& t : targets_) t->save_state();
    try {
      StepReport report;
      report.fluid = fluid_.step(dt, gather_walls());
      report.penetrations = recover_penetration();
      scatter_loads();
      for (auto& t : targets_) t->advance(dt);
      time_ += dt;
      report.step = ++steps_;
      report.time = time_;
      report.dt = dt;
      report.retries = attempt;
      dt_try_ = std::min(def_.dt, 2.0 * dt);  // grow back towards the nominal step
      return report;
    } catch (const NumericalError& e) {
      for (auto& t : targets_) t->restore_state();
      failures.push_back(fmt::format("dt = {:.4g} s: {}", dt, e.what()));
    }
  }
  throw NumericalError(fmt::format("step {} from t = {:.6g} s failed {} times:\n  {}", steps_ + 1, time_,
                                   failures.size(), fmt::join(failures, "\n  ")));
}

bool Simulation::is_ongoing() const { return time_ < def_.end_time * (1.0 - 1e-12); }

void Simulation::finalize() {}

}  // namespace gannet::coupling
