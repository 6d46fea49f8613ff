// The piston study of `gannet validate`: the 1D shock of the weakly compressible fluid
// (cases/piston.toml) at each speed, against the Rankine-Hugoniot solution for Tait's water
// (fluid/eos.hpp): the pressure behind the shock and the shock's position up the column.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <string>
#include <vector>

#include "fluid/eos.hpp"
#include "postproc/profile.hpp"
#include "validation/format.hpp"
#include "validation/metrics.hpp"
#include "validation/studies.hpp"

namespace gannet::validation {

namespace {

/// The shock's height above the floor in a wall profile (s, y, p): the first point, going up
/// from the floor, where p falls below half of p1, interpolated linearly; nan when none does.
double shock_height(const Table& profile, double p1) {
  const auto& y = profile.column("y");
  const auto& p = profile.column("p");
  for (std::size_t k = 1; k < y.size(); ++k)
    if (p[k - 1] >= 0.5 * p1 && p[k] < 0.5 * p1)
      return y[k - 1] + (0.5 * p1 - p[k - 1]) / (p[k] - p[k - 1]) * (y[k] - y[k - 1]);
  return std::nan("");
}

}  // namespace

void Studies::piston(const std::vector<std::size_t>& runs) {
  std::string csv =
      "# gannet validate: the piston's wall pressure against the height, at each probe time, "
      "and the Rankine-Hugoniot step\nspeed,t,kind,y_over_H,p_over_p1\n";
  for (const std::size_t index : runs) {
    const Run& r = plan_.runs[index];
    const fluid::Tait eos = fluid::Tait::of(r.def.fluid);
    const fluid::Shock shock = fluid::rankine_hugoniot(eos, r.u0);
    const double H = r.extent;  // the column's length, m
    const std::string speed = fmt::format("{:g} m/s", r.u0);
    const std::string p_name = fmt::format("pressure behind the shock, {}", speed);
    const std::string p_ref =
        fmt::format("Rankine-Hugoniot, Tait (c0 = {:g} m/s, gamma = {:g}): p1 = {:.1f} MPa",
                    r.def.fluid.sound_speed, r.def.fluid.tait_exponent, shock.pressure / 1e6);
    const std::string x_name = fmt::format("shock position up the column, {}", speed);
    const std::string x_ref = fmt::format("U (t − t0), U = {:.0f} m/s", shock.speed);
    const std::string p_tol = fmt::format("within {:g}%", 100 * kShockTolerance);
    const std::string x_tol =
        fmt::format("within {:g}% of H = {:g} mm", 100 * kShockTolerance, 1e3 * H);
    if (!usable(r)) {
      res_.checks.push_back(not_measured("piston", p_name, p_ref, r.problem, p_tol));
      res_.checks.push_back(not_measured("piston", x_name, x_ref, r.problem, x_tol));
      continue;
    }
    try {
      const Table& h = *r.history;
      const auto& t = h.column("t");
      // Behind the shock, at the floor: from a fifth of the run (the first contact's
      // transient) to the end, or to 0.8 H/(U + u0), before the shock meets the column's top
      // (a free surface, which comes down at u0).
      const double end = std::min(t.back(), *r.t0 + 0.8 * H / (shock.speed + r.u0));
      const double from = *r.t0 + 0.2 * (end - *r.t0);
      const double p = time_mean(t, h.column(r.center), from, end);
      res_.checks.push_back(
          checked("piston", p_name, p_ref,
                  fmt::format("{} (mean at the floor over t = {:.3g} to {:.3g} us)",
                              ratio_text(p / shock.pressure), 1e6 * from, 1e6 * end),
                  p_tol, std::abs(p / shock.pressure - 1.0) <= kShockTolerance));
      double worst = 0.0;
      std::string at;
      std::vector<double> times;
      for (const auto& probe : r.def.probes)
        if (probe.name == kWallProbe) times = probe.times;
      for (const double time : times) {
        if (time > end) continue;
        const Table profile =
            read_table(r.dir / "profiles" / postproc::profile_file_name(kWallProbe, time));
        const double y = shock_height(profile, shock.pressure);
        const double exact = shock.speed * (time - *r.t0);
        const double error = std::isfinite(y) ? (y - exact) / H : std::nan("");
        if (!(std::abs(error) <= std::abs(worst)))
          worst = error, at = fmt::format("{:g} us", 1e6 * time);
        const auto& yy = profile.column("y");
        const auto& pp = profile.column("p");
        for (std::size_t k = 0; k < yy.size(); ++k)
          csv += fmt::format("{},{},gannet,{},{}\n", r.u0, time, yy[k] / H, pp[k] / shock.pressure);
        csv += fmt::format("{},{},exact,{},1\n{},{},exact,{},0\n", r.u0, time, exact / H, r.u0,
                           time, exact / H);
      }
      res_.checks.push_back(
          checked("piston", x_name, x_ref,
                  fmt::format("{:+.2f}% of H, the largest, at {}", 100 * worst, at), x_tol,
                  std::abs(worst) <= kShockTolerance));
    } catch (const std::exception& e) {
      res_.checks.push_back(not_measured("piston", x_name, x_ref, e.what(), x_tol));
    }
  }
  write("piston.csv", csv);
  res_.plots.push_back(
      {{"piston",
        "piston.png",
        {"piston.csv"},
        "The 1D piston of the weakly compressible fluid: the pressure up the side wall over the "
        "Rankine-Hugoniot pressure p1, against the height over the column's length H, at each "
        "probe time, with the exact shock at U t (dashed).",
        {}},
       "piston.py"});
}

}  // namespace gannet::validation
