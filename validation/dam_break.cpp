// The dam-break study of `gannet validate`: the collapse of a water column (cases/dam_break.toml)
// against the experiment of Martin and Moyce 1952 (studies.hpp). Its pass/fail check is the
// fluid area, bookkeeping's; the front's lead is reported.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>
#include <string>

#include "validation/build.hpp"
#include "validation/format.hpp"
#include "validation/metrics.hpp"
#include "validation/studies.hpp"

namespace gannet::validation {

namespace {

constexpr const char* kColumnY = "column.y";  ///< the top of the wet left wall, m

}  // namespace

void Studies::dam_break(std::size_t index) {
  const Run& r = plan_.runs[index];
  const auto ref = parse_series(kDamReferenceText, "martin_moyce1952_dam_break.csv", false, "T");
  const auto series = [&](const char* name) -> const Series& {
    const auto it = ref.find(name);
    if (it == ref.end())
      throw std::logic_error(fmt::format("martin_moyce1952_dam_break.csv: no series '{}'", name));
    return it->second;
  };
  const Series& front = series("front");
  const Series& height = series("height");
  const cases::BodyDef& water = r.def.bodies.front();
  const double a = water.center.x + 0.5 * water.size.x;  // m: the column's width from the wall
  const double g = norm(r.def.fluid.gravity);            // m/s^2
  std::string csv = fmt::format(
      "# gannet validate: the dam break against Martin and Moyce 1952; front: Z = x/a against "
      "T = t sqrt(2 g/a); height: H = y/(2a) against T = t sqrt(g/a)\n# a_m = {}\n# g_m_s2 = {}\n"
      "series,T,value\n",
      a, g);
  for (const auto& [name, s] : ref)
    for (std::size_t k = 0; k < s.t.size(); ++k)
      csv += fmt::format("mm_{},{},{}\n", name, s.t[k], s.value[k]);
  res_.plots.push_back(
      {{"dam_break",
        "dam_break.png",
        {"dam_break.csv"},
        "The collapse of a water column a wide and 2a high: the surge front on the floor, Z = x/a "
        "against T = t √(2g/a), and the residual column at the wall, H = y/(2a) against "
        "T = t √(g/a), gannet over Martin and Moyce (1952).",
        {}},
       "dam_break.py"});
  const std::string front_name = "surge front: mean Z(gannet) − Z(experiment)";
  const std::string front_ref = fmt::format(
      "Martin and Moyce 1952, {} samples (a PFEM peer leads by about 0.27)", front.t.size());
  const std::string height_name = "residual column: mean H(gannet) − H(experiment)";
  const std::string height_ref = fmt::format("Martin and Moyce 1952, {} samples", height.t.size());
  if (!usable(r)) {
    write("dam_break.csv", csv);
    res_.checks.push_back(
        reported("dam_break", front_name, front_ref, "not measured: " + r.problem));
    res_.checks.push_back(
        reported("dam_break", height_name, height_ref, "not measured: " + r.problem));
    return;
  }
  try {
    const Table& h = *r.history;
    const auto& t = h.column("t");
    const auto& x = h.column(kDamFrontX);
    std::vector<double> tz(t.size()), z(t.size()), th(t.size()), hh;
    for (std::size_t k = 0; k < t.size(); ++k) {
      tz[k] = t[k] * std::sqrt(2.0 * g / a), z[k] = x[k] / a, th[k] = t[k] * std::sqrt(g / a);
      csv += fmt::format("gannet_front,{},{}\n", tz[k], z[k]);
    }
    if (h.has(kColumnY)) {
      const auto& y = h.column(kColumnY);
      for (std::size_t k = 0; k < t.size(); ++k) {
        hh.push_back(y[k] / (2.0 * a));
        csv += fmt::format("gannet_height,{},{}\n", th[k], hh.back());
      }
    }
    write("dam_break.csv", csv);
    // The front until it reaches the right wall, where it stops (the experiment's floor ran
    // on): the first time it comes within a spacing of its farthest.
    double z_max = 0.0;
    for (double v : z) z_max = std::max(z_max, v);
    std::size_t wall = 0;
    while (wall + 1 < z.size() && z[wall] < z_max - r.spacing() / a) ++wall;
    // The signed lead, over the experiment's samples inside the run, up to `until`.
    const auto lead = [](const std::vector<double>& tt, const std::vector<double>& v,
                         const Series& s, double until) -> std::string {
      double sum = 0.0, lo = 0.0, hi = 0.0;
      std::size_t n = 0;
      for (std::size_t k = 0; k < s.t.size(); ++k) {
        if (tt.empty() || s.t[k] < tt.front() || s.t[k] > std::min(tt.back(), until)) continue;
        const double d = interpolate(tt, v, s.t[k]) - s.value[k];
        lo = n ? std::min(lo, d) : d, hi = n ? std::max(hi, d) : d;
        sum += d, ++n;
      }
      if (n == 0) return "no experimental sample inside the run";
      return fmt::format("{:+.3f} ({} samples, from {:+.3f} to {:+.3f})",
                         sum / static_cast<double>(n), n, lo, hi);
    };
    res_.checks.push_back(
        reported("dam_break", front_name, front_ref,
                 fmt::format("{}, until it meets the right wall at T = {:.3g} (t = {:.3g} s)",
                             lead(tz, z, front, tz[wall]), tz[wall], t[wall])));
    res_.checks.push_back(
        reported("dam_break", height_name, height_ref,
                 hh.empty() ? std::string("no column probe in the case")
                            : lead(th, hh, height, std::numeric_limits<double>::infinity())));
  } catch (const std::exception& e) {
    write("dam_break.csv", csv);
    res_.checks.push_back(
        reported("dam_break", front_name, front_ref, "not measured: " + std::string(e.what())));
  }
}

}  // namespace gannet::validation
