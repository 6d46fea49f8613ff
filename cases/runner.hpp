#pragma once
// Running a resolved case: builds the fluid, the targets and the coupling, runs the time loop and
// writes every output of the README into the output folder, with its checkpoints; and resuming a
// run from its last checkpoint (README, "Restart").

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cases/case_def.hpp"
#include "coupling/simulation.hpp"
#include "postproc/history.hpp"
#include "structure/target.hpp"

namespace gannet::cases {

/// How a run is stopped early, for the tests of checkpoints and resumption.
struct RunControl {
  /// After this step (the run's count, 1-based), stop as SIGTERM stops it: a checkpoint, then
  /// kExitTerminated. 0: never.
  long stop_after_step = 0;
  /// After this step, end at once by SIGKILL, as a killed job ends: no checkpoint, no message.
  /// 0: never.
  long kill_after_step = 0;
};

/// The columns of history.csv for the case and its built simulation (README, "The outputs").
std::vector<std::string> history_columns(const CaseDef& def, const coupling::Simulation& sim);

/// A run of a resolved case that its caller steps (the Python module) or runs to its end
/// (run_case, resume_run). It writes what `gannet run --out DIR` writes, or nothing.
class Run {
 public:
  struct Options {
    /// The run's folder, taken over (prepare_run_folder) and locked while the Run lives; empty:
    /// nothing is written (no files, frames or checkpoints).
    std::filesystem::path out_dir;
    /// Targets built by the caller (a Python target), after the case's, in order. A run with
    /// any cannot be resumed from the command line, whose case file does not hold them.
    std::vector<std::unique_ptr<structure::Target>> extra_targets;
    /// Keeps history.csv's rows in memory as well (history()).
    bool keep_history = false;
    /// The progress line on stderr, when the case asks for it (output.progress).
    bool progress = true;
    RunControl control;
  };
  /// Builds the simulation and its initial mesh; with an out_dir, writes case.resolved.toml,
  /// row 0 of history.csv and frame 0. Throws InputError when out_dir is unusable,
  /// EnvironmentError when writing fails.
  Run(const CaseDef& def, Options options);
  /// Resumes the run in `run_dir` (resume_run).
  static std::unique_ptr<Run> resume(const std::filesystem::path& run_dir,
                                     const RunControl& control = {});
  ~Run();
  Run(const Run&) = delete;
  Run& operator=(const Run&) = delete;

  /// True while the end time is not reached.
  bool ongoing() const;
  /// One accepted step and its outputs: the history row, a frame when one is due, a checkpoint
  /// when one is due. After the last step, the run ends as `gannet run` ends it: the last
  /// checkpoint, the render the case asks for and the closing line. Throws NumericalError
  /// after writing the last good state. @pre ongoing().
  coupling::StepReport step();
  /// To the end, as `gannet run`: SIGINT and SIGTERM stop it with a checkpoint. Returns
  /// kExitSuccess, kExitNumerical (the last good state written), kExitInterrupted or
  /// kExitTerminated.
  int run();

  const CaseDef& def() const;
  const coupling::Simulation& simulation() const;
  /// The rows of history.csv so far. @pre Options::keep_history.
  const postproc::History& history() const;

  struct Impl;

 private:
  explicit Run(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// Runs `def` (resolved by resolve_case) into `out_dir`, which it takes over
/// (prepare_run_folder). Returns kExitSuccess; kExitNumerical after writing the last good state;
/// kExitInterrupted or kExitTerminated after SIGINT or SIGTERM, with a checkpoint at the end of
/// the step. Throws InputError when out_dir is unusable, EnvironmentError when writing fails.
int run_case(const CaseDef& def, const std::filesystem::path& out_dir,
             const RunControl& control = {});

/// Resumes the run in `run_dir` from its newest whole checkpoint, with the case it ran
/// (case.resolved.toml), and appends to its outputs: the result is the one of the run not
/// stopped. Returns as run_case; kExitSuccess at once when the run was complete. Throws
/// InputError when `run_dir` is not a run folder, has no checkpoint, or was changed since.
int resume_run(const std::filesystem::path& run_dir, const RunControl& control = {});

}  // namespace gannet::cases
