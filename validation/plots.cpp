// The plots of `gannet validate` (plots.hpp): finding python3 with matplotlib and the scripts,
// and running a script per plot.

#include "validation/plots.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cstdlib>
#include <fstream>
#include <system_error>

#include "common/jobs.hpp"
#include "common/version.hpp"
#include "validation/build.hpp"
#include "validation/format.hpp"

namespace gannet::validation {

namespace {

namespace fs = std::filesystem;

/// How the plots are made: a python3 with matplotlib and the folder of the scripts.
struct Plotter {
  std::string python;  ///< empty when plots are skipped
  fs::path scripts;    ///< validation/plots/
  std::string note;    ///< for the report
};

/// run_and_wait, with the command line written to the log first.
JobResult logged_run(const std::string& program, const std::vector<std::string>& args,
                     const fs::path& log) {
  std::ofstream(log, std::ios::app) << fmt::format("$ {} {}\n", program, fmt::join(args, " "));
  return run_and_wait(program, args, log);
}

fs::path plots_dir() {
  if (const char* env = std::getenv("GANNET_PLOTS_DIR"); env && *env) return env;
  return data_dir() / "plots";
}

Plotter find_plotter(const fs::path& log) {
  Plotter p;
  p.scripts = plots_dir();
  if (!fs::is_regular_file(p.scripts / "gannet_plot.py")) {
    p.note = fmt::format(
        "**skipped**: the plot scripts are not in {}, beside the program (set "
        "GANNET_PLOTS_DIR to the folder validation/plots of the source tree)",
        p.scripts.string());
    return p;
  }
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("GANNET_PYTHON"); env && *env)
    candidates.push_back(env);
  else
    candidates = {"python3", "/usr/bin/python3"};
  for (const auto& c : candidates) {
    if (logged_run(c, {"-c", "import matplotlib, numpy"}, log).ok()) {
      p.python = c;
      p.note = fmt::format("matplotlib, by `{}` running {}", c, p.scripts.string());
      return p;
    }
  }
  std::string tried;
  for (const auto& c : candidates) append(tried, ", ", c);
  p.note = fmt::format(
      "**skipped**: no python3 with matplotlib and numpy (tried {}; install "
      "Debian's python3-matplotlib, or set GANNET_PYTHON). The checks do not "
      "depend on the plots",
      tried);
  return p;
}

}  // namespace

std::string make_plots(const fs::path& out, std::vector<PlotJob>& plots) {
  const fs::path log = out / "plots.log";
  std::error_code ec;
  fs::remove(log, ec);
  for (auto& job : plots) fs::remove(out / job.entry.png, ec);
  const Plotter plotter = find_plotter(log);
  for (auto& job : plots) {
    if (plotter.python.empty()) {
      job.entry.problem = "plots skipped (see above)";
      continue;
    }
    std::vector<std::string> args{(plotter.scripts / job.script).string()};
    for (const auto& csv : job.entry.csvs) args.push_back((out / csv).string());
    args.push_back((out / job.entry.png).string());
    const JobResult r = logged_run(plotter.python, args, log);
    if (!r.ok() || !fs::exists(out / job.entry.png))
      job.entry.problem = fmt::format("{} {}, see plots.log", job.script, r.describe());
  }
  return plotter.note;
}

}  // namespace gannet::validation
