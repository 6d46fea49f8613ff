#pragma once
// `gannet validate`: runs the validation studies of docs/validation.md as child `gannet run`
// processes, measures them against their references, and writes a PNG and its CSV per study and
// report.md into an output folder (docs/validation.md).

#include <filesystem>
#include <string>
#include <vector>

namespace gannet::validation {

/// The studies, in report order: speed, similarity, convergence, profile, birds, gate.
const std::vector<std::string>& study_names();

/// The studies to run: `names` in report order, or, when empty, every study (with `quick`, all
/// but birds and gate). Throws InputError naming an unknown study and listing the known ones.
std::vector<std::string> select_studies(const std::vector<std::string>& names, bool quick);

/// What `gannet validate` is asked to do.
struct ValidateOptions {
  std::vector<std::string> studies;                  ///< empty: every study (see select_studies)
  bool quick = false;                                ///< the reduced set for CI
  std::filesystem::path out_dir = "validation_out";  ///< created if needed; must be writable
  unsigned jobs = 0;                       ///< parallel runs, >= 1; 0: the number of cores
  std::string program = "/proc/self/exe";  ///< the gannet executable the runs use
  std::string command;                     ///< the command line, for the report
};

/// Runs the studies and writes out_dir/report.md, the CSVs and the PNGs. Returns kExitSuccess
/// when every check passes, kExitFailure (1) when one fails. Throws InputError for an unknown
/// study or an output folder that cannot be written, before anything runs.
int validate(const ValidateOptions& options);

}  // namespace gannet::validation
