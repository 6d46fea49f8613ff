#include "validation/validate.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <exception>
#include <optional>
#include <thread>

#include "common/atomic_file.hpp"
#include "common/error.hpp"
#include "common/jobs.hpp"
#include "common/version.hpp"
#include "validation/plan.hpp"
#include "validation/plots.hpp"
#include "validation/report.hpp"
#include "validation/studies.hpp"

namespace gannet::validation {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[64];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return text;
}

/// The definitions and the reasons for the tolerances, for the report.
std::vector<std::string> notes(bool quick) {
  std::vector<std::string> n{
      "**t0**, first contact: the first row of history.csv with a non-zero centre pressure "
      "`center.p`. **T** = H/u0 for the jet (H = 100 mm), L/u0 for a bird (L its length).",
      "Means and integrals over time use the trapezoid rule on the history rows, with the "
      "window's ends interpolated. **Plateau** = the mean of `center.p` over [t0 + 0.3 T, "
      "t0 + 0.7 T]; **p_S** = (1/T) ∫ `center.p` dt over [t0, t0 + T], impact peak included "
      "(docs/validation.md). Both against ½ ρ u0², within 3% and 10% (docs/validation.md).",
      "**Similarity**: the curves p/(ρ u0²) against (t − t0) u0/H of an incompressible jet are "
      "the same at every speed (viscosity enters only through Re = ρ u0 L/μ ≥ 2·10⁵ here). "
      "The largest difference between the speeds' plateaus is held to 3% of ½ ρ u0², the "
      "accuracy the plateau check asks of each speed against the reference.",
      "**Convergence** at 10 m/s: every spacing runs with dt = h_finest/(3 u0), and the jet "
      "starts one spacing above the plate, as in the case file. The L2 difference of two "
      "curves is their RMS difference over [t0, t0 + T], each from its own t0, on 4001 "
      "uniform samples, over ½ ρ u0². The one-step impact spike (tens of ½ ρ u0², its height "
      "set by h and dt) dominates it, so the same RMS over [t0 + 0.05 T, t0 + T] is reported "
      "too; only the first is checked.",
      "**Profile**: the line probe writes profiles a few steps around the T/2 time that the "
      "geometry predicts (gap/u0 + T/2); the one written nearest t0 + T/2 is compared with "
      "the exact steady planar jet (Milne-Thomson; x over the full width b = L), at every "
      "plate node with |x| < 1.5 L. The reference is inviscid and slides along the plate, so "
      "the jet checked against it has free slip; the case's no-slip jet is reported beside "
      "it: its boundary layer (about 0.07 mm at Re = 2·10⁵) is far thinner than h, and no slip "
      "puts it in the first triangles, which makes node-to-node wall-pressure noise that does "
      "not fall with h (docs/validation.md). Tolerance 0.1 p0: the reference is steady and "
      "inviscid, "
      "while at T/2 the run's centre pressure still carries about 5% of impact transient "
      "(docs/validation.md), and the wall pressure is a nodal value at h = L/20 on a profile "
      "whose slope reaches 0.85 p0 per L, about 0.04 p0 per spacing.",
      "**Area drift**: the largest |A(t) − V(t)|/A(0) over the whole run, within 1% "
      "(docs/validation.md), where A is the history's `area` and V its `reference_volume`: the "
      "fluid "
      "the particles stand for, which is A(0) exactly until fluid leaves the domain box (only "
      "the dam break's does, off the end of its floor; the report says how much).",
      "**Momentum**: the plate impulse is Σ F_n·d dt_n over the steps (F_n the plate's force "
      "in step n, the implicit Euler reaction over that step, so each row counts for its own "
      "dt; d the body's direction of motion), against the body's momentum ρ A(0) u0. The run "
      "ends at t0 + 1.2 T, when part of the fluid still moves towards the plate, so the "
      "impulse alone is reported only. The balance adds the momentum along d that the fluid "
      "still carries at the end (history.csv `momentum_x`, `momentum_y`: the particles' "
      "velocities with lumped nodal masses) and is checked within 5%: PFEM remeshing does not "
      "conserve momentum exactly (particles added with interpolated velocities, removed near "
      "walls, lumped masses that change with the mesh), and the mass itself may drift by the "
      "1% of the area check.",
      "**Birds**: p/P_s against t u0/L with P_s = ½ ρ u0², t from first contact. The plateau "
      "is the time mean over t u0/L in [0.3, 0.7], within 15% of 1; the drop is the first "
      "time from t u0/L = 0.3 (the plateau window's start) at which p/P_s falls below 0.5, "
      "interpolated between rows.",
      "Each run is a child process `gannet run` of this executable, with the run's "
      "`--set` overrides and `output.vtk_interval=0` (the first and last VTK frames only); "
      "a run that exits non-zero or crashes fails the check `run ... completes`, and every "
      "check that needs it is FAIL, not measured."};
  n.push_back(
      "**Gate**: cases/gate_dam_break.toml, the dam break through an elastic rubber gate of "
      "Antoci, Gallati and Sibilla (2007), against their experiment and SPH "
      "(tests/data/antoci2007_gate_tip.csv). The tip's displacement is `gate.tip.ux` "
      "(horizontal, away from the water) and `gate.tip.uy` (vertical), each less its first "
      "value, as is each reference series (their first samples carry a digitiser offset). "
      "The peaks are the largest samples. Tolerances: the horizontal peak within 15% and its "
      "time within 0.03 s of the experiment's, the vertical peak, a smaller quantity read "
      "less precisely from the figure, within 25%. The RMS difference of the horizontal curve "
      "is taken at the experiment's sample times, gannet interpolated linearly; it and the "
      "mean coupling iterations per step (`coupling_iterations`, steps after the initial row) "
      "are reported only. No momentum balance: the water starts at rest; T of the "
      "bookkeeping plot is the run's end, 0.4 s.");
  if (quick)
    n.push_back(
        "**--quick**: speeds 10 and 100 m/s, convergence with h = L/10 and L/20 only, "
        "the profile from the 10 m/s runs (free slip and no slip), no birds, no gate.");
  return n;
}

}  // namespace

const std::vector<std::string>& study_names() {
  static const std::vector<std::string> names{"speed",   "similarity", "convergence",
                                              "profile", "birds",      "gate"};
  return names;
}

std::vector<std::string> select_studies(const std::vector<std::string>& names, bool quick) {
  const auto& all = study_names();
  for (const auto& n : names)
    if (std::find(all.begin(), all.end(), n) == all.end())
      throw InputError(
          {"command line", 0}, "",
          fmt::format("unknown study '{}'; the studies are {}", n, fmt::join(all, ", ")),
          "Name one or more of them, or none for all: gannet validate speed profile");
  std::vector<std::string> selected;
  for (const auto& s : all) {
    const bool named = std::find(names.begin(), names.end(), s) != names.end();
    if (names.empty() ? !(quick && (s == "birds" || s == "gate")) : named) selected.push_back(s);
  }
  return selected;
}

int validate(const ValidateOptions& options) {
  const Clock::time_point start = Clock::now();
  const std::vector<std::string> studies = select_studies(options.studies, options.quick);
  const auto wants = [&](const char* s) {
    return std::find(studies.begin(), studies.end(), s) != studies.end();
  };
  const fs::path out = fs::absolute(options.out_dir);
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const unsigned jobs = options.jobs > 0 ? options.jobs : cores;

  // The case files the runs read, copied from the ones compiled in.
  const fs::path cases_dir = out / "cases";
  try {
    fs::create_directories(cases_dir);
    fs::create_directories(out / "runs");
    for (const auto& c : case_names())
      write_file_atomically(cases_dir / (c + ".toml"), case_text(c));
  } catch (const std::exception& e) {
    throw InputError({"--out " + options.out_dir.string(), 0}, "",
                     fmt::format("cannot write in the output folder: {}", e.what()),
                     "Choose a folder that you can write, with --out DIR");
  }

  // The plan: every study's runs, each run once.
  Plan plan(cases_dir);
  const std::vector<double>& speeds = options.quick ? kQuickSpeeds : kSpeeds;
  const std::vector<int>& spacings = options.quick ? kQuickSpacings : kSpacings;
  std::vector<std::size_t> speed_runs, convergence_runs;
  std::optional<std::size_t> profile_run, profile_slip_run, hemi_run, flat_run, gate_run;
  if (wants("speed") || wants("similarity"))
    for (double u0 : speeds) speed_runs.push_back(add_jet(plan, u0, kSpacing, std::nullopt));
  if (wants("convergence")) {
    const cases::CaseDef base = plan.resolve(kJetCase, {});
    const double h_finest = base.bodies.front().size.x / spacings.back();
    for (int n : spacings)
      convergence_runs.push_back(
          add_jet(plan, kConvergenceSpeed, n, h_finest / (3.0 * kConvergenceSpeed)));
  }
  if (wants("profile")) {
    profile_slip_run = add_jet(plan, kProfileSpeed, kSpacing, std::nullopt, "free_slip");
    profile_run = add_jet(plan, kProfileSpeed, kSpacing, std::nullopt);
  }
  if (wants("birds")) {
    hemi_run = add_case(plan, kHemiCase);
    flat_run = add_case(plan, kFlatCase);
  }
  if (wants("gate")) gate_run = add_case(plan, kGateCase);

  std::vector<Job> job_list;
  for (Run& r : plan.runs) {
    r.dir = out / "runs" / r.name;
    r.log = r.dir / "run.log";
    std::error_code ec;
    fs::remove_all(r.dir, ec);
    fs::create_directories(r.dir, ec);
    std::vector<std::string> args{"run", plan.case_file(r.case_name).string()};
    for (const auto& o : r.overrides) args.insert(args.end(), {"--set", o});
    args.insert(args.end(), {"--out", r.dir.string()});
    job_list.push_back({r.name, std::move(args), r.log, r.weight});
  }
  std::fprintf(stderr, "gannet validate: %s%zu runs for %s, %u at a time, into %s\n",
               options.quick ? "--quick: " : "", job_list.size(),
               fmt::format("{}", fmt::join(studies, ", ")).c_str(), jobs, out.string().c_str());
  const std::vector<JobResult> results =
      run_jobs(options.program, job_list, jobs, stderr, "gannet validate");
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    plan.runs[i].result = results[i];
    read_back(plan.runs[i], out);
  }

  Results res;
  Studies s(out, plan, res);
  if (wants("speed")) s.speed(speed_runs);
  if (wants("similarity")) s.similarity(speed_runs);
  if (wants("convergence")) s.convergence(convergence_runs, spacings);
  if (wants("profile")) s.profile(*profile_slip_run, *profile_run);
  if (wants("birds")) s.birds(*hemi_run, *flat_run);
  if (wants("gate")) s.gate(*gate_run);
  s.bookkeeping();
  const std::string plots_note = make_plots(out, res.plots);

  Report report;
  report.command = options.command;
  report.commit = fmt::format("{}{}", git_commit(),
                              git_local_changes() ? ", with local changes (the work tree differed "
                                                    "from it when gannet was built)"
                                                  : "");
  report.date = utc_now();
  report.machine = fmt::format("{} cores, {} runs at a time", cores, jobs);
  report.plots_note = plots_note;
  report.checks = res.checks;
  for (const auto& p : res.plots) report.plots.push_back(p.entry);
  for (const Run& r : plan.runs)
    report.runs.push_back({r.name, r.case_name + ".toml", r.overrides, r.result.describe(),
                           r.result.ok(), r.result.wall_s, fs::relative(r.log, out).string()});
  report.notes = notes(options.quick);
  report.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  write_file_atomically(out / "report.md", report_markdown(report));

  const int status = exit_status(report.checks);
  long pass = 0, fail = 0;
  for (const Check& c : report.checks)
    pass += c.outcome == Outcome::pass, fail += c.outcome == Outcome::fail;
  std::fprintf(stderr, "gannet validate: %s: %ld PASS, %ld FAIL in %s; report in %s\n",
               status == kExitSuccess ? "PASS" : "FAIL", pass, fail,
               format_duration(report.wall_s).c_str(), (out / "report.md").string().c_str());
  return status;
}

}  // namespace gannet::validation
