#include "validation/validate.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <thread>

#include "cases/case_reader.hpp"
#include "cases/scenario.hpp"
#include "validation/build.hpp"
#include "validation/commit.hpp"
#include "validation/metrics.hpp"
#include "validation/report.hpp"
#include "validation/runner.hpp"
#include "common/atomic_file.hpp"
#include "common/error.hpp"
#include "postproc/profile.hpp"

namespace gannet::validation {

namespace {

namespace fs = std::filesystem;
using cases::BodyDef;
using cases::CaseDef;
using cases::TargetDef;
using Clock = std::chrono::steady_clock;

// ---------------------------------------------------------------------------------------------
// The studies' parameters (README "Validation: gannet validate"; REFERENCE.md).

const std::vector<double> kSpeeds{10.0, 25.0, 50.0, 100.0, 200.0, 400.0};  ///< m/s
const std::vector<double> kQuickSpeeds{10.0, 100.0};                       ///< m/s
const std::vector<int> kSpacings{10, 20, 40};           ///< L/h of the convergence study
const std::vector<int> kQuickSpacings{10, 20};          ///< L/h, --quick
constexpr int kSpacing = 20;                            ///< L/h of the speed and profile studies
constexpr double kConvergenceSpeed = 10.0;              ///< m/s
constexpr double kProfileSpeed = 10.0;                  ///< m/s
constexpr double kPlateauFrom = 0.3, kPlateauTo = 0.7;  ///< the plateau window, multiples of T
constexpr double kPlateauTolerance = 0.03;              ///< REFERENCE.md: within 3% of ½ rho u0²
constexpr double kStagnationTolerance = 0.10;           ///< REFERENCE.md: p_S within 10%
constexpr double kSimilarityTolerance = 0.03;   ///< largest plateau difference, of ½ rho u0²
constexpr double kProfileRange = 1.5;           ///< |x| < 1.5 L
constexpr double kProfileTolerance = 0.10;      ///< of p0 = ½ rho u0²
constexpr double kAreaTolerance = 0.01;         ///< REFERENCE.md: area within 1%
constexpr double kMomentumTolerance = 0.05;     ///< momentum balance, of rho A u0
constexpr double kBirdPlateauTolerance = 0.15;  ///< bird plateau within 15% of P_s
constexpr double kBirdDropLevel = 0.5;          ///< the drop: p/P_s below this
constexpr double kImpactSkip = 0.05;            ///< the impact peak's window, multiple of T
constexpr double kWaterSoundSpeed = 1483.0;     ///< c0 of water, m/s (REFERENCE.md, Wilbeck)
constexpr double kGatePeakXTolerance = 0.15;    ///< horizontal tip peak, of the experiment's
constexpr double kGatePeakYTolerance = 0.25;    ///< vertical tip peak, of the experiment's
constexpr double kGateTimeTolerance = 0.03;     ///< time of the horizontal peak, s

constexpr const char* kJetCase = "jet_plate";
constexpr const char* kHemiCase = "bird_plate_hemi";
constexpr const char* kFlatCase = "bird_plate_flat";
constexpr const char* kGateCase = "gate_dam_break";
constexpr const char* kGateTipX = "gate.tip.ux";  ///< the gate tip's horizontal displacement, m
constexpr const char* kGateTipY = "gate.tip.uy";  ///< its vertical displacement, m
constexpr const char* kCouplingColumn = "coupling_iterations";
constexpr const char* kCenterColumn = "center.p";  ///< the centre probe's pressure, Pa
constexpr const char* kPlateName = "plate";
constexpr const char* kWallProbe = "wall";

const std::vector<std::string>& case_names() {
  static const std::vector<std::string> names{kJetCase, kHemiCase, kFlatCase, kGateCase};
  return names;
}

const char* case_text(const std::string& name) {
  if (name == kJetCase) return kJetCaseText;
  if (name == kHemiCase) return kBirdHemiCaseText;
  if (name == kGateCase) return kGateCaseText;
  return kBirdFlatCaseText;
}

// ---------------------------------------------------------------------------------------------
// Formatting

/// A number as TOML and for --set: the shortest text that reads back exactly.
std::string num(double v) {
  return fmt::format("{}", v);
}

std::string pressure(double pa) {
  const double a = std::abs(pa);
  if (a >= 1e6) return fmt::format("{:.4g} MPa", pa * 1e-6);
  if (a >= 1e3) return fmt::format("{:.4g} kPa", pa * 1e-3);
  return fmt::format("{:.4g} Pa", pa);
}

std::string signed_percent(double fraction) {
  return fmt::format("{:+.2f}%", 100.0 * fraction);
}

/// "1.0582 (+5.82%)": a ratio to its reference, and its error.
std::string ratio_text(double r) {
  return fmt::format("{:.4f} ({})", r, signed_percent(r - 1.0));
}

/// Appends `item` to the list `text`, after `separator` unless the list is empty.
void append(std::string& text, std::string_view separator, std::string_view item) {
  if (!text.empty()) text += separator;
  text += item;
}

std::string speed_text(double u0) {
  return fmt::format("u0 = {:g} m/s", u0);
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[64];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return text;
}

// ---------------------------------------------------------------------------------------------
// The runs

/// A run of the plan: a case with its overrides, resolved, its result read back.
struct Run {
  std::string name;       ///< its folder under runs/
  std::string case_name;  ///< jet_plate, bird_plate_hemi, bird_plate_flat, gate_dam_break
  std::vector<std::string> overrides;  ///< --set PATH=VALUE
  CaseDef def;                         ///< resolved, as the run will resolve it
  std::string key;                     ///< to_toml(def): the same key is the same run
  double u0 = 0.0;                     ///< the body's speed, m/s
  Vec2 direction{0.0, -1.0};           ///< its direction of motion
  double extent = 0.0;                 ///< its extent along it (H of the jet, L of a bird), m
  double width = 0.0;                  ///< its width across it (L of the jet), m
  double rho = 0.0;                    ///< density, kg/m^3
  double weight = 1.0;                 ///< estimated cost, for the ETA
  std::vector<double> profile_times;   ///< requested line-probe times, s

  fs::path dir, log;  ///< runs/<name>/ and its log
  JobResult result;
  std::optional<Table> history;  ///< history.csv, when the run exited 0 and it reads
  std::string problem;           ///< why there is no history, empty when there is one
  std::optional<double> t0;      ///< first contact, s

  double p_ref() const { return 0.5 * rho * u0 * u0; }  ///< ½ rho u0², Pa
  /// T = H/u0 or L/u0; for a body released at rest (the gate's water), the run's end time, s.
  double duration() const { return u0 > 0.0 ? extent / u0 : def.time.end.value(); }
  double spacing() const { return def.fluid.spacing; }  ///< h, m
};

class Plan {
 public:
  explicit Plan(fs::path cases_dir) : cases_dir_(std::move(cases_dir)) {}

  /// Adds the run, or finds the same resolved run already in the plan; its index.
  std::size_t add(const std::string& name, const std::string& case_name,
                  std::vector<std::string> overrides) {
    Run run;
    run.name = name;
    run.case_name = case_name;
    run.overrides = std::move(overrides);
    run.def = resolve(case_name, run.overrides);
    run.key = cases::to_toml(run.def);
    for (std::size_t i = 0; i < runs.size(); ++i)
      if (runs[i].key == run.key) return i;
    const BodyDef& body = run.def.bodies.front();
    run.u0 = norm(body.velocity);
    if (run.u0 > 0.0) run.direction = (1.0 / run.u0) * body.velocity;
    run.extent = cases::body_extent(body, run.direction);
    run.width = cases::body_extent(body, {-run.direction.y, run.direction.x});
    run.rho = run.def.fluid.density;
    const double h = run.def.fluid.spacing;
    const double steps = run.def.time.end.value() / run.def.time.dt.value();
    run.weight = std::pow(cases::body_area(body) / (h * h), 1.22) * steps;  // bench/RESULTS.md: N^1.22
    runs.push_back(std::move(run));
    return runs.size() - 1;
  }

  /// The case `case_name` with `overrides`, read from its copy in cases/ and resolved.
  CaseDef resolve(const std::string& case_name, const std::vector<std::string>& overrides) const {
    try {
      return cases::resolve_case(cases::read_case_file(case_file(case_name), overrides));
    } catch (const InputError& e) {
      throw std::logic_error(
          fmt::format("validate's own run of {} is not valid: {}", case_name, e.what()));
    }
  }

  fs::path case_file(const std::string& case_name) const {
    return cases_dir_ / (case_name + ".toml");
  }

  std::vector<Run> runs;

 private:
  fs::path cases_dir_;
};

/// The gap between a body and the nearest rigid plate, m.
double gap_of(const CaseDef& def) {
  double gap = std::numeric_limits<double>::infinity();
  for (const TargetDef& t : def.targets)
    if (t.type == "rigid_plate")
      gap = std::min(gap, cases::body_segment_distance(def.bodies.front(), t.start, t.end));
  return std::isfinite(gap) ? gap : 0.0;
}

/// The jet at u0, m/s, with h = L / l_over_h, and dt, s (nullopt: "auto", h/(3 u0)), and a
/// wall condition (nullopt: the case's). Its line probe writes profiles about T/2 after the
/// first contact that the geometry predicts (the gap over u0), a few steps either side, of
/// which the profile study takes the nearest.
std::size_t add_jet(Plan& plan, double u0, int l_over_h, std::optional<double> dt,
                    std::optional<std::string> wall_condition = std::nullopt) {
  const CaseDef base = plan.resolve(kJetCase, {});
  const BodyDef& jet = base.bodies.front();
  const double L = jet.size.x, h0 = base.fluid.spacing;
  const double h = L / l_over_h;
  std::vector<std::string> o{fmt::format("body.{}.velocity=[0,{}]", jet.name, num(-u0))};
  if (std::abs(h - h0) > 1e-9 * h0) {
    // The case's jet starts one spacing above the plate: keep that at the new spacing.
    o.push_back(fmt::format("fluid.spacing={}", num(h)));
    o.push_back(fmt::format("body.{}.center=[{},{}]", jet.name, num(jet.center.x),
                            num(jet.center.y - h0 + h)));
  }
  if (dt) o.push_back(fmt::format("time.dt={}", num(*dt)));
  if (wall_condition) o.push_back(fmt::format("fluid.wall_condition=\"{}\"", *wall_condition));
  o.push_back("output.vtk_interval=0");

  const CaseDef def = plan.resolve(kJetCase, o);
  const double step = def.time.dt.value();
  const double t_half = gap_of(def) / u0 + 0.5 * jet.size.y / u0;
  std::vector<double> times;
  for (int k = -3; k <= 1; ++k)
    if (t_half + k * step > 0.0) times.push_back(t_half + k * step);
  std::string list;
  for (double t : times) append(list, ",", num(t));
  o.push_back(fmt::format("probe.{}.times=[{}]", kWallProbe, list));

  std::string name = fmt::format("jet_u{:g}_L{}", u0, l_over_h);
  if (dt) name += fmt::format("_dt{:.4g}us", *dt * 1e6);
  if (wall_condition) name += "_" + *wall_condition;
  const std::size_t i = plan.add(name, kJetCase, o);
  if (plan.runs[i].profile_times.empty()) plan.runs[i].profile_times = times;
  return i;
}

/// Reads a finished run back: its history and first contact, or why there are none.
void read_back(Run& run, const fs::path& out_dir) {
  const std::string log = fs::relative(run.log, out_dir).string();
  if (!run.result.ok()) {
    run.problem = fmt::format("run {} failed: {}, see {}", run.name, run.result.describe(), log);
    return;
  }
  try {
    run.history = read_table(run.dir / "history.csv");
    const Table& h = *run.history;
    if (run.case_name == kGateCase) {
      // The dam break starts at rest at t = 0: no contact to find, t0 = 0.
      for (const char* c : {"t", "area", "kinetic_energy", kGateTipX, kGateTipY, kCouplingColumn})
        (void)h.column(c);
      run.t0 = 0.0;
      return;
    }
    for (const char* c : {"t", "area", "kinetic_energy", kCenterColumn}) (void)h.column(c);
    run.t0 = first_nonzero_time(h.column("t"), h.column(kCenterColumn));
    if (!run.t0)
      run.problem =
          fmt::format("run {}: {} is zero throughout, no contact", run.name, kCenterColumn);
  } catch (const std::exception& e) {
    run.history.reset();
    run.problem = fmt::format("run {}: {}", run.name, e.what());
  }
}

bool usable(const Run& r) {
  return r.history && r.t0;
}

/// The time mean of p / p_ref over [t0 + a T, t0 + b T].
double mean_ratio(const Run& r, double a, double b) {
  const Table& h = *r.history;
  const double T = r.duration();
  return time_mean(h.column("t"), h.column(kCenterColumn), *r.t0 + a * T, *r.t0 + b * T) /
         r.p_ref();
}

// ---------------------------------------------------------------------------------------------
// The studies: each adds its checks and its plots.

struct PlotJob {
  PlotEntry entry;
  std::string script;  ///< validation/plots/<script>
};

struct Results {
  std::vector<Check> checks;
  std::vector<PlotJob> plots;
  std::vector<std::string> notes;
};

class Studies {
 public:
  Studies(const fs::path& out_dir, Plan& plan, Results& results)
      : out_(out_dir), plan_(plan), res_(results) {}

  void write(const std::string& file, const std::string& text) {
    write_file_atomically(out_ / file, text);
  }

  void speed(const std::vector<std::size_t>& runs) {
    std::string csv = fmt::format(
        "# gannet validate: the jet's centre pressure against its speed, h = L/{}, dt = h/(3 u0)\n"
        "# plateau_tolerance = {}\n# p_S_tolerance = {}\n"
        "u0_m_s,p_ref_Pa,plateau_Pa,p_S_Pa,plateau_ratio,p_S_ratio\n",
        kSpacing, kPlateauTolerance, kStagnationTolerance);
    for (std::size_t i : runs) {
      const Run& r = plan_.runs[i];
      const std::string ref = fmt::format("½ ρ u0² = {}", pressure(r.p_ref()));
      const std::string plateau_name = fmt::format("plateau, {}", speed_text(r.u0));
      const std::string ps_name = fmt::format("p_S, {}", speed_text(r.u0));
      const std::string plateau_tol = fmt::format("within {:g}%", 100 * kPlateauTolerance);
      const std::string ps_tol = fmt::format("within {:g}%", 100 * kStagnationTolerance);
      if (!usable(r)) {
        res_.checks.push_back(not_measured("speed", plateau_name, ref, r.problem, plateau_tol));
        res_.checks.push_back(not_measured("speed", ps_name, ref, r.problem, ps_tol));
        continue;
      }
      try {
        const double plateau = mean_ratio(r, kPlateauFrom, kPlateauTo);
        const double ps = mean_ratio(r, 0.0, 1.0);
        res_.checks.push_back(checked("speed", plateau_name, ref,
                                      ratio_text(plateau) + " × ½ ρ u0²", plateau_tol,
                                      std::abs(plateau - 1.0) <= kPlateauTolerance));
        res_.checks.push_back(checked("speed", ps_name, ref, ratio_text(ps) + " × ½ ρ u0²", ps_tol,
                                      std::abs(ps - 1.0) <= kStagnationTolerance));
        csv += fmt::format("{},{},{},{},{},{}\n", r.u0, r.p_ref(), plateau * r.p_ref(),
                           ps * r.p_ref(), plateau, ps);
      } catch (const std::exception& e) {
        res_.checks.push_back(not_measured("speed", plateau_name, ref, e.what(), plateau_tol));
        res_.checks.push_back(not_measured("speed", ps_name, ref, e.what(), ps_tol));
      }
    }
    write("speed.csv", csv);
    res_.plots.push_back(
        {{"speed",
          "speed.png",
          {"speed.csv"},
          fmt::format(
              "The jet's plateau and p_S over ½ ρ u0² against u0 (h = L/{}, dt = h/(3 u0)), "
              "with the ±{:g}% and ±{:g}% bands.",
              kSpacing, 100 * kPlateauTolerance, 100 * kStagnationTolerance),
          {}},
         "speed.py"});
  }

  void similarity(const std::vector<std::size_t>& runs) {
    std::string csv = fmt::format(
        "# gannet validate: p_center/(rho u0^2) against (t - t0) u0/H, every speed\n"
        "# plateau_from = {}\n# plateau_to = {}\nu0_m_s,t_u0_over_H,p_over_rho_u0sq\n",
        kPlateauFrom, kPlateauTo);
    double lo = 0, hi = 0, u_lo = 0, u_hi = 0;
    int measured = 0;
    std::string missing;
    for (std::size_t i : runs) {
      const Run& r = plan_.runs[i];
      if (!usable(r)) {
        append(missing, "; ", r.problem);
        continue;
      }
      const Table& h = *r.history;
      const auto& t = h.column("t");
      const auto& p = h.column(kCenterColumn);
      const double T = r.duration();
      for (std::size_t k = 0; k < t.size(); ++k) {
        const double tau = (t[k] - *r.t0) / T;
        if (tau >= -0.05) csv += fmt::format("{},{},{}\n", r.u0, tau, p[k] / (r.rho * r.u0 * r.u0));
      }
      try {
        const double plateau = mean_ratio(r, kPlateauFrom, kPlateauTo);
        if (measured == 0 || plateau < lo) lo = plateau, u_lo = r.u0;
        if (measured == 0 || plateau > hi) hi = plateau, u_hi = r.u0;
        ++measured;
      } catch (const std::exception& e) {
        append(missing, "; ", e.what());
      }
    }
    write("similarity.csv", csv);
    const std::string name = "largest plateau difference between speeds";
    const std::string ref = "0: the curves coincide";
    const std::string tol = fmt::format("within {:g}% of ½ ρ u0²", 100 * kSimilarityTolerance);
    if (!missing.empty() || measured < 2)
      res_.checks.push_back(not_measured("similarity", name, ref,
                                         missing.empty() ? "fewer than two speeds" : missing, tol));
    else
      res_.checks.push_back(
          checked("similarity", name, ref,
                  fmt::format("{:.2f}% of ½ ρ u0² ({:.4f} at {:g} m/s, {:.4f} at {:g} m/s)",
                              100 * (hi - lo), hi, u_hi, lo, u_lo),
                  tol, hi - lo <= kSimilarityTolerance));
    res_.plots.push_back(
        {{"similarity",
          "similarity.png",
          {"similarity.csv"},
          "The centre pressure over ρ u0² against (t − t0) u0/H for every speed: one curve if the "
          "flow is self-similar. The shaded band is the plateau window.",
          {}},
         "similarity.py"});
  }

  void convergence(const std::vector<std::size_t>& runs, const std::vector<int>& l_over_h) {
    std::string csv = fmt::format(
        "# gannet validate: the jet's centre pressure at {:g} m/s for several spacings, one dt\n"
        "L_over_h,h_m,dt_s,t0_s,t_minus_t0_s,p_Pa\n",
        kConvergenceSpeed);
    const Run* previous = nullptr;
    int previous_n = 0;
    std::vector<double> diffs;
    std::string missing;
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const Run& r = plan_.runs[runs[k]];
      const std::string label = fmt::format("h = L/{}", l_over_h[k]);
      if (!usable(r)) {
        res_.checks.push_back(
            not_measured("convergence", "p_S, " + label, "½ ρ u0²", r.problem, "report only"));
        append(missing, "; ", r.problem);
        previous = nullptr;
        continue;
      }
      const Table& h = *r.history;
      const auto& t = h.column("t");
      const auto& p = h.column(kCenterColumn);
      for (std::size_t j = 0; j < t.size(); ++j)
        if (t[j] >= *r.t0 - 0.05 * r.duration())
          csv += fmt::format("{},{},{},{},{},{}\n", l_over_h[k], r.spacing(), r.def.time.dt.value(),
                             *r.t0, t[j] - *r.t0, p[j]);
      try {
        res_.checks.push_back(reported("convergence", "p_S, " + label,
                                       fmt::format("½ ρ u0² = {}", pressure(r.p_ref())),
                                       ratio_text(mean_ratio(r, 0.0, 1.0)) + " × ½ ρ u0²"));
        if (previous) {
          const Table& ph = *previous->history;
          const double d = rms_difference(ph.column("t"), ph.column(kCenterColumn), *previous->t0,
                                          t, p, *r.t0, r.duration()) /
                           r.p_ref();
          diffs.push_back(d);
          const std::string pair = fmt::format("h = L/{} to L/{}", previous_n, l_over_h[k]);
          res_.checks.push_back(
              reported("convergence", "L2 difference, " + pair, "0 when converged",
                       fmt::format("{:.4f} × ½ ρ u0² (RMS over [t0, t0 + T])", d)));
          // The same without the impact peak, whose one-step spike dominates the RMS above.
          const double skip = kImpactSkip * r.duration();
          const double late =
              rms_difference(ph.column("t"), ph.column(kCenterColumn), *previous->t0 + skip, t, p,
                             *r.t0 + skip, r.duration() - skip) /
              r.p_ref();
          res_.checks.push_back(reported(
              "convergence", "L2 difference after the impact peak, " + pair, "0 when converged",
              fmt::format("{:.4f} × ½ ρ u0² (RMS over [t0 + {:g} T, t0 + T])", late, kImpactSkip)));
        }
      } catch (const std::exception& e) {
        append(missing, "; ", e.what());
      }
      previous = &r, previous_n = l_over_h[k];
    }
    write("convergence.csv", csv);
    const std::string name = "L2 difference shrinks with refinement";
    const std::string ref = "each difference below the previous one";
    if (l_over_h.size() < 3) {
      res_.checks.push_back(
          reported("convergence", name, ref, "needs three spacings: not checked with --quick"));
    } else if (!missing.empty() || diffs.size() + 1 != l_over_h.size()) {
      res_.checks.push_back(not_measured("convergence", name, ref,
                                         missing.empty() ? "missing curves" : missing,
                                         "strictly decreasing"));
    } else {
      bool shrinks = true;
      std::string values;
      for (std::size_t k = 0; k < diffs.size(); ++k) {
        values += fmt::format("{}{:.4f}", k ? " → " : "", diffs[k]);
        if (k > 0 && !(diffs[k] < diffs[k - 1])) shrinks = false;
      }
      res_.checks.push_back(
          checked("convergence", name, ref, values + " × ½ ρ u0²", "strictly decreasing", shrinks));
    }
    res_.plots.push_back(
        {{"convergence",
          "convergence.png",
          {"convergence.csv"},
          fmt::format("The centre pressure against t − t0 at {:g} m/s for each spacing, all with "
                      "dt = h_finest/(3 u0).",
                      kConvergenceSpeed),
          {}},
         "convergence.py"});
  }

  /// The wall pressure of a jet run at T/2: the profile its line probe wrote nearest t0 + T/2
  /// (each requested time is written at the first step that reaches it to within half a step),
  /// as x/L and p/p0 at the plate's nodes, with the CSV of it. Throws when there is none.
  struct WallProfile {
    std::vector<double> x, p;  ///< x/L, p/(½ rho u0²)
    double t = 0.0;            ///< the profile's time, s
    std::string csv;
  };
  WallProfile wall_profile(const Run& r, std::string header) const {
    const double target = *r.t0 + 0.5 * r.duration();
    const auto& t = r.history->column("t");
    const auto& dt = r.history->column("dt");
    WallProfile w;
    double best_gap = std::numeric_limits<double>::infinity();
    fs::path best;
    for (double requested : r.profile_times) {
      std::size_t k = 0;
      while (k < t.size() && t[k] < requested - 0.5 * dt[k]) ++k;
      if (k == t.size()) continue;
      const fs::path file = r.dir / "profiles" / postproc::profile_file_name(kWallProbe, requested);
      if (!fs::exists(file)) continue;
      if (std::abs(t[k] - target) < best_gap) best_gap = std::abs(t[k] - target), w.t = t[k], best = file;
    }
    if (best.empty())
      throw std::runtime_error(fmt::format("no profile of probe '{}' in {}", kWallProbe,
                                           (r.dir / "profiles").string()));
    const Table prof = read_table(best);
    const auto& x = prof.column("x");
    const auto& p = prof.column("p");
    w.csv = std::move(header);
    w.csv += fmt::format("# t_s = {}\n# t_minus_t0_s = {}\n# T_s = {}\nx_over_L,p_over_p0\n", w.t,
                         w.t - *r.t0, r.duration());
    for (std::size_t k = 0; k < x.size(); ++k) {
      w.x.push_back(x[k] / r.width), w.p.push_back(p[k] / r.p_ref());
      w.csv += fmt::format("{},{}\n", w.x.back(), w.p.back());
    }
    return w;
  }

  /// The wall pressure at T/2 against the exact steady planar jet. That jet is inviscid and
  /// slides along the plate, so the run compared with it is the jet with free slip (`slip`).
  /// The case's own no-slip run is reported beside it: at Re = 2e5 its boundary layer is far
  /// thinner than h, and no slip puts it in the first triangles, whose spurious divergence makes
  /// node-to-node wall-pressure noise of order rho u0 h/dt that does not fall with h (README).
  void profile(std::size_t slip, std::size_t no_slip) {
    const std::string name = fmt::format("pressure profile at T/2, |x| < {:g} L", kProfileRange);
    const std::string ref = "exact steady planar jet (planar_jet_pressure_profile.csv)";
    const std::string tol = fmt::format("max |Δp| within {:g} p0", kProfileTolerance);
    const Table reference = parse_table(kPlanarJetReferenceText, "planar_jet_pressure_profile.csv");
    const auto& xr = reference.column("x_over_b");
    const auto& pr = reference.column("p_over_p0");
    std::string ref_csv =
        "# Exact steady planar jet on an infinite plate (Milne-Thomson), mirrored\n"
        "x_over_L,p_over_p0\n";
    for (std::size_t k = xr.size(); k-- > 1;) ref_csv += fmt::format("{},{}\n", -xr[k], pr[k]);
    for (std::size_t k = 0; k < xr.size(); ++k) ref_csv += fmt::format("{},{}\n", xr[k], pr[k]);
    write("profile_reference.csv", ref_csv);
    res_.plots.push_back(
        {{"profile",
          "profile.png",
          {"profile.csv", "profile_reference.csv", "profile_no_slip.csv"},
          fmt::format("The pressure along the plate over ½ ρ u0² against x/L at t0 + T/2 ({}, "
                      "h = L/{}), with free slip (checked) and with the case's no slip "
                      "(reported), over the exact steady planar jet.",
                      speed_text(plan_.runs[slip].u0), kSpacing),
          {}},
         "profile.py"});
    struct Series {
      std::size_t run;
      const char* file;
      const char* wall;
      bool check;
    };
    for (const Series& series : {Series{slip, "profile.csv", "free slip", true},
                                 Series{no_slip, "profile_no_slip.csv", "no slip", false}}) {
      const Run& r = plan_.runs[series.run];
      const std::string label = fmt::format("{}, {}", name, series.wall);
      std::string header = fmt::format(
          "# gannet validate: the pressure along the plate at t0 + T/2, {}, {}\n",
          speed_text(r.u0), series.wall);
      header += fmt::format("# x_range = {}\n# tolerance = {}\n", kProfileRange, kProfileTolerance);
      auto missing = [&](const std::string& why) {
        write(series.file, header + "x_over_L,p_over_p0\n");
        res_.checks.push_back(series.check ? not_measured("profile", label, ref, why, tol)
                                           : reported("profile", label, ref, "not measured: " + why));
      };
      if (!usable(r)) {
        missing(r.problem);
        continue;
      }
      try {
        const WallProfile w = wall_profile(r, header);
        write(series.file, w.csv);
        const auto d = max_profile_difference(w.x, w.p, xr, pr, kProfileRange);
        if (!d) throw std::runtime_error("no plate node within the range");
        const std::string value = fmt::format(
            "{:.4f} p0 at x = {:+.3f} L ({} nodes; profile at t − t0 = {:.4g} ms, T/2 = {:.4g} ms)",
            d->value, d->at, d->samples, 1e3 * (w.t - *r.t0), 0.5e3 * r.duration());
        res_.checks.push_back(series.check
                                  ? checked("profile", label, ref, value, tol, d->value <= kProfileTolerance)
                                  : reported("profile", label, ref, value));
      } catch (const std::exception& e) {
        missing(e.what());
      }
    }
  }

  void birds(std::size_t hemi, std::size_t flat) {
    std::string csv = fmt::format(
        "# gannet validate: the birds' centre pressure over P_s = ½ rho u0² against t u0/L, t from "
        "first contact\n# plateau_from = {}\n# plateau_to = {}\nshape,t_u0_over_L,p_over_Ps\n",
        kPlateauFrom, kPlateauTo);
    std::map<std::string, double> peaks;
    for (std::size_t i : {hemi, flat}) {
      const Run& r = plan_.runs[i];
      const std::string shape =
          r.def.bodies.front().shape == "bird_flat" ? "flat" : "hemispherical";
      const std::string tol = fmt::format("within {:g}%", 100 * kBirdPlateauTolerance);
      const std::string ref = fmt::format("P_s = ½ ρ u0² = {}", pressure(r.p_ref()));
      const std::string plateau_name = fmt::format(
          "plateau, mean p/P_s over t u0/L in [{:g}, {:g}], {}", kPlateauFrom, kPlateauTo, shape);
      if (!usable(r)) {
        res_.checks.push_back(not_measured("birds", plateau_name, ref, r.problem, tol));
        continue;
      }
      const Table& h = *r.history;
      const auto& t = h.column("t");
      const auto& p = h.column(kCenterColumn);
      const double T = r.duration();
      std::vector<double> tau, ratio;
      for (std::size_t k = 0; k < t.size(); ++k) {
        tau.push_back((t[k] - *r.t0) / T), ratio.push_back(p[k] / r.p_ref());
        if (tau.back() >= -0.05) csv += fmt::format("{},{},{}\n", shape, tau.back(), ratio.back());
      }
      try {
        const double plateau = mean_ratio(r, kPlateauFrom, kPlateauTo);
        res_.checks.push_back(checked("birds", plateau_name, ref, ratio_text(plateau), tol,
                                      std::abs(plateau - 1.0) <= kBirdPlateauTolerance));
      } catch (const std::exception& e) {
        res_.checks.push_back(not_measured("birds", plateau_name, ref, e.what(), tol));
      }
      const auto peak = std::max_element(ratio.begin(), ratio.end());
      peaks[shape] = *peak;
      res_.checks.push_back(
          reported("birds", "peak p/P_s, " + shape,
                   fmt::format("Hugoniot P_H = ρ (c0 + 2 u0) u0 = {:.4g} P_s, out of reach of an "
                               "incompressible model",
                               2.0 * (kWaterSoundSpeed + 2.0 * r.u0) / r.u0),
                   fmt::format("{:.4g} at t u0/L = {:.3f}", *peak,
                               tau[static_cast<std::size_t>(peak - ratio.begin())])));
      const auto drop = first_time_below(tau, ratio, kPlateauFrom, kBirdDropLevel);
      res_.checks.push_back(
          reported("birds",
                   fmt::format("drop: first t u0/L ≥ {:g} with p/P_s < {:g}, {}", kPlateauFrom,
                               kBirdDropLevel, shape),
                   "about 1 (Wilbeck: duration L/u0)",
                   drop ? fmt::format("{:.3f} (t − t0 = {:.4g} ms)", *drop, 1e3 * *drop * T)
                        : std::string("never, to the end of the run")));
    }
    write("birds.csv", csv);
    const std::string name = "flat-ended peak above hemispherical peak";
    const std::string ref = "Cerquaglia et al. 2017 §4";
    if (peaks.size() == 2)
      res_.checks.push_back(
          checked("birds", name, ref,
                  fmt::format("{:.4g} P_s vs {:.4g} P_s", peaks["flat"], peaks["hemispherical"]),
                  "flat > hemispherical", peaks["flat"] > peaks["hemispherical"]));
    else
      res_.checks.push_back(
          not_measured("birds", name, ref, "a bird run failed", "flat > hemispherical"));
    res_.plots.push_back(
        {{"birds",
          "birds.png",
          {"birds.csv"},
          "The centre pressure over P_s = ½ ρ u0² against t u0/L from first contact, both bird "
          "shapes at 100 m/s, h = 6 mm.",
          {}},
         "birds.py"});
  }

  /// The dam break through the elastic gate (Antoci et al. 2007): the gate tip's displacement
  /// against the experiment's, and the authors' SPH shown alongside.
  void gate(std::size_t index) {
    const Run& r = plan_.runs[index];
    const auto ref = parse_series(kGateTipReferenceText, "antoci2007_gate_tip.csv");
    const auto series = [&](const char* name) -> const Series& {
      const auto it = ref.find(name);
      if (it == ref.end())
        throw std::logic_error(fmt::format("antoci2007_gate_tip.csv: no series '{}'", name));
      return it->second;
    };
    const Series& exp_x = series("exp_x");
    const Series& exp_y = series("exp_y");
    const Series& sph_x = series("sph_x");
    const Series& sph_y = series("sph_y");
    const Peak ex = find_peak(exp_x.t, exp_x.value), ey = find_peak(exp_y.t, exp_y.value);
    const Peak sx = find_peak(sph_x.t, sph_x.value), sy = find_peak(sph_y.t, sph_y.value);

    std::string csv = fmt::format(
        "# gannet validate: the gate tip's displacement against time, each series less its first "
        "value\n# x: horizontal, away from the water (+x); y: vertical (up)\n"
        "# exp_peak_x_mm = {}\n# exp_peak_x_t_s = {}\n# exp_peak_y_mm = {}\n"
        "# peak_x_tolerance = {}\n# peak_y_tolerance = {}\n# peak_time_tolerance_s = {}\n"
        "series,t_s,disp_mm\n",
        1e3 * ex.value, ex.t, 1e3 * ey.value, kGatePeakXTolerance, kGatePeakYTolerance,
        kGateTimeTolerance);
    for (const auto& [name, s] : ref)
      for (std::size_t k = 0; k < s.t.size(); ++k)
        csv += fmt::format("{},{},{}\n", name, s.t[k], 1e3 * s.value[k]);
    res_.plots.push_back(
        {{"gate",
          "gate.png",
          {"gate.csv"},
          "The gate tip's horizontal and vertical displacement against time, gannet over the "
          "experiment and the SPH of Antoci, Gallati and Sibilla (2007).",
          {}},
         "gate.py"});

    const std::string source = "Antoci et al. 2007";
    const std::string x_name = "peak horizontal tip displacement";
    const std::string x_ref = fmt::format("experiment {:.1f} mm at {:.3f} s ({}; SPH {:.1f} mm)",
                                          1e3 * ex.value, ex.t, source, 1e3 * sx.value);
    const std::string x_tol = fmt::format("within {:g}%", 100 * kGatePeakXTolerance);
    const std::string y_name = "peak vertical tip displacement";
    const std::string y_ref = fmt::format("experiment {:.1f} mm at {:.3f} s ({}; SPH {:.1f} mm)",
                                          1e3 * ey.value, ey.t, source, 1e3 * sy.value);
    const std::string y_tol = fmt::format("within {:g}%", 100 * kGatePeakYTolerance);
    const std::string t_name = "time of the horizontal peak";
    const std::string t_ref = fmt::format("experiment {:.3f} s (SPH {:.3f} s)", ex.t, sx.t);
    const std::string t_tol = fmt::format("within {:g} s", kGateTimeTolerance);
    const std::string rms_name = "RMS difference of the horizontal curve";
    const std::string rms_ref = fmt::format("experiment, at its {} sample times", exp_x.t.size());
    const std::string it_name = "mean coupling iterations per step";
    const std::string it_ref = fmt::format("{}, tolerance {:g}, at most {}", r.def.coupling.scheme,
                                           r.def.coupling.tolerance, r.def.coupling.max_iterations);
    const auto fail_all = [&](const std::string& why) {
      write("gate.csv", csv);
      res_.checks.push_back(not_measured("gate", x_name, x_ref, why, x_tol));
      res_.checks.push_back(not_measured("gate", y_name, y_ref, why, y_tol));
      res_.checks.push_back(not_measured("gate", t_name, t_ref, why, t_tol));
      res_.checks.push_back(reported("gate", rms_name, rms_ref, "not measured: " + why));
      res_.checks.push_back(reported("gate", it_name, it_ref, "not measured: " + why));
    };
    if (!usable(r)) return fail_all(r.problem);
    try {
      const Table& h = *r.history;
      const auto& t = h.column("t");
      const std::vector<double> ux = offset_from_first(h.column(kGateTipX));
      const std::vector<double> uy = offset_from_first(h.column(kGateTipY));
      for (std::size_t k = 0; k < t.size(); ++k)
        csv +=
            fmt::format("gannet_x,{},{}\ngannet_y,{},{}\n", t[k], 1e3 * ux[k], t[k], 1e3 * uy[k]);
      write("gate.csv", csv);
      const Peak gx = find_peak(t, ux), gy = find_peak(t, uy);
      const double rx = gx.value / ex.value, ry = gy.value / ey.value;
      res_.checks.push_back(checked(
          "gate", x_name, x_ref,
          fmt::format("{:.1f} mm ({}) at {:.3f} s", 1e3 * gx.value, signed_percent(rx - 1.0), gx.t),
          x_tol, std::abs(rx - 1.0) <= kGatePeakXTolerance));
      res_.checks.push_back(checked(
          "gate", y_name, y_ref,
          fmt::format("{:.1f} mm ({}) at {:.3f} s", 1e3 * gy.value, signed_percent(ry - 1.0), gy.t),
          y_tol, std::abs(ry - 1.0) <= kGatePeakYTolerance));
      res_.checks.push_back(checked("gate", t_name, t_ref,
                                    fmt::format("{:.3f} s ({:+.3f} s)", gx.t, gx.t - ex.t), t_tol,
                                    std::abs(gx.t - ex.t) <= kGateTimeTolerance));
      const auto rms = rms_at_samples(t, ux, exp_x.t, exp_x.value);
      res_.checks.push_back(
          reported("gate", rms_name, rms_ref,
                   rms ? fmt::format("{:.1f} mm ({:.0f}% of the experiment's peak; {} samples)",
                                     1e3 * rms->value, 100 * rms->value / ex.value, rms->samples)
                       : std::string("no experimental sample inside the run")));
      // Mean over the steps: the rows after the initial state (step 0), where there is one.
      const auto& it = h.column(kCouplingColumn);
      const std::vector<double>* step = h.has("step") ? &h.column("step") : nullptr;
      double sum = 0.0;
      std::size_t n = 0;
      for (std::size_t k = 0; k < it.size(); ++k)
        if (!step || (*step)[k] > 0.0) sum += it[k], ++n;
      res_.checks.push_back(
          reported("gate", it_name, it_ref,
                   n ? fmt::format("{:.2f} ({} steps)", sum / static_cast<double>(n), n)
                     : std::string("no steps")));
    } catch (const std::exception& e) {
      res_.checks.erase(std::remove_if(res_.checks.begin(), res_.checks.end(),
                                       [](const Check& c) { return c.study == "gate"; }),
                        res_.checks.end());
      fail_all(e.what());
    }
  }

  /// Bookkeeping of every run: it completes, its area, its momentum, and the energy plot.
  void bookkeeping() {
    std::string csv = fmt::format(
        "# gannet validate: area against the fluid in the domain, 1 + (A - V)/A0, and kinetic energy of every run against (t - t0)/T\n"
        "# area_tolerance = {}\nrun,t_over_T,area_in_domain,ke_over_ke0\n",
        kAreaTolerance);
    for (Run& r : plan_.runs) {
      const std::string log = fs::relative(r.log, out_).string();
      res_.checks.push_back(checked(
          "bookkeeping", fmt::format("run {} completes", r.name), "exit 0",
          r.result.ok() ? r.result.describe() : fmt::format("{}, see {}", r.result.describe(), log),
          "exit 0", r.result.ok()));
      if (!r.history) continue;
      const Table& h = *r.history;
      const auto& t = h.column("t");
      const auto& area = h.column("area");
      const auto& ke = h.column("kinetic_energy");
      const double t0 = r.t0.value_or(0.0), T = r.duration();
      // Against the fluid still in the domain: the dam break's water runs off the end of its
      // floor and out of the domain box, which takes it out of the reference volume too. The
      // plot shows what is checked: 1 + (A(t) - V(t))/A(0).
      // A history without the column (older than 1a9b766) holds A(0) throughout.
      const std::vector<double> held = h.has("reference_volume")
                                           ? h.column("reference_volume")
                                           : std::vector<double>(area.size(), area[0]);
      for (std::size_t k = 0; k < t.size(); ++k)
        csv += fmt::format("{},{},{},{}\n", r.name, (t[k] - t0) / T, 1.0 + (area[k] - held[k]) / area[0],
                           ke[0] != 0.0 ? ke[k] / ke[0] : std::numeric_limits<double>::quiet_NaN());
      const double drift = max_relative_drift(area, held);
      const double left = 1.0 - held.back() / area[0];  // the fluid that left the domain box
      res_.checks.push_back(checked("bookkeeping", fmt::format("area drift, {}", r.name),
                                    fmt::format("initial area {:.6g} mm²", area[0] * 1e6),
                                    signed_percent(drift) + " (largest)" +
                                        (left > 1e-9 ? fmt::format("; {:.2f}% of the fluid left the domain box", 100 * left) : ""),
                                    fmt::format("within {:g}%", 100 * kAreaTolerance),
                                    std::abs(drift) <= kAreaTolerance));
      if (r.u0 > 0.0) momentum(r);  // the gate's water starts at rest: no momentum to balance
    }
    write("bookkeeping.csv", csv);
    res_.plots.push_back(
        {{"bookkeeping",
          "bookkeeping.png",
          {"bookkeeping.csv"},
          "The fluid area against the fluid still in the domain, 1 + (A(t) − V(t))/A(0) (V is "
          "A(0) until fluid leaves the domain box), and the kinetic energy over its initial "
          "value, against (t − t0)/T (not drawn for a run that starts at rest, the dam break); "
          "the band is the ±1% area tolerance.",
          {}},
         "bookkeeping.py"});
  }

 private:
  /// The plate's impulse along the body's motion against its momentum rho A(0) u0, and the
  /// balance with what the fluid still carries at the end (fragments.csv, last frame).
  void momentum(const Run& r) {
    const Table& h = *r.history;
    const std::string fx = std::string(kPlateName) + ".fx", fy = std::string(kPlateName) + ".fy";
    const std::string ref_text = "ρ A(0) u0";
    const std::string balance_name = fmt::format("momentum balance, {}", r.name);
    const std::string balance_tol = fmt::format("within {:g}%", 100 * kMomentumTolerance);
    try {
      const auto& t = h.column("t");
      std::vector<double> along(t.size());
      for (std::size_t k = 0; k < t.size(); ++k)
        along[k] = h.column(fx)[k] * r.direction.x + h.column(fy)[k] * r.direction.y;
      const double p0 = r.rho * h.column("area")[0] * r.u0;  // N s/m
      const double impulse = step_integral(t, along);
      res_.checks.push_back(reported("bookkeeping",
                                     fmt::format("plate impulse / momentum, {}", r.name),
                                     fmt::format("{} = {:.4g} N s/m", ref_text, p0),
                                     fmt::format("{:.4f} (to t − t0 = {:.3g} T)", impulse / p0,
                                                 (t.back() - r.t0.value_or(0.0)) / r.duration())));
      // The fluid's momentum along the motion at the end, N s/m, with the solver's lumped masses.
      const double left =
          h.column("momentum_x").back() * r.direction.x + h.column("momentum_y").back() * r.direction.y;
      const double balance = (impulse + left) / p0;
      res_.checks.push_back(checked("bookkeeping", balance_name, ref_text,
                                    fmt::format("{} (impulse {:.4f} + fluid's at the end {:.4f})",
                                                ratio_text(balance), impulse / p0, left / p0),
                                    balance_tol, std::abs(balance - 1.0) <= kMomentumTolerance));
    } catch (const std::exception& e) {
      res_.checks.push_back(
          not_measured("bookkeeping", balance_name, ref_text, e.what(), balance_tol));
    }
  }

  fs::path out_;
  Plan& plan_;
  Results& res_;
};

// ---------------------------------------------------------------------------------------------
// Plots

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
  if (fs::is_directory(kPlotsSourceDir)) return kPlotsSourceDir;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path(kPlotsSourceDir) : exe.parent_path() / ".." / ".." / "validation" / "plots";
}

Plotter find_plotter(const fs::path& log) {
  Plotter p;
  p.scripts = plots_dir();
  if (!fs::is_regular_file(p.scripts / "gannet_plot.py")) {
    p.note = fmt::format(
        "**skipped**: the plot scripts are not in {} (set GANNET_PLOTS_DIR to "
        "the folder validation/plots of the source tree)",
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

/// Runs each plot's script; a plot that cannot be made says why in its entry. Returns the note
/// on how the plots were made, or why they were skipped.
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

/// The definitions and the reasons for the tolerances, for the report.
std::vector<std::string> notes(bool quick) {
  std::vector<std::string> n{
      "**t0**, first contact: the first row of history.csv with a non-zero centre pressure "
      "`center.p`. **T** = H/u0 for the jet (H = 100 mm), L/u0 for a bird (L its length).",
      "Means and integrals over time use the trapezoid rule on the history rows, with the "
      "window's ends interpolated. **Plateau** = the mean of `center.p` over [t0 + 0.3 T, "
      "t0 + 0.7 T]; **p_S** = (1/T) ∫ `center.p` dt over [t0, t0 + T], impact peak included "
      "(REFERENCE.md). Both against ½ ρ u0², within 3% and 10% (REFERENCE.md).",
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
      "not fall with h (README, Validation). Tolerance 0.1 p0: the reference is steady and inviscid, "
      "while at T/2 the run's centre pressure still carries about 5% of impact transient "
      "(README, Validation), and the wall pressure is a nodal value at h = L/20 on a profile "
      "whose slope reaches 0.85 p0 per L, about 0.04 p0 per spacing.",
      "**Area drift**: the largest |A(t) − V(t)|/A(0) over the whole run, within 1% "
      "(REFERENCE.md), where A is the history's `area` and V its `reference_volume`: the fluid "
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
    const CaseDef base = plan.resolve(kJetCase, {});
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
    hemi_run = plan.add(kHemiCase, kHemiCase, {"output.vtk_interval=0"});
    flat_run = plan.add(kFlatCase, kFlatCase, {"output.vtk_interval=0"});
  }
  if (wants("gate")) gate_run = plan.add(kGateCase, kGateCase, {"output.vtk_interval=0"});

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
  const std::vector<JobResult> results = run_jobs(options.program, job_list, jobs, stderr);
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
  report.commit = fmt::format("{}{}", kGitCommit,
                              kGitLocalChanges ? ", with local changes (the work tree differed "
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
