#pragma once
// The coupling loop (docs/design.md): as narrow as preCICE's Participant —
// initialize / advance / is_ongoing / finalize — with the schemes behind it. The only module
// that sees both the fluid and the targets.
//
// Dirichlet-Neumann: the targets give the wall (positions and velocities at t^{n+1}), the fluid
// gives the wall loads. The implicit schemes iterate on the interface vector (wall-node
// displacements from t = 0 and velocities times the nominal dt), from checkpoints of both
// sides at t^n; the fluid is given the relaxed wall, the targets are driven by the fluid's loads.

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "coupling/accelerator.hpp"
#include "fluid/fluid_solver.hpp"
#include "structure/target.hpp"

namespace gannet::coupling {

/// How the fluid and the targets exchange data within a step.
enum class Scheme {
  one_way,             ///< the targets' walls as they are; for rigid fixed targets
  explicit_staggered,  ///< one exchange: the wall predicted from the targets' state at t^n
  implicit_aitken,     ///< block Gauss-Seidel iterations with Aitken relaxation
  iqn_ils,             ///< block Gauss-Seidel iterations with IQN-ILS
};

/// The case-file name of a scheme: "one_way", "explicit", "implicit" or "iqn_ils".
std::string_view scheme_name(Scheme scheme);
/// The scheme of a case-file name, or nullopt when there is none.
std::optional<Scheme> scheme_from_name(std::string_view name);

struct CouplingDef {
  Scheme scheme = Scheme::one_way;
  double dt = 0.0;        ///< nominal time step, s (> 0)
  double end_time = 0.0;  ///< s (> 0)
  int max_retries = 4;    ///< halvings of dt tried on a failed step before giving up
  int hold_steps = 4;     ///< accepted steps at a reduced dt before it doubles back, >= 0
  double omega = 0.5;     ///< implicit, iqn_ils: relaxation of the first iteration, in (0, 1]
  double tolerance =
      1e-6;  ///< implicit, iqn_ils: relative interface residual that ends a step, in (0, 1)
  int max_iterations = 20;  ///< implicit, iqn_ils: coupling iterations per step, >= 1
  int reuse = 5;            ///< iqn_ils: past steps whose columns are reused, >= 0
};

/// What one accepted step did.
struct StepReport {
  long step = 0;                      ///< 1-based index of the accepted step
  double time = 0.0;                  ///< time at the end of the step, s
  double dt = 0.0;                    ///< the time step taken, s
  int retries = 0;                    ///< halvings of dt this step needed
  std::vector<std::string> failures;  ///< why each retried attempt failed, one line each
  std::size_t penetrations = 0;       ///< particles put back on the fluid side of a wall
  int coupling_iterations =
      0;  ///< fluid-structure exchanges of the accepted attempt (1 unless implicit)
  /// Relative interface residual |H(x) - x| / |H(x)| of the last exchange: 0 for one_way; for
  /// explicit, the mismatch of the predicted wall and the targets' wall after the step
  double coupling_residual = 0.0;
  bool coupling_converged = true;  ///< false when max_iterations ended the step above the tolerance
  fluid::StepStats fluid;          ///< the fluid's statistics (of the accepted iteration)
};

class Simulation {
 public:
  /// Takes ownership of the fluid and the targets. @pre def.dt > 0, def.end_time > 0, and for
  /// the implicit schemes 0 < omega <= 1, 0 < tolerance < 1, max_iterations >= 1, reuse >= 0.
  Simulation(const CouplingDef& def, fluid::FluidSolver fluid,
             std::vector<std::unique_ptr<structure::Target>> targets);
  ~Simulation();

  /// Builds the initial mesh at t = 0. @pre called once, before advance().
  void initialize();
  /// Advances one step (of the nominal dt, or less after a failure). Throws NumericalError
  /// with a diagnosis when max_retries halvings did not cure a failed step; the state is then
  /// the last good one. A step whose coupling did not converge is accepted and reported.
  StepReport advance();
  /// True while the end time is not reached.
  bool is_ongoing() const;
  /// Ends the run. @pre initialize() was called.
  void finalize();

  /// Writes the run's state between two steps into a checkpoint: the time, the step count, the
  /// time-step controller, the fluid, every target and the accelerator's history, bit for bit.
  /// @pre initialize() was called.
  void write_checkpoint(serial::Writer& out) const;
  /// Reads what write_checkpoint() wrote into a simulation built from the same case and
  /// initialized: it then goes on exactly as the one that wrote it would have. Throws
  /// serial::FormatError when the checkpoint does not fit this simulation.
  void read_checkpoint(serial::Reader& in);

  double time() const { return time_; }
  long steps() const { return steps_; }
  const CouplingDef& def() const { return def_; }
  const fluid::FluidSolver& fluid() const { return fluid_; }
  const std::vector<std::unique_ptr<structure::Target>>& targets() const { return targets_; }
  /// Index range of target k's nodes in the fluid's wall arrays: [offset(k), offset(k + 1)).
  std::size_t wall_offset(std::size_t k) const { return offsets_[k]; }
  /// The size of the interface vector: 4 per wall node (2 displacements, 2 velocities).
  std::size_t interface_size() const { return 4 * offsets_.back(); }

 private:
  fluid::WallNodes gather_walls() const;
  void scatter_loads();
  std::size_t recover_penetration();
  /// The targets' walls now, as an interface vector.
  InterfaceVector read_interface() const;
  /// The wall at t^n + dt predicted from the targets' state at t^n: x + dt v, and v.
  InterfaceVector predict_interface(double dt) const;
  /// The fluid's walls for an interface vector.
  fluid::WallNodes walls_of(const InterfaceVector& x) const;
  /// One exchange: the fluid steps with `walls`, its loads go to the targets, which advance.
  fluid::StepStats exchange(double dt, const fluid::WallNodes& walls);
  /// The step t^n -> t^n + dt by the scheme, from the checkpoints taken at t^n.
  StepReport step_explicit(double dt);
  StepReport step_implicit(double dt);
  void restore_checkpoints();
  /// Throws NumericalError when the step just taken left no good state: the fluid's area
  /// collapsed (its particles all put back on a wall they crossed), a non-finite energy.
  void check_step(const StepReport& report, double area_before) const;

  CouplingDef def_;
  fluid::FluidSolver fluid_;
  std::vector<std::unique_ptr<structure::Target>> targets_;
  std::vector<std::size_t> offsets_;
  fluid::WallNodes wall_layout_;              ///< owners and segments; positions at t = 0, m
  fluid::FluidSolver::State checkpoint_;      ///< the fluid at t^n
  std::unique_ptr<Accelerator> accelerator_;  ///< implicit schemes only
  double residual_floor_ = 0.0;               ///< floor of |H(x)| in the relative residual, m
  double time_ = 0.0;
  double dt_try_ = 0.0;  ///< the dt the next step tries first, s
  int hold_ = 0;         ///< accepted steps still to take at dt_try_ before it doubles
  long steps_ = 0;
};

}  // namespace gannet::coupling
