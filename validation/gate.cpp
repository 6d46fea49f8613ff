// The gate study of `gannet validate`: the dam break through an elastic gate
// (cases/gate_dam_break.toml) against the experiment of Antoci, Gallati and Sibilla 2007
// (studies.hpp).

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>

#include "structure/elastic_beam.hpp"
#include "validation/build.hpp"
#include "validation/format.hpp"
#include "validation/metrics.hpp"
#include "validation/studies.hpp"

namespace gannet::validation {

/// The dam break through the elastic gate (Antoci et al. 2007): the gate tip's displacement
/// against the experiment's, and the authors' SPH shown alongside.
void Studies::gate(std::size_t index) {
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
      "# peak_x_tolerance = {}\n# peak_y_tolerance = {}\n# peak_from_s = {}\n# peak_to_s = {}\n"
      "# late_from_s = {}\n# late_to_s = {}\nseries,t_s,disp_mm\n",
      1e3 * ex.value, ex.t, 1e3 * ey.value, kGatePeakXTolerance, kGatePeakYTolerance, kGatePeakFrom,
      kGatePeakTo, kGateLateFrom, kGateLateTo);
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
  const std::string t_ref = fmt::format(
      "the experiment's flat maximum (its largest sample at {:.3f} s; SPH {:.3f} s)", ex.t, sx.t);
  const std::string t_tol = fmt::format("in [{:g}, {:g}] s", kGatePeakFrom, kGatePeakTo);
  const std::string late_name =
      fmt::format("late phase, t in [{:g}, {:g}] s: mean |Δ| of the horizontal curve",
                  kGateLateFrom, kGateLateTo);
  const std::string late_ref = "experiment, at its sample times";
  const std::string model_name = "the gate's material model";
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
    res_.checks.push_back(reported("gate", late_name, late_ref, "not measured: " + why));
    res_.checks.push_back(reported("gate", it_name, it_ref, "not measured: " + why));
  };
  if (!usable(r)) return fail_all(r.problem);
  try {
    const Table& h = *r.history;
    const auto& t = h.column("t");
    const std::vector<double> ux = offset_from_first(h.column(kGateTipX));
    const std::vector<double> uy = offset_from_first(h.column(kGateTipY));
    for (std::size_t k = 0; k < t.size(); ++k)
      csv += fmt::format("gannet_x,{},{}\ngannet_y,{},{}\n", t[k], 1e3 * ux[k], t[k], 1e3 * uy[k]);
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
    res_.checks.push_back(
        checked("gate", t_name, t_ref,
                fmt::format("{:.3f} s ({:+.3f} s from the largest sample)", gx.t, gx.t - ex.t),
                t_tol, gx.t >= kGatePeakFrom && gx.t <= kGatePeakTo));
    const auto rms = rms_at_samples(t, ux, exp_x.t, exp_x.value);
    res_.checks.push_back(
        reported("gate", rms_name, rms_ref,
                 rms ? fmt::format("{:.1f} mm ({:.0f}% of the experiment's peak; {} samples)",
                                   1e3 * rms->value, 100 * rms->value / ex.value, rms->samples)
                     : std::string("no experimental sample inside the run")));
    // The late phase: the mean of |gannet - experiment| at the experiment's samples there.
    const auto late = mean_abs_at_samples(t, ux, exp_x.t, exp_x.value, kGateLateFrom, kGateLateTo);
    double exp_lo = std::numeric_limits<double>::infinity(), exp_hi = -exp_lo;
    for (std::size_t k = 0; k < exp_x.t.size(); ++k)
      if (exp_x.t[k] >= kGateLateFrom && exp_x.t[k] <= kGateLateTo)
        exp_lo = std::min(exp_lo, exp_x.value[k]), exp_hi = std::max(exp_hi, exp_x.value[k]);
    res_.checks.push_back(
        reported("gate", late_name, late_ref,
                 late ? fmt::format("{:.1f} mm ({} samples; the experiment at {:.1f} to {:.1f} mm)",
                                    1e3 * late->value, late->samples, 1e3 * exp_lo, 1e3 * exp_hi)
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
    for (const auto& target : r.def.targets)
      if (target.type == "elastic_beam") {
        const auto& b = target.as<structure::ElasticBeamDef>();
        res_.checks.push_back(reported(
            "gate", model_name, "a modelling choice (the sources give E = 10 or 12 MPa)",
            fmt::format("{}: E = {:g} MPa, ν = {:g}, {}, ρ = {:g} kg/m³, {} elements", target.name,
                        1e-6 * b.youngs_modulus, b.poisson_ratio,
                        b.plane_strain ? "plane strain, E/(1 − ν²)" : "plane stress (a beam), E",
                        b.density, b.elements)));
      }
  } catch (const std::exception& e) {
    res_.checks.erase(std::remove_if(res_.checks.begin(), res_.checks.end(),
                                     [](const Check& c) { return c.study == "gate"; }),
                      res_.checks.end());
    fail_all(e.what());
  }
}

}  // namespace gannet::validation
