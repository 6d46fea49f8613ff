#include "cases/sweep.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <toml++/toml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <sstream>
#include <thread>

#include "cases/case_reader.hpp"
#include "cases/default_case.hpp"
#include "cases/scenario.hpp"
#include "common/atomic_file.hpp"
#include "common/error.hpp"
#include "common/jobs.hpp"
#include "common/version.hpp"
#include "postproc/run_summary.hpp"

namespace gannet::cases {

namespace fs = std::filesystem;

namespace {

constexpr const char* kManifest = "sweep.toml";
constexpr const char* kPointRecord = "sweep_point.toml";  ///< in DIR/<point>/: how its run ended
constexpr const char* kPointLog = "log.txt";              ///< in DIR/<point>/: its run's output

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// `s` quoted for a POSIX shell: '...' with every ' written as '\''.
std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// A CSV field: as it is, or quoted when it holds a comma, a quote or a line break.
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string csv_number(double v) {
  return std::isfinite(v) ? fmt::format("{}", v) : "";
}

InputError sweep_error(const fs::path& dir, const std::string& problem, const std::string& fix) {
  return InputError({(dir / kManifest).string(), 0}, "", problem, fix);
}

/// The case text and its file name: the case file's, or the built-in default case's.
std::pair<std::string, std::string> case_source(const fs::path& case_file) {
  if (case_file.empty()) return {cases::kDefaultCaseText, cases::kDefaultCaseName};
  std::error_code ec;
  if (!fs::is_regular_file(case_file, ec))
    throw InputError({case_file.string(), 0}, "", "the case file does not exist",
                     "Give the path of a case file (cases/*.toml), or none for the default case");
  return {read_text(case_file), case_file.filename().string()};
}

/// The case of point k, read from the copy in `dir` and resolved. Throws InputError.
CaseDef point_case(const fs::path& dir, const Sweep& sweep, std::size_t k) {
  return resolve_case(read_case_file(dir / sweep.case_file, sweep.point_overrides(k)));
}

/// DIR/sweep.toml without its header: what says whether two sweeps are the same.
std::string manifest_body(const Sweep& s) {
  std::string t;
  const auto str = [](const std::string& v) { return toml::value<std::string>(v); };
  const auto list = [&](const std::vector<std::string>& v) {
    std::vector<std::string> quoted;
    for (const auto& x : v) {
      std::ostringstream os;
      os << str(x);
      quoted.push_back(os.str());
    }
    return fmt::format("[{}]", fmt::join(quoted, ", "));
  };
  std::ostringstream cf;
  cf << str(s.case_file);
  t += fmt::format("case = {}\noverrides = {}\n", cf.str(), list(s.overrides));
  for (const auto& a : s.axes) {
    std::ostringstream p;
    p << str(a.path);
    t += fmt::format("\n[[vary]]\npath = {}\nvalues = {}\n", p.str(), list(a.values));
  }
  for (const auto& pt : s.points) {
    std::ostringstream n;
    n << str(pt.name);
    t += fmt::format("\n[[point]]\nname = {}\nvalues = {}\n", n.str(), list(pt.values));
  }
  return t;
}

std::string manifest_text(const Sweep& s) {
  return fmt::format(
             "# gannet sweep: the sweep in this folder (docs/sweeps.md). Each point runs `gannet "
             "run {} --set ... --out <point>`\n# with the overrides, then its values. Written by "
             "{}.\n",
             s.case_file, version_line()) +
         manifest_body(s);
}

std::vector<std::string> string_list(const toml::node* n, const fs::path& dir, const char* what) {
  const toml::array* a = n ? n->as_array() : nullptr;
  if (!a) throw sweep_error(dir, fmt::format("'{}' is not an array of strings", what), "");
  std::vector<std::string> out;
  for (const auto& e : *a) {
    const auto v = e.value<std::string>();
    if (!v)
      throw sweep_error(dir, fmt::format("'{}' holds a value that is not a string", what), "");
    out.push_back(*v);
  }
  return out;
}

/// How a point's run ended, from DIR/<point>/sweep_point.toml.
struct PointRecord {
  int exit_code = -1;
  double wall_s = std::numeric_limits<double>::quiet_NaN();
};

std::optional<PointRecord> read_point_record(const fs::path& point_dir) {
  std::error_code ec;
  if (!fs::is_regular_file(point_dir / kPointRecord, ec)) return std::nullopt;
  try {
    const toml::table t = toml::parse_file((point_dir / kPointRecord).string());
    PointRecord r;
    r.exit_code = static_cast<int>(t["exit_code"].value_or(std::int64_t{-1}));
    r.wall_s = t["wall_s"].value_or(r.wall_s);
    return r;
  } catch (const toml::parse_error&) {
    return std::nullopt;  // half-written by hand, or damaged: run it again
  }
}

void write_point_record(const fs::path& point_dir, const JobResult& r) {
  write_file_atomically(
      point_dir / kPointRecord,
      fmt::format("# gannet sweep: how this point's run ended\nexit_code = {}\nwall_s = {}\n"
                  "status = \"{}\"\n",
                  r.exit_code, r.wall_s, r.describe()));
}

/// The job that runs point k: `program run CASE --set ... --out DIR/<point>`.
Job point_job(const fs::path& dir, const Sweep& sweep, std::size_t k, double weight) {
  const fs::path point_dir = dir / sweep.points[k].name;
  Job job;
  job.name = sweep.points[k].name;
  job.args = {"run", (dir / sweep.case_file).string()};
  for (const auto& o : sweep.point_overrides(k)) job.args.insert(job.args.end(), {"--set", o});
  job.args.insert(job.args.end(), {"--out", point_dir.string()});
  job.log = point_dir / kPointLog;
  job.weight = weight;
  return job;
}

/// A point's cost for the ETA and the order: steps x particles^1.22 (bench/RESULTS.md).
double point_weight(const CaseDef& def) {
  const double h = def.fluid.spacing;
  double area = 0.0;
  for (const auto& b : def.bodies) area += body_area(b);
  return std::pow(std::max(area / (h * h), 1.0), 1.22) * def.time.end.value() / def.time.dt.value();
}

/// Prepares point k to run: its folder, and no record of an earlier run of it.
void prepare_point(const fs::path& dir, const Sweep& sweep, std::size_t k) {
  const fs::path point_dir = dir / sweep.points[k].name;
  fs::create_directories(point_dir);
  std::error_code ec;
  fs::remove(point_dir / kPointRecord, ec);
}

/// The summary inputs of a resolved case: its point probes, its targets and its fastest body.
postproc::SummaryInputs summary_inputs(const CaseDef& def) {
  postproc::SummaryInputs in;
  for (const auto& p : def.probes)
    if (p.type == "point") in.probes.push_back(p.name);
  for (const auto& t : def.targets) in.targets.push_back(t.name);
  in.density = def.fluid.density;
  const BodyDef* fastest = nullptr;
  for (const auto& b : def.bodies)
    if (!fastest || norm(b.velocity) > norm(fastest->velocity)) fastest = &b;
  if (fastest && norm(fastest->velocity) > 0.0) {
    in.speed = norm(fastest->velocity);
    in.direction = (1.0 / in.speed) * fastest->velocity;
    in.extent = body_extent(*fastest, in.direction);
  }
  return in;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

SweepAxis parse_vary(const std::string& text) {
  const SourceLocation where{"--vary " + text, 0};
  const std::string fix =
      "Write --vary PATH=V1,V2,... with a dotted PATH as for --set and TOML values, e.g. "
      "--vary 'body.bird.velocity=[0,-50],[0,-100]' --vary fluid.spacing=6e-3,4e-3";
  const auto eq = text.find('=');
  SweepAxis axis;
  axis.path = trim(eq == std::string::npos ? text : text.substr(0, eq));
  if (eq == std::string::npos || axis.path.empty())
    throw InputError(where, "", "no PATH=VALUES", fix);
  int depth = 0;
  char quote = 0;
  std::string value;
  const std::string rest = text.substr(eq + 1);
  for (std::size_t i = 0; i <= rest.size(); ++i) {
    const char c = i < rest.size() ? rest[i] : ',';
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '[' || c == '{') {
      ++depth;
    } else if (c == ']' || c == '}') {
      --depth;
    } else if (c == ',' && depth == 0) {
      if (trim(value).empty())
        throw InputError(where, axis.path, "an empty value in the list", fix);
      axis.values.push_back(trim(value));
      value.clear();
      continue;
    }
    if (i < rest.size()) value += c;
  }
  if (quote || depth != 0)
    throw InputError(where, axis.path, "an unclosed bracket or quote in the values", fix);
  return axis;
}

std::vector<SweepPoint> sweep_points(const std::vector<SweepAxis>& axes) {
  std::size_t n = axes.empty() ? 0 : 1;
  for (const auto& a : axes) n *= a.values.size();
  const int width = std::max(2, static_cast<int>(std::to_string(n == 0 ? 0 : n - 1).size()));
  std::vector<SweepPoint> points(n);
  for (std::size_t k = 0; k < n; ++k) {
    points[k].name = fmt::format("p{:0{}d}", k, width);
    std::size_t rest = k;
    points[k].values.resize(axes.size());
    for (std::size_t a = axes.size(); a-- > 0;) {  // the last axis fastest
      points[k].values[a] = axes[a].values[rest % axes[a].values.size()];
      rest /= axes[a].values.size();
    }
  }
  return points;
}

std::vector<std::string> Sweep::point_overrides(std::size_t k) const {
  std::vector<std::string> o = overrides;
  for (std::size_t a = 0; a < axes.size(); ++a)
    o.push_back(axes[a].path + "=" + points.at(k).values[a]);
  return o;
}

Sweep create_sweep(const fs::path& dir, const SweepDef& def) {
  if (def.vary.empty())
    throw InputError({"command line", 0}, "", "a new sweep needs at least one --vary",
                     "Add --vary PATH=V1,V2,..., or give the folder of an existing sweep");
  Sweep sweep;
  const auto [text, file_name] = case_source(def.case_file);
  sweep.case_file = file_name;
  sweep.overrides = def.overrides;
  for (const auto& v : def.vary) sweep.axes.push_back(parse_vary(v));
  sweep.points = sweep_points(sweep.axes);
  // Every point's case, checked before anything is written: a bad path or value is exit 2.
  for (std::size_t k = 0; k < sweep.points.size(); ++k)
    resolve_case(read_case_string(text,
                                  def.case_file.empty() ? "<default case>" : def.case_file.string(),
                                  sweep.point_overrides(k)));

  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw InputError({"--out " + dir.string(), 0}, "",
                     fmt::format("cannot create the sweep folder: {}",
                                 ec ? ec.message() : "a file of that name exists"),
                     "Choose a folder that you can write, with --out DIR");
  if (fs::is_regular_file(dir / kManifest, ec)) {
    const Sweep old = read_sweep(dir);
    if (manifest_body(old) != manifest_body(sweep) || read_text(dir / old.case_file) != text)
      throw sweep_error(dir, "the folder holds another sweep (another case, --set or --vary)",
                        "Choose another --out DIR, or run `gannet sweep DIR` to resume that one");
    return old;  // the same sweep: resumed
  }
  write_file_atomically(dir / sweep.case_file, text);
  write_file_atomically(dir / kManifest, manifest_text(sweep));
  return sweep;
}

Sweep read_sweep(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_regular_file(dir / kManifest, ec))
    throw sweep_error(dir, fmt::format("'{}' holds no sweep (no {})", dir.string(), kManifest),
                      "Give the --out folder of a sweep, or start one with gannet sweep CASE "
                      "--vary PATH=V1,V2,... --out DIR");
  toml::table t;
  try {
    t = toml::parse_file((dir / kManifest).string());
  } catch (const toml::parse_error& e) {
    throw sweep_error(dir, fmt::format("not a sweep manifest: {}", e.description()),
                      "Start the sweep again in a new folder");
  }
  Sweep s;
  s.case_file = t["case"].value_or(std::string());
  if (s.case_file.empty() || !fs::is_regular_file(dir / s.case_file, ec))
    throw sweep_error(dir, "the manifest names no case file that is in the folder",
                      "Start the sweep again in a new folder");
  s.overrides = string_list(t.get("overrides"), dir, "overrides");
  if (const toml::array* vary = t["vary"].as_array())
    for (const auto& v : *vary) {
      const toml::table* a = v.as_table();
      if (!a) throw sweep_error(dir, "[[vary]] is not a table", "");
      s.axes.push_back({(*a)["path"].value_or(std::string()),
                        string_list(a->get("values"), dir, "vary.values")});
    }
  s.points = sweep_points(s.axes);
  const toml::array* points = t["point"].as_array();
  if (s.axes.empty() || !points || points->size() != s.points.size())
    throw sweep_error(dir, "the manifest's points are not the product of its [[vary]] values",
                      "Start the sweep again in a new folder");
  return s;
}

int run_sweep(const fs::path& dir, const SweepRunOptions& options) {
  const Sweep sweep = read_sweep(dir);
  std::vector<Job> jobs;
  std::vector<std::size_t> index;
  for (std::size_t k = 0; k < sweep.points.size(); ++k) {
    const auto record = read_point_record(dir / sweep.points[k].name);
    if (record && record->exit_code == 0) continue;  // done before: not run again
    prepare_point(dir, sweep, k);
    jobs.push_back(point_job(dir, sweep, k, point_weight(point_case(dir, sweep, k))));
    index.push_back(k);
  }
  if (options.progress)
    std::fprintf(options.progress, "gannet sweep: %zu point(s) in %s, %zu to run, %u at a time\n",
                 sweep.points.size(), dir.string().c_str(), jobs.size(),
                 std::max(1u, options.jobs));
  const std::vector<JobResult> results =
      run_jobs(options.program, jobs, std::max(1u, options.jobs), options.progress, "gannet sweep");
  for (std::size_t j = 0; j < jobs.size(); ++j)
    write_point_record(dir / sweep.points[index[j]].name, results[j]);
  const SweepTally tally = gather_sweep(dir);
  if (options.progress)
    std::fprintf(options.progress, "gannet sweep: %zu done, %zu failed, %zu missing; %s\n",
                 tally.done, tally.failed, tally.missing, (dir / "sweep.csv").string().c_str());
  return tally.done == sweep.points.size() ? kExitSuccess : kExitFailure;
}

int run_sweep_task(const fs::path& dir, std::size_t task, const SweepRunOptions& options) {
  const Sweep sweep = read_sweep(dir);
  if (task >= sweep.points.size())
    throw sweep_error(dir,
                      fmt::format("task {} is not a point of the sweep, which has {} (0 to {})",
                                  task, sweep.points.size(), sweep.points.size() - 1),
                      "Give --task an index of a point: the Slurm array's --array=0-N");
  prepare_point(dir, sweep, task);
  const Job job = point_job(dir, sweep, task, 1.0);
  if (options.progress)
    std::fprintf(options.progress, "gannet sweep: point %s (task %zu of %zu), log %s\n",
                 job.name.c_str(), task, sweep.points.size(), job.log.string().c_str());
  const JobResult r = run_and_wait(options.program, job.args, job.log);
  write_point_record(dir / job.name, r);
  if (options.progress)
    std::fprintf(options.progress, "gannet sweep: point %s: %s in %s\n", job.name.c_str(),
                 r.describe().c_str(), format_duration(r.wall_s).c_str());
  return r.ok() ? kExitSuccess : (r.exit_code > 0 ? r.exit_code : kExitFailure);
}

SweepTally gather_sweep(const fs::path& dir) {
  const Sweep sweep = read_sweep(dir);
  struct Row {
    std::string status;
    int exit_code = -1;
    double wall_s = std::numeric_limits<double>::quiet_NaN();
    std::map<std::string, double> values;
  };
  std::vector<Row> rows(sweep.points.size());
  std::vector<std::string> columns;  // the summary's, in order of first appearance
  SweepTally tally;
  for (std::size_t k = 0; k < sweep.points.size(); ++k) {
    const fs::path point_dir = dir / sweep.points[k].name;
    Row& row = rows[k];
    const auto record = read_point_record(point_dir);
    if (!record) {
      row.status = "missing";
      ++tally.missing, tally.to_run.push_back(k);
      continue;
    }
    row.exit_code = record->exit_code, row.wall_s = record->wall_s;
    row.status = record->exit_code == 0 ? "done" : "failed";
    if (record->exit_code == 0)
      ++tally.done;
    else
      ++tally.failed, tally.to_run.push_back(k);
    std::error_code ec;
    if (!fs::is_regular_file(point_dir / "history.csv", ec)) continue;
    try {
      const postproc::RunSummary summary =
          postproc::summarize_run(postproc::read_table(point_dir / "history.csv"),
                                  summary_inputs(point_case(dir, sweep, k)));
      for (const auto& [name, value] : postproc::summary_columns(summary)) {
        if (std::find(columns.begin(), columns.end(), name) == columns.end())
          columns.push_back(name);
        row.values[name] = value;
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "gannet sweep: warning: point %s: no summary: %s\n",
                   sweep.points[k].name.c_str(), e.what());
    }
  }
  std::string csv = "point";
  for (const auto& a : sweep.axes)
    fmt::format_to(std::back_inserter(csv), ",{}", csv_field(a.path));
  csv += ",status,exit_code";
  for (const auto& c : columns) fmt::format_to(std::back_inserter(csv), ",{}", csv_field(c));
  csv += ",wall_s\n";
  for (std::size_t k = 0; k < rows.size(); ++k) {
    auto out = std::back_inserter(csv);
    fmt::format_to(out, "{}", sweep.points[k].name);
    for (const auto& v : sweep.points[k].values) fmt::format_to(out, ",{}", csv_field(v));
    fmt::format_to(out, ",{},{}", rows[k].status,
                   rows[k].status == "missing" ? "" : std::to_string(rows[k].exit_code));
    for (const auto& c : columns) {
      const auto it = rows[k].values.find(c);
      fmt::format_to(out, ",{}", it == rows[k].values.end() ? "" : csv_number(it->second));
    }
    fmt::format_to(out, ",{}\n", csv_number(rows[k].wall_s));
  }
  write_file_atomically(dir / "sweep.csv", csv);
  return tally;
}

fs::path write_slurm(const fs::path& dir, const Sweep& sweep, const std::string& program,
                     unsigned jobs) {
  const fs::path abs = fs::absolute(dir).lexically_normal();
  const fs::path slurm = abs / "slurm";
  fs::create_directories(slurm);
  const std::size_t n = sweep.points.size();
  const std::string gannet = shell_quote(program);
  const std::string where = shell_quote(abs.string());
  write_file_atomically(
      slurm / "array.sbatch",
      fmt::format("#!/bin/bash\n"
                  "# gannet sweep: one array task per point of {0}/sweep.toml ({1} points), {2}.\n"
                  "# Submit it with slurm/submit.sh, which gathers sweep.csv after it. Add the "
                  "#SBATCH lines your\n# cluster needs (--partition, --time, --account).\n"
                  "#SBATCH --job-name=gannet-sweep\n"
                  "#SBATCH --array=0-{3}{6}\n"
                  "#SBATCH --ntasks=1\n"
                  "#SBATCH --cpus-per-task=1\n"
                  "#SBATCH --output={0}/slurm/task_%a.out\n"
                  "set -euo pipefail\n"
                  "exec {4} sweep {5} --task \"${{SLURM_ARRAY_TASK_ID:?run it as a Slurm array "
                  "task}}\"\n",
                  abs.string(), n,
                  jobs > 0 ? fmt::format("{} at a time", jobs)
                           : std::string("as many at a time as "
                                         "Slurm gives"),
                  n - 1, gannet, where, jobs > 0 ? fmt::format("%{}", jobs) : std::string()));
  write_file_atomically(slurm / "gather.sbatch",
                        fmt::format("#!/bin/bash\n"
                                    "# gannet sweep: writes {0}/sweep.csv once the array is over.\n"
                                    "#SBATCH --job-name=gannet-sweep-gather\n"
                                    "#SBATCH --ntasks=1\n"
                                    "#SBATCH --output={0}/slurm/gather.out\n"
                                    "exec {1} sweep {2} --gather\n",
                                    abs.string(), gannet, where));
  write_file_atomically(
      slurm / "submit.sh",
      fmt::format("#!/bin/bash\n"
                  "# gannet sweep: submits the array of {0} points, then the gather once it is "
                  "over (afterany:\n# a failed point still leaves a row; `gannet sweep {1}` or "
                  "`sbatch --array=K,... array.sbatch`\n# runs the failed and missing ones "
                  "again).\n"
                  "set -euo pipefail\n"
                  "cd {2}\n"
                  "array=$(sbatch --parsable array.sbatch)\n"
                  "sbatch --dependency=afterany:\"${{array%%;*}}\" gather.sbatch\n"
                  "echo \"gannet sweep: array job $array submitted; sweep.csv after it\"\n",
                  n, abs.string(), shell_quote(slurm.string())));
  fs::permissions(slurm / "submit.sh", fs::perms::owner_exec | fs::perms::group_exec,
                  fs::perm_options::add);
  return slurm / "submit.sh";
}

}  // namespace gannet::cases
