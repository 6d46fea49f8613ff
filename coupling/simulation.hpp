#pragma once
// The coupling loop (DESIGN.md; STYLE.md rule 2): as narrow as preCICE's Participant —
// initialize / advance / is_ongoing / finalize — with the schemes behind it. The only module
// that sees both the fluid and the targets.

#include <memory>
#include <string>
#include <vector>

#include "fluid/fluid_solver.hpp"
#include "structure/target.hpp"

namespace gannet::coupling {

/// How the fluid and the targets exchange data within a step.
enum class Scheme { one_way };

struct CouplingDef {
  Scheme scheme = Scheme::one_way;
  double dt = 0.0;       ///< nominal time step, s (> 0)
  double end_time = 0.0; ///< s (> 0)
  int max_retries = 4;   ///< halvings of dt tried on a failed step before giving up
};

/// What one accepted step did.
struct StepReport {
  long step = 0;          ///< 1-based index of the accepted step
  double time = 0.0;      ///< time at the end of the step, s
  double dt = 0.0;        ///< the time step taken, s
  int retries = 0;        ///< halvings of dt this step needed
  std::size_t penetrations = 0;  ///< particles put back on the fluid side of a wall
  fluid::StepStats fluid; ///< the fluid's statistics
};

class Simulation {
 public:
  /// Takes ownership of the fluid and the targets. @pre def.dt > 0, def.end_time > 0.
  Simulation(const CouplingDef& def, fluid::FluidSolver fluid,
             std::vector<std::unique_ptr<structure::Target>> targets);

  /// Builds the initial mesh at t = 0. @pre called once, before advance().
  void initialize();
  /// Advances one step (of the nominal dt, or less after a failure). Throws NumericalError
  /// with a diagnosis when max_retries halvings did not cure a failed step; the state is then
  /// the last good one.
  StepReport advance();
  /// True while the end time is not reached.
  bool is_ongoing() const;
  /// Ends the run. @pre initialize() was called.
  void finalize();

  double time() const { return time_; }
  long steps() const { return steps_; }
  const fluid::FluidSolver& fluid() const { return fluid_; }
  const std::vector<std::unique_ptr<structure::Target>>& targets() const { return targets_; }
  /// Index range of target k's nodes in the fluid's wall arrays: [offset(k), offset(k + 1)).
  std::size_t wall_offset(std::size_t k) const { return offsets_[k]; }

 private:
  fluid::WallNodes gather_walls() const;
  void scatter_loads();
  std::size_t recover_penetration();

  CouplingDef def_;
  fluid::FluidSolver fluid_;
  std::vector<std::unique_ptr<structure::Target>> targets_;
  std::vector<std::size_t> offsets_;
  double time_ = 0.0;
  double dt_try_ = 0.0;
  long steps_ = 0;
};

}  // namespace gannet::coupling
