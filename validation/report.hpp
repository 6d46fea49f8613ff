#pragma once
// The checks of `gannet validate` and report.md: a table of every check with its reference, its
// value, its tolerance and PASS / FAIL, the plots, the runs with their wall times, the commit and
// the date.

#include <string>
#include <vector>

namespace gannet::validation {

/// A check's result; `info` is a value that is reported and not checked.
enum class Outcome { pass, fail, info };

/// One row of the report's table.
struct Check {
  std::string study;      ///< the study it belongs to: "speed", ..., "bookkeeping"
  std::string name;       ///< what is measured, e.g. "plateau, u0 = 10 m/s"
  std::string reference;  ///< what it is compared with, e.g. "½ ρ u0² = 50 kPa"
  std::string value;      ///< what was measured, with its unit or as a ratio
  std::string tolerance;  ///< e.g. "within 3%"; "report only" for Outcome::info
  Outcome outcome = Outcome::info;
};

/// A check that passes when `passed`.
Check checked(std::string study, std::string name, std::string reference, std::string value,
              std::string tolerance, bool passed);
/// A value that is reported only.
Check reported(std::string study, std::string name, std::string reference, std::string value);
/// A check that could not be measured (a failed run, missing data): a FAIL whose value says why.
Check not_measured(std::string study, std::string name, std::string reference, std::string why,
                   std::string tolerance);

/// "PASS", "FAIL" or "report only".
const char* outcome_text(Outcome o);

/// A plot of the report: its PNG, the CSV files behind it, and what happened to it.
struct PlotEntry {
  std::string study;              ///< the study it shows
  std::string png;                ///< file name, relative to the report's folder
  std::vector<std::string> csvs;  ///< the data behind it, relative to the report's folder
  std::string caption;            ///< one line on what it shows
  std::string problem;            ///< empty when the PNG was written, else why not
};

/// One run of the report's run table.
struct RunEntry {
  std::string name;                    ///< its folder under runs/
  std::string case_name;               ///< the case file it ran
  std::vector<std::string> overrides;  ///< its --set PATH=VALUE
  std::string status;                  ///< "exit 0", "exit 3", "killed by signal 11 (...)"
  bool ok = false;                     ///< exited 0
  double wall_s = 0.0;                 ///< its wall time, s
  std::string log;                     ///< its log, relative to the report's folder
};

/// Everything report.md holds.
struct Report {
  std::string command;        ///< the command line that made it
  std::string commit;         ///< the git commit gannet was built from
  std::string date;           ///< when it ran, UTC
  std::string machine;        ///< cores and parallel runs
  double wall_s = 0.0;        ///< the whole validation's wall time, s
  std::string plots_note;     ///< how the plots were made, or why they were skipped
  std::vector<Check> checks;  ///< in table order
  std::vector<PlotEntry> plots;
  std::vector<RunEntry> runs;
  std::vector<std::string> notes;  ///< definitions and the reasons for the tolerances (Markdown)
};

/// The report as Markdown.
std::string report_markdown(const Report& report);

/// The exit status of `gannet validate`: kExitFailure (1) when a check fails, else kExitSuccess.
int exit_status(const std::vector<Check>& checks);

/// A table cell: '|' escaped, line breaks as spaces.
std::string markdown_cell(const std::string& text);

}  // namespace gannet::validation
