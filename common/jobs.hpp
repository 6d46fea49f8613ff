#pragma once
// Several child processes at a time, for `gannet validate` and `gannet sweep`: each run is
// `gannet run ...` in a process of its own (common/subprocess.hpp), its output captured in a log
// file, with a progress line. A run that fails or crashes is a result, never an exception.

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace gannet {

/// One child process: `program args...`, with its standard output and error in `log`.
struct Job {
  std::string name;               ///< names it in the progress line
  std::vector<std::string> args;  ///< the arguments after the program's name
  std::filesystem::path log;      ///< standard output and error, replaced; its folder must exist
  double weight = 1.0;            ///< its estimated cost (> 0, any unit): the ETA, heaviest first
};

/// How a child process ended.
struct JobResult {
  int exit_code = -1;   ///< its exit status, -1 when it did not exit normally
  int signal = 0;       ///< the signal that killed it, 0 if none
  double wall_s = 0.0;  ///< its wall time, s
  std::string error;    ///< why it could not be started, empty when it was
  bool ok() const { return exit_code == 0; }
  /// "exit 0", "exit 3", "killed by signal 11 (Segmentation fault)" or "not started: ...".
  std::string describe() const;
};

/// Runs the jobs as child processes of `program` (a path; "/proc/self/exe" for this program),
/// at most `parallel` (>= 1) at a time, heaviest first, standard input from /dev/null. Writes a
/// progress line (runs done / total, the ETA from the weights and from the `t = ... / ... s`
/// progress the runs print) to `progress`, or nothing when it is nullptr, starting with `label`
/// ("gannet validate"). Returns one result per job, in the order of `jobs`.
std::vector<JobResult> run_jobs(const std::string& program, const std::vector<Job>& jobs,
                                unsigned parallel, std::FILE* progress, const std::string& label);

/// Runs `program args...` (program looked up in PATH when it has no '/') and waits for it; its
/// standard output and error are appended to `log`.
JobResult run_and_wait(const std::string& program, const std::vector<std::string>& args,
                       const std::filesystem::path& log);

/// The progress of a `gannet run` from the tail of its log: the last "t = A / B s" as A / B in
/// [0, 1], 0 when there is none yet.
double run_fraction_from_log(const std::string& log_tail);

/// A duration for people: "42 s", "3 min 05 s", "1 h 02 min".
std::string format_duration(double seconds);

}  // namespace gannet
