// The bird study of `gannet validate`: the hemispherical and the flat-ended bird on a rigid plate
// (cases/bird_plate_hemi.toml, bird_plate_flat.toml; studies.hpp).

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <map>

#include "validation/format.hpp"
#include "validation/metrics.hpp"
#include "validation/studies.hpp"

namespace gannet::validation {

void Studies::birds(std::size_t hemi, std::size_t flat) {
  std::string csv = fmt::format(
      "# gannet validate: the birds' centre pressure over P_s = ½ rho u0² against t u0/L, t from "
      "first contact\n# plateau_from = {}\n# plateau_to = {}\nshape,t_u0_over_L,p_over_Ps\n",
      kPlateauFrom, kPlateauTo);
  std::map<std::string, double> peaks;
  for (std::size_t i : {hemi, flat}) {
    const Run& r = plan_.runs[i];
    const std::string shape = r.def.bodies.front().shape == "bird_flat" ? "flat" : "hemispherical";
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

}  // namespace gannet::validation
