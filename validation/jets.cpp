// The jet studies of `gannet validate`: speed, similarity, convergence and the wall-pressure
// profile, all on cases/jet_plate.toml (studies.hpp).

#include <fmt/format.h>

#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>

#include "postproc/profile.hpp"
#include "validation/build.hpp"
#include "validation/format.hpp"
#include "validation/metrics.hpp"
#include "validation/studies.hpp"

namespace gannet::validation {

namespace fs = std::filesystem;

void Studies::speed(const std::vector<std::size_t>& standard,
                    const std::vector<std::size_t>& long_jets) {
  std::string csv = fmt::format(
      "# gannet validate: the jet's centre pressure against its speed, h = L/{}, dt = h/(3 u0);\n"
      "# jet H = 5 L (the case's: p_S checked) and H = 10 L (long: the plateau checked)\n"
      "# plateau_tolerance = {}\n# p_S_tolerance = {}\n"
      "jet,u0_m_s,p_ref_Pa,plateau_Pa,p_S_Pa,plateau_ratio,p_S_ratio\n",
      kSpacing, kPlateauTolerance, kStagnationTolerance);
  struct Family {
    const std::vector<std::size_t>& runs;
    const char* jet;    // the csv's label
    const char* label;  // the checks'
    bool plateau;       // which of the two it checks; the other is reported
  };
  for (const Family& f : {Family{standard, "standard", "jet H = 5 L", false},
                          Family{long_jets, "long", "long jet H = 10 L", true}}) {
    for (std::size_t i : f.runs) {
      const Run& r = plan_.runs[i];
      const std::string ref = fmt::format("½ ρ u0² = {}", pressure(r.p_ref()));
      const std::string plateau_name = fmt::format("plateau, {}, {}", f.label, speed_text(r.u0));
      const std::string ps_name = fmt::format("p_S, {}, {}", f.label, speed_text(r.u0));
      const std::string plateau_tol = fmt::format("within {:g}%", 100 * kPlateauTolerance);
      const std::string ps_tol = fmt::format("within {:g}%", 100 * kStagnationTolerance);
      const auto missing = [&](const std::string& why) {
        res_.checks.push_back(f.plateau
                                  ? not_measured("speed", plateau_name, ref, why, plateau_tol)
                                  : reported("speed", plateau_name, ref, "not measured: " + why));
        res_.checks.push_back(!f.plateau ? not_measured("speed", ps_name, ref, why, ps_tol)
                                         : reported("speed", ps_name, ref, "not measured: " + why));
      };
      if (!usable(r)) {
        missing(r.problem);
        continue;
      }
      try {
        const double plateau = mean_ratio(r, kPlateauFrom, kPlateauTo);
        const double ps = mean_ratio(r, 0.0, 1.0);
        const std::string pv = ratio_text(plateau) + " × ½ ρ u0²";
        const std::string sv = ratio_text(ps) + " × ½ ρ u0²";
        res_.checks.push_back(f.plateau ? checked("speed", plateau_name, ref, pv, plateau_tol,
                                                  std::abs(plateau - 1.0) <= kPlateauTolerance)
                                        : reported("speed", plateau_name, ref, pv));
        res_.checks.push_back(!f.plateau ? checked("speed", ps_name, ref, sv, ps_tol,
                                                   std::abs(ps - 1.0) <= kStagnationTolerance)
                                         : reported("speed", ps_name, ref, sv));
        csv += fmt::format("{},{},{},{},{},{},{}\n", f.jet, r.u0, r.p_ref(), plateau * r.p_ref(),
                           ps * r.p_ref(), plateau, ps);
      } catch (const std::exception& e) {
        missing(e.what());
      }
    }
  }
  write("speed.csv", csv);
  res_.plots.push_back(
      {{"speed",
        "speed.png",
        {"speed.csv"},
        fmt::format("The jet's centre pressure over ½ ρ u0² against u0 (h = L/{}, dt = h/(3 u0)): "
                    "the plateau of the long jet (H = 10 L, ±{:g}% band) and p_S of the case's "
                    "jet (H = 5 L, ±{:g}% band), each with the other measure of the same runs.",
                    kSpacing, 100 * kPlateauTolerance, 100 * kStagnationTolerance),
        {}},
       "speed.py"});
}

void Studies::similarity(const std::vector<std::size_t>& runs) {
  std::string csv = fmt::format(
      "# gannet validate: p_center/(rho u0^2) against (t - t0) u0/H, every speed, long jet\n"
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
    const auto& p = h.column(r.center);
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
        "The long jet's (H = 10 L) centre pressure over ρ u0² against (t − t0) u0/H for every "
        "speed: one curve if the flow is self-similar. The shaded band is the plateau window.",
        {}},
       "similarity.py"});
}

void Studies::convergence(const std::vector<std::size_t>& runs, const std::vector<int>& l_over_h) {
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
        const double d = rms_difference(ph.column("t"), ph.column(kCenterColumn), *previous->t0, t,
                                        p, *r.t0, r.duration()) /
                         r.p_ref();
        diffs.push_back(d);
        const std::string pair = fmt::format("h = L/{} to L/{}", previous_n, l_over_h[k]);
        res_.checks.push_back(reported("convergence", "L2 difference, " + pair, "0 when converged",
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
Studies::WallProfile Studies::wall_profile(const Run& r, std::string header) const {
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
    if (std::abs(t[k] - target) < best_gap)
      best_gap = std::abs(t[k] - target), w.t = t[k], best = file;
  }
  if (best.empty())
    throw std::runtime_error(
        fmt::format("no profile of probe '{}' in {}", kWallProbe, (r.dir / "profiles").string()));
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

/// The long jet's wall pressure at T/2 against the exact steady planar jet. That jet is inviscid
/// and slides along the plate: the free-slip jet (`slip`) is held closest to it, the case's
/// no-slip jet (`no_slip`, its boundary layer modelled below the mesh) within a wider band
/// (docs/validation.md).
void Studies::profile(std::size_t slip, std::size_t no_slip) {
  const std::string name = fmt::format("pressure profile at T/2, |x| < {:g} L", kProfileRange);
  const std::string ref = "exact steady planar jet (planar_jet_pressure_profile.csv)";
  const auto tol = [](double t) { return fmt::format("max |Δp| within {:g} p0", t); };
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
        fmt::format("The pressure along the plate over ½ ρ u0² against x/L at t0 + T/2 of the "
                    "long jet (H = 10 L, {}, h = L/{}), with free slip and with no slip, over "
                    "the exact steady planar jet.",
                    speed_text(plan_.runs[slip].u0), kSpacing),
        {}},
       "profile.py"});
  struct Jet {  // one of the two jets, and where its profile goes
    std::size_t run;
    const char* file;
    const char* wall;
    double tolerance;  // of p0
  };
  for (const Jet& series :
       {Jet{slip, "profile.csv", "free slip", kProfileTolerance},
        Jet{no_slip, "profile_no_slip.csv", "no slip", kNoSlipProfileTolerance}}) {
    const Run& r = plan_.runs[series.run];
    const std::string label = fmt::format("{}, {}", name, series.wall);
    std::string header =
        fmt::format("# gannet validate: the pressure along the plate at t0 + T/2, {}, {}\n",
                    speed_text(r.u0), series.wall);
    header += fmt::format("# x_range = {}\n# tolerance = {}\n", kProfileRange, series.tolerance);
    auto missing = [&](const std::string& why) {
      write(series.file, header + "x_over_L,p_over_p0\n");
      res_.checks.push_back(not_measured("profile", label, ref, why, tol(series.tolerance)));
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
      res_.checks.push_back(checked("profile", label, ref, value, tol(series.tolerance),
                                    d->value <= series.tolerance));
    } catch (const std::exception& e) {
      missing(e.what());
    }
  }
}

}  // namespace gannet::validation
