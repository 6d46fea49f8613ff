// The bookkeeping of `gannet validate`, on every run of the plan: it completes, its area holds,
// its momentum balances, a plate takes no lateral impulse, and a retried step's pressure is as
// smooth as the nominal steps' (studies.hpp).

#include <fmt/format.h>

#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "validation/format.hpp"
#include "validation/metrics.hpp"
#include "validation/studies.hpp"

namespace gannet::validation {

namespace fs = std::filesystem;

namespace {

/// The target whose force makes the impulse: the plate, or the leading edge.
std::string loaded_target(const Table& h) {
  for (const char* name : {"plate", "edge"})
    if (h.has(std::string(name) + ".fx")) return name;
  throw std::runtime_error("no plate.fx or edge.fx column in history.csv");
}

/// Sum of F_n . d dt_n over the rows, N s/m: each row's force is the implicit Euler reaction
/// over its own step.
double impulse_along(const Table& h, const std::string& target, Vec2 d) {
  const auto& fx = h.column(target + ".fx");
  const auto& fy = h.column(target + ".fy");
  std::vector<double> along(fx.size());
  for (std::size_t k = 0; k < fx.size(); ++k) along[k] = fx[k] * d.x + fy[k] * d.y;
  return step_integral(h.column("t"), along);
}

}  // namespace

/// Bookkeeping of every run: it completes, its area, its momentum, and the energy plot.
void Studies::bookkeeping() {
  std::string csv = fmt::format(
      "# gannet validate: area against the fluid in the domain, 1 + (A - V)/A0, and kinetic energy "
      "of every run against (t - t0)/T\n"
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
      csv +=
          fmt::format("{},{},{},{}\n", r.name, (t[k] - t0) / T, 1.0 + (area[k] - held[k]) / area[0],
                      ke[0] != 0.0 ? ke[k] / ke[0] : std::numeric_limits<double>::quiet_NaN());
    const double left = 1.0 - held.back() / area[0];  // the fluid that left the domain box
    if (h.has("mass")) {
      // The weakly compressible fluid's area follows its pressure: its mass is what is kept.
      const auto& mass = h.column("mass");
      const double drift = max_relative_drift(mass, std::vector<double>(mass.size(), mass[0]));
      res_.checks.push_back(checked(
          "bookkeeping", fmt::format("mass drift, {}", r.name),
          fmt::format("initial mass {:.6g} kg/m", mass[0]), signed_percent(drift) + " (largest)",
          fmt::format("within {:g}%", 100 * kAreaTolerance), std::abs(drift) <= kAreaTolerance));
    } else {
      const double drift = max_relative_drift(area, held);
      const std::string name = fmt::format("area drift, {}", r.name);
      const std::string ref = fmt::format("initial area {:.6g} mm²", area[0] * 1e6);
      const std::string value =
          signed_percent(drift) + " (largest)" +
          (left > 1e-9 ? fmt::format("; {:.2f}% of the fluid left the domain box", 100 * left)
                       : "");
      res_.checks.push_back(
          r.comparison
              ? reported("bookkeeping", name, ref + " (a formulation for comparison)", value)
              : checked("bookkeeping", name, ref, value,
                        fmt::format("within {:g}%", 100 * kAreaTolerance),
                        std::abs(drift) <= kAreaTolerance));
    }
    // The gate's and the dam break's water start at rest: no momentum to balance.
    if (r.u0 > 0.0) momentum(r);
    if (r.u0 > 0.0 && h.has("plate.fx")) lateral(r);
    if (r.u0 > 0.0 && h.has(r.center)) retried_steps(r);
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

/// The target's impulse along the body's motion against its momentum rho A(0) u0, and the
/// balance with what the fluid still carries at the end.
void Studies::momentum(const Run& r) {
  const Table& h = *r.history;
  const std::string ref_text = "ρ A(0) u0";
  const std::string what = fmt::format("{}, {}", r.name, r.wall_condition);
  const std::string balance_name = fmt::format("momentum balance, {}", what);
  const std::string balance_tol = fmt::format("within {:g}%", 100 * kMomentumTolerance);
  try {
    const auto& t = h.column("t");
    // Every target's impulse: the piston's floor takes it, its side walls none.
    std::string target;
    double impulse = 0.0;
    for (const auto& each : r.def.targets)
      if (h.has(each.name + ".fx")) {
        target += (target.empty() ? "" : " + ") + each.name;
        impulse += impulse_along(h, each.name, r.direction);
      }
    if (target.empty()) target = loaded_target(h);         // throws: none has a force column
    const double p0 = r.rho * h.column("area")[0] * r.u0;  // N s/m
    res_.checks.push_back(reported("bookkeeping",
                                   fmt::format("{} impulse / momentum, {}", target, what),
                                   fmt::format("{} = {:.4g} N s/m", ref_text, p0),
                                   fmt::format("{:.4f} (to t − t0 = {:.3g} T)", impulse / p0,
                                               (t.back() - r.t0.value_or(0.0)) / r.duration())));
    // The fluid's momentum along the motion at the end, N s/m: the particles' carried masses.
    const double left = h.column("momentum_x").back() * r.direction.x +
                        h.column("momentum_y").back() * r.direction.y;
    const double balance = (impulse + left) / p0;
    const std::string value = fmt::format("{} (impulse {:.4f} + fluid's at the end {:.4f})",
                                          ratio_text(balance), impulse / p0, left / p0);
    // On the leading edge the fluid runs down the flanks at the end, along the motion, and the
    // sliding wall nodes' share of it (their lumped mass, which no particle carries) is not in
    // the fluid's momentum: reported (docs/validation.md, "Momentum on a curved wall").
    // So on the piston, whose fluid slides down its side walls.
    if ((target == "edge" || r.case_name == kPistonCase) && r.wall_condition != "no_slip_nodal")
      res_.checks.push_back(reported("bookkeeping", balance_name, ref_text, value));
    else
      res_.checks.push_back(checked("bookkeeping", balance_name, ref_text, value, balance_tol,
                                    std::abs(balance - 1.0) <= kMomentumTolerance));
  } catch (const std::exception& e) {
    res_.checks.push_back(
        not_measured("bookkeeping", balance_name, ref_text, e.what(), balance_tol));
  }
}

/// A symmetric impact on the plate: its impulse across the motion against the one along it.
void Studies::lateral(const Run& r) {
  const std::string name = fmt::format("lateral impulse, {}, {}", r.name, r.wall_condition);
  const std::string ref = "0 (a symmetric impact); of the normal impulse";
  const std::string tol = fmt::format("under {:g}%", 100 * kLateralTolerance);
  try {
    const Table& h = *r.history;
    const double normal = impulse_along(h, "plate", r.direction);
    const double across = impulse_along(h, "plate", {-r.direction.y, r.direction.x});
    const double share = std::abs(across) / std::abs(normal);
    res_.checks.push_back(checked("symmetry", name, ref,
                                  fmt::format("{:.4f}% ({:+.4g} N s/m across, {:.4g} N s/m along)",
                                              100 * share, across, normal),
                                  tol, share < kLateralTolerance));
  } catch (const std::exception& e) {
    res_.checks.push_back(not_measured("symmetry", name, ref, e.what(), tol));
  }
}

/// The impact pressure in the steps shorter than the case's dt (retried, or regrowing after a
/// retry) against the nominal steps: the jump of a row from the mean of its two neighbours,
/// after the impact peak (its first kImpactSkip T).
void Studies::retried_steps(const Run& r) {
  const std::string name = fmt::format("pressure in retried steps, {}", r.name);
  const std::string ref = "the largest jump of the nominal steps";
  const std::string tol = fmt::format("no jump over {:g} P_s beyond theirs", kRetryJumpTolerance);
  if (!usable(r)) {
    res_.checks.push_back(not_measured("bookkeeping", name, ref, r.problem, tol));
    return;
  }
  try {
    const Table& h = *r.history;
    const auto& t = h.column("t");
    const auto& dt = h.column("dt");
    const auto& p = h.column(r.center);
    const auto& retries = h.column("retries");
    const double nominal = r.def.time.dt.value(), from = *r.t0 + kImpactSkip * r.duration();
    double short_jump = 0.0, nominal_jump = 0.0, at = 0.0;
    long short_steps = 0;
    for (std::size_t k = 1; k + 1 < t.size(); ++k) {
      if (t[k] < from) continue;
      const double jump = std::abs(p[k] - 0.5 * (p[k - 1] + p[k + 1])) / r.p_ref();
      if (retries[k] > 0.0 || dt[k] < 0.99 * nominal) {
        ++short_steps;
        if (jump > short_jump) short_jump = jump, at = t[k];
      } else {
        nominal_jump = std::max(nominal_jump, jump);
      }
    }
    const std::string value =
        short_steps == 0
            ? fmt::format(
                  "no short step after the impact peak (nominal steps' largest jump "
                  "{:.3f} P_s)",
                  nominal_jump)
            : fmt::format("{:.3f} P_s at t = {:.4g} ms ({} short steps); nominal steps {:.3f} P_s",
                          short_jump, 1e3 * at, short_steps, nominal_jump);
    res_.checks.push_back(checked("bookkeeping", name, ref, value, tol,
                                  short_jump <= std::max(kRetryJumpTolerance, nominal_jump)));
  } catch (const std::exception& e) {
    res_.checks.push_back(not_measured("bookkeeping", name, ref, e.what(), tol));
  }
}

}  // namespace gannet::validation
