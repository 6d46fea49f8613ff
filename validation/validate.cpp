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

/// The definitions and the reasons for the tolerances, for the report (docs/validation.md has
/// them at length).
std::vector<std::string> notes(bool quick) {
  std::vector<std::string> n{
      "**t0**, first contact: the first row of history.csv with a non-zero impact pressure "
      "(`center.p`; `apex.p` on the leading edge). **T** = H/u0 for a jet (H = 100 mm, the long "
      "jet's 200 mm), L/u0 for a bird (L its length).",
      "Means and integrals over time use the trapezoid rule on the history rows, with the "
      "window's ends interpolated. **Plateau** = the mean of `center.p` over [t0 + 0.3 T, "
      "t0 + 0.7 T], checked on the long jet (H = 10 L), where the flow in that window is "
      "quasi-steady; **p_S** = (1/T) ∫ `center.p` dt over [t0, t0 + T], impact peak included, "
      "checked on the case's jet (H = 5 L), the paper's. Both against ½ ρ u0², within 3% and "
      "10%.",
      "**Similarity**: the long jets' curves p/(ρ u0²) against (t − t0) u0/H; the largest "
      "difference between the speeds' plateaus within 3% of ½ ρ u0².",
      "**Convergence** at 10 m/s: every spacing runs with dt = h_finest/(3 u0), the jet one "
      "spacing above the plate. The L2 difference of two curves is their RMS difference over "
      "[t0, t0 + T], each from its own t0, over ½ ρ u0²; the same after the impact peak "
      "(from t0 + 0.05 T) is reported too.",
      "**Profile**: of the profiles the line probe writes around gap/u0 + T/2, the one nearest "
      "t0 + T/2, on the long jet, against the exact steady planar jet (Milne-Thomson) at every "
      "plate node with |x| < 1.5 L: free slip within 0.05 p0, no slip (its boundary layer "
      "modelled below the mesh) within 0.10 p0.",
      "**Area drift**: the largest |A(t) − V(t)|/A(0) over the whole run, within 1%, A the "
      "history's `area` and V its `reference_volume` (A(0) until fluid leaves the domain box).",
      "**Momentum**: the target's impulse Σ F_n·d dt_n (F_n the implicit Euler reaction of step "
      "n; d the body's direction of motion) plus the momentum the fluid still carries along d "
      "at the end (`momentum_x`, `momentum_y`: the particles' carried masses), against "
      "ρ A(0) u0, within 1%, with the run's wall condition named.",
      "**Lateral impulse**: Σ F_n·d⊥ dt_n; on the plate under 0.2% of the normal impulse, on "
      "the leading edge (`edge.fx`) under 1% of m u0. **Halves**: the two largest fragments of "
      "fragments.csv at the first frame at or after t0 + L/u0 where the smaller holds ≥ 45% of "
      "the area; areas within 2% of each other, centroids mirrored (x → −x) within 2 h. "
      "**Mirrored** runs flip every body's centre or tip, direction and velocity; a mirrored "
      "case that resolves to the case itself is the same run.",
      "**Retried steps**: the jump |p_k − (p_{k−1} + p_{k+1})/2|/P_s of the impact pressure "
      "after t0 + 0.05 T; a step shorter than the case's dt fails when its jump exceeds both "
      "0.5 P_s and the nominal steps' largest.",
      "**Birds**: p/P_s against t u0/L with P_s = ½ ρ u0², t from first contact. The plateau "
      "is the time mean over t u0/L in [0.3, 0.7], within 15% of 1; the drop is the first "
      "time from t u0/L = 0.3 at which p/P_s falls below 0.5.",
      "**Dam break**: the front Z = x/a against T = t √(2g/a) and the column H = y/(2a) "
      "against T = t √(g/a), against Martin and Moyce (1952), reported; its pass/fail check is "
      "its area.",
      "**Gate**: the tip's displacement less its first value, as each reference series "
      "(tests/data/antoci2007_gate_tip.csv). The horizontal peak within 20% of the "
      "experiment's, its time in [0.09, 0.22] s (the experiment's maximum is flat), the "
      "vertical peak within 25%; the late phase's mean |Δ| over [0.2, 0.36] s and the material "
      "model are reported.",
      "**Piston**: the weakly compressible column (cases/piston.toml) against the Rankine-"
      "Hugoniot shock of Tait's water: the mean floor pressure from a fifth of the window to "
      "0.8 H/(U + u0) (before the shock meets the column's top) within 5% of p1; the shock's "
      "height, where the side wall's pressure falls through p1/2, at each probe time, within 5% "
      "of H of U (t − t0). Its bookkeeping checks the mass, Σ A ρ(p), instead of the area.",
      "Each run is a child process `gannet run` of this executable, with the run's `--set` "
      "overrides; a run that exits non-zero or crashes fails the check `run ... completes`, and "
      "every check that needs it is FAIL, not measured."};
  if (quick)
    n.push_back(
        "**--quick**: speeds 10 and 100 m/s (the long jet at 10 m/s only), convergence with "
        "h = L/10 and L/20 only, no similarity, no birds (the hemispherical bird's area drift "
        "is over 1%: docs/validation.md) and no gate.");
  return n;
}

}  // namespace

const std::vector<std::string>& study_names() {
  static const std::vector<std::string> names{"speed",     "similarity", "convergence",
                                              "profile",   "birds",      "symmetry",
                                              "dam_break", "gate",       "piston"};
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
    if (names.empty() ? !(quick && (s == "similarity" || s == "birds" || s == "gate")) : named)
      selected.push_back(s);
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
  std::vector<std::size_t> speed_runs, long_runs, convergence_runs;
  std::vector<std::pair<std::size_t, std::size_t>> mirrored_cases;  // (given, mirrored)
  std::optional<std::size_t> profile_run, profile_slip_run, hemi_run, flat_run, gate_run;
  std::optional<std::size_t> edge_run, offset_run, mirrored_run, dam_run;
  std::vector<std::size_t> piston_runs;
  if (wants("speed") || wants("similarity"))
    for (double u0 : speeds) {
      speed_runs.push_back(add_jet(plan, {.u0 = u0}));
      const auto& long_speeds = options.quick ? kQuickLongSpeeds : kSpeeds;
      if (std::find(long_speeds.begin(), long_speeds.end(), u0) != long_speeds.end())
        long_runs.push_back(add_jet(plan, {.u0 = u0, .long_jet = true}));
      // Free slip at every speed too: the momentum balance holds for both walls.
      if (wants("speed")) add_jet(plan, {.u0 = u0, .wall_condition = "free_slip"});
    }
  if (wants("convergence")) {
    const cases::CaseDef base = plan.resolve(kJetCase, {});
    const double h_finest = base.bodies.front().size.x / spacings.back();
    for (int n : spacings)
      convergence_runs.push_back(add_jet(
          plan,
          {.u0 = kConvergenceSpeed, .l_over_h = n, .dt = h_finest / (3.0 * kConvergenceSpeed)}));
  }
  if (wants("profile")) {
    profile_slip_run =
        add_jet(plan, {.u0 = kProfileSpeed, .wall_condition = "free_slip", .long_jet = true});
    profile_run = add_jet(plan, {.u0 = kProfileSpeed, .long_jet = true});
  }
  if (wants("birds")) {
    hemi_run = add_case(plan, kHemiCase);
    flat_run = add_case(plan, kFlatCase);
    for (const char* c : {kHemiCase, kFlatCase})
      add_case(plan, c, {"fluid.wall_condition=\"free_slip\""}, "_free_slip");
    // The PSPG term left out at the free surface, beside the paper's (docs/validation.md).
    const std::size_t conservative =
        add_case(plan, kHemiCase, {"solver.pspg_surface=\"conservative\""}, "_pspg_conservative");
    if (conservative != *hemi_run) plan.runs[conservative].comparison = true;
  }
  if (wants("symmetry")) {
    // Frames (fragments.csv rows) every 0.1 ms, to find the split.
    edge_run = add_case(plan, kEdgeCase, {"output.vtk_interval=1e-4"});
    offset_run = add_case(plan, kEdgeOffsetCase);
    mirrored_run =
        add_case(plan, kEdgeOffsetCase, mirror_overrides(plan.runs[*offset_run].def), "_mirrored");
    // The jet and the birds mirrored: their bodies are on the axis of symmetric plates, so the
    // mirrored case resolves to the case itself, and the plan runs it once.
    const auto mirror = [&](std::size_t given) {
      const Run& g = plan.runs[given];  // copied from before add() may grow plan.runs
      const std::string name = g.name + "_mirrored", case_name = g.case_name;
      std::vector<std::string> o = g.overrides;
      for (std::string& m : mirror_overrides(g.def)) o.push_back(std::move(m));
      mirrored_cases.emplace_back(given, plan.add(name, case_name, o));
    };
    mirror(add_jet(plan, {.u0 = kProfileSpeed}));
    if (!options.quick)
      for (const char* c : {kHemiCase, kFlatCase}) mirror(add_case(plan, c));
  }
  if (wants("dam_break")) dam_run = add_case(plan, kDamCase);
  if (wants("gate")) gate_run = add_case(plan, kGateCase);
  if (wants("piston"))
    for (double u0 : kPistonSpeeds)
      piston_runs.push_back(add_case(plan, kPistonCase,
                                     {fmt::format("body.water.velocity=[0.0,{:g}]", -u0)},
                                     fmt::format("_{:g}", u0)));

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
  if (wants("speed")) s.speed(speed_runs, long_runs);
  if (wants("similarity")) s.similarity(long_runs);
  if (wants("convergence")) s.convergence(convergence_runs, spacings);
  if (wants("profile")) s.profile(*profile_slip_run, *profile_run);
  if (wants("birds")) s.birds(*hemi_run, *flat_run);
  if (wants("symmetry")) {
    s.symmetry(*edge_run, *offset_run, *mirrored_run);
    for (const auto& [given, mirrored] : mirrored_cases)
      res.checks.push_back(reported(
          "symmetry", fmt::format("{} mirrored (x → −x)", plan.runs[given].name), "the case given",
          given == mirrored ? "the same case: its body is on the axis of a symmetric plate, and "
                              "the mirrored case resolves to it byte for byte"
                            : fmt::format("run {}", plan.runs[mirrored].name)));
  }
  if (wants("dam_break")) s.dam_break(*dam_run);
  if (wants("gate")) s.gate(*gate_run);
  if (wants("piston")) s.piston(piston_runs);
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
