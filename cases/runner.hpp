#pragma once
// Running a resolved case: builds the fluid, the targets and the coupling, runs the time loop and
// writes every output of the README into the output folder, with its checkpoints; and resuming a
// run from its last checkpoint (README, "Restart").

#include <filesystem>
#include <string>
#include <vector>

#include "cases/case_def.hpp"
#include "coupling/simulation.hpp"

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
