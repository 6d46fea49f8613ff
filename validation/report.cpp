#include "validation/report.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "common/error.hpp"
#include "common/jobs.hpp"

namespace gannet::validation {

Check checked(std::string study, std::string name, std::string reference, std::string value,
              std::string tolerance, bool passed) {
  return {std::move(study), std::move(name),      std::move(reference),
          std::move(value), std::move(tolerance), passed ? Outcome::pass : Outcome::fail};
}

Check reported(std::string study, std::string name, std::string reference, std::string value) {
  return {std::move(study), std::move(name), std::move(reference),
          std::move(value), "report only",   Outcome::info};
}

Check not_measured(std::string study, std::string name, std::string reference, std::string why,
                   std::string tolerance) {
  return {std::move(study),       std::move(name),      std::move(reference),
          "not measured: " + why, std::move(tolerance), Outcome::fail};
}

const char* outcome_text(Outcome o) {
  switch (o) {
    case Outcome::pass:
      return "PASS";
    case Outcome::fail:
      return "FAIL";
    case Outcome::info:
      return "report only";
  }
  return "?";
}

std::string markdown_cell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|')
      out += "\\|";
    else if (c == '\n' || c == '\r')
      out += ' ';
    else
      out += c;
  }
  return out;
}

int exit_status(const std::vector<Check>& checks) {
  const bool failed = std::any_of(checks.begin(), checks.end(),
                                  [](const Check& c) { return c.outcome == Outcome::fail; });
  return failed ? kExitFailure : kExitSuccess;
}

std::string report_markdown(const Report& r) {
  const auto count = [&](Outcome o) {
    return std::count_if(r.checks.begin(), r.checks.end(),
                         [&](const Check& c) { return c.outcome == o; });
  };
  const long passed = count(Outcome::pass), failed = count(Outcome::fail),
             info = count(Outcome::info);
  std::string s = "# gannet validation report\n\n";
  s += fmt::format("- command: `{}`\n", r.command);
  s += fmt::format("- commit: {}\n", r.commit);
  s += fmt::format("- date: {}\n", r.date);
  s += fmt::format("- machine: {}\n", r.machine);
  s += fmt::format("- wall time: {}\n", format_duration(r.wall_s));
  s += fmt::format("- plots: {}\n\n", r.plots_note);
  s += fmt::format("**{}**: {} checks, {} PASS, {} FAIL; {} more {} reported only.\n\n",
                   failed > 0 ? "FAIL" : "PASS", passed + failed, passed, failed, info,
                   info == 1 ? "value" : "values");

  s += "## Checks\n\n| study | check | reference | value | tolerance | result |\n"
       "|---|---|---|---|---|---|\n";
  for (const Check& c : r.checks)
    s += fmt::format("| {} | {} | {} | {} | {} | {} |\n", markdown_cell(c.study),
                     markdown_cell(c.name), markdown_cell(c.reference), markdown_cell(c.value),
                     markdown_cell(c.tolerance),
                     c.outcome == Outcome::fail ? "**FAIL**" : outcome_text(c.outcome));

  if (!r.plots.empty()) {
    s += "\n## Plots\n";
    for (const PlotEntry& p : r.plots) {
      std::string data;
      for (const auto& csv : p.csvs)
        data += fmt::format("{}[`{}`]({})", data.empty() ? "" : ", ", csv, csv);
      s += fmt::format("\n### {}\n\n{} Data: {}.\n\n", p.study, p.caption, data);
      s += p.problem.empty() ? fmt::format("![{}]({})\n", p.study, p.png)
                             : fmt::format("*No plot: {}.*\n", p.problem);
    }
  }

  if (!r.runs.empty()) {
    s += "\n## Runs\n\nEach run is `gannet run CASE --set ... --out runs/<run>`, in a process of "
         "its own.\n\n| run | case | --set | result | wall time | log "
         "|\n|---|---|---|---|---|---|\n";
    for (const RunEntry& e : r.runs) {
      std::string sets;
      for (const auto& o : e.overrides) sets += fmt::format("{}`{}`", sets.empty() ? "" : " ", o);
      s += fmt::format("| {} | {} | {} | {} | {} | [{}]({}) |\n", markdown_cell(e.name),
                       markdown_cell(e.case_name), markdown_cell(sets),
                       e.ok ? e.status : "**" + e.status + "**", format_duration(e.wall_s),
                       markdown_cell(e.log), e.log);
    }
  }

  if (!r.notes.empty()) {
    s += "\n## Definitions and tolerances\n\n";
    for (const auto& n : r.notes) s += "- " + n + "\n";
  }
  return s;
}

}  // namespace gannet::validation
