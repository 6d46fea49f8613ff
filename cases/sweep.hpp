#pragma once
// `gannet sweep`: a parameter study. The cartesian product of the --vary values, each point a
// `gannet run` of its own in DIR/<point>/, run N at a time here or one per Slurm array task; then
// DIR/sweep.csv gathers one row per point: its values, its exit code and the summary of its run
// (postproc/run_summary.hpp). DIR/sweep.toml records the sweep, so that any process can run a
// point of it, resume it or gather it. docs/sweeps.md describes the files.

#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace gannet::cases {

/// One varied value: a --set PATH and its values, each as TOML text.
struct SweepAxis {
  std::string path;                 ///< dotted, as for --set: "body.bird.velocity"
  std::vector<std::string> values;  ///< "[0,-50]", "6e-3", ...; at least one
};

/// Parses --vary "PATH=V1,V2,...": the values are split at the commas outside brackets, braces
/// and quotes, so that "body.bird.velocity=[0,-50],[0,-100]" has two. Throws InputError naming
/// the option when PATH or a value is empty.
SweepAxis parse_vary(const std::string& text);

/// One point of a sweep: the name of its folder and its value on each axis, in the axes' order.
struct SweepPoint {
  std::string name;                 ///< "p00", "p01", ...
  std::vector<std::string> values;  ///< one per axis
};

/// A sweep, as DIR/sweep.toml records it.
struct Sweep {
  std::string case_file;               ///< the case's copy in DIR: its file name
  std::vector<std::string> overrides;  ///< the --set of every point, before its own values
  std::vector<SweepAxis> axes;
  std::vector<SweepPoint> points;  ///< the cartesian product of the axes, the first axis slowest
  /// The --set PATH=VALUE of point k: the overrides, then one per axis. @pre k < points.size().
  std::vector<std::string> point_overrides(std::size_t k) const;
};

/// The cartesian product of `axes`, the first axis slowest, named p0, p1, ... (zero-padded to
/// at least 2 digits, so that the folders sort in order).
std::vector<SweepPoint> sweep_points(const std::vector<SweepAxis>& axes);

/// What a new sweep is made of.
struct SweepDef {
  std::filesystem::path case_file;     ///< the case file; empty: the built-in default case
  std::vector<std::string> overrides;  ///< --set PATH=VALUE for every point, in order
  std::vector<std::string> vary;       ///< --vary PATH=V1,V2,..., at least one
};

/// Plans the sweep of `def` into `dir` and writes DIR/sweep.toml and the case's copy there.
/// Every point's case is read and resolved first, so that a bad path or value is an InputError
/// (exit 2) before anything is written or run. A DIR that already holds the same sweep is kept
/// (its points that succeeded are not run again); one that holds another sweep is an InputError.
Sweep create_sweep(const std::filesystem::path& dir, const SweepDef& def);

/// Reads DIR/sweep.toml; throws InputError when it is missing or malformed.
Sweep read_sweep(const std::filesystem::path& dir);

/// How the points run.
struct SweepRunOptions {
  /// The gannet program that runs the points: this one by default; a caller that is not the
  /// gannet program (a Python binding) gives gannet's path.
  std::string program = "/proc/self/exe";
  unsigned jobs = 1;             ///< points at a time (>= 1)
  std::FILE* progress = stderr;  ///< the progress line; nullptr for none
};

/// Runs the points of the sweep in `dir` that have not succeeded yet (never run, failed, or
/// interrupted), `jobs` at a time, each as `program run` into DIR/<point>/ with its log there,
/// then gathers DIR/sweep.csv. Returns 0 when every point succeeded, 1 otherwise.
int run_sweep(const std::filesystem::path& dir, const SweepRunOptions& options);

/// Runs point `task` (0-based, the Slurm array index) of the sweep in `dir`, whatever its state,
/// in this process's turn; returns the run's exit code (1 when it could not be started). Throws
/// InputError when `task` is not a point of the sweep.
int run_sweep_task(const std::filesystem::path& dir, std::size_t task,
                   const SweepRunOptions& options);

/// What gather_sweep found.
struct SweepTally {
  std::size_t done = 0;             ///< points whose run exited 0
  std::size_t failed = 0;           ///< points whose run exited otherwise
  std::size_t missing = 0;          ///< points never run, or still running
  std::vector<std::size_t> to_run;  ///< the indices of the failed and missing points
};

/// Writes DIR/sweep.csv: a header, then one row per point in the sweep's order: `point`, one
/// column per axis (its value as given), `status` (done, failed, missing), `exit_code`, the
/// summary of its run (postproc::summary_columns; empty fields where not measured) and `wall_s`.
/// The same points give the same file whatever order they ran in, but for `wall_s`.
SweepTally gather_sweep(const std::filesystem::path& dir);

/// Writes DIR/slurm/array.sbatch (a job array of one task per point, `jobs` at a time (0: no
/// limit), each
/// `program sweep DIR --task $SLURM_ARRAY_TASK_ID`), DIR/slurm/gather.sbatch (`program sweep
/// DIR --gather`) and DIR/slurm/submit.sh (submits the array, then the gather after it).
/// Returns the path of submit.sh.
std::filesystem::path write_slurm(const std::filesystem::path& dir, const Sweep& sweep,
                                  const std::string& program, unsigned jobs);

}  // namespace gannet::cases
