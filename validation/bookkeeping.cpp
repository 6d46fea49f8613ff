// The bookkeeping of `gannet validate`, on every run of the plan: it completes, its area holds,
// its momentum balances (studies.hpp).

#include <fmt/format.h>

#include <cmath>
#include <exception>
#include <limits>

#include "validation/format.hpp"
#include "validation/metrics.hpp"
#include "validation/studies.hpp"

namespace gannet::validation {

namespace fs = std::filesystem;

namespace {

constexpr const char* kPlateName = "plate";  ///< the rigid plate whose force makes the impulse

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
    const double drift = max_relative_drift(area, held);
    const double left = 1.0 - held.back() / area[0];  // the fluid that left the domain box
    res_.checks.push_back(checked(
        "bookkeeping", fmt::format("area drift, {}", r.name),
        fmt::format("initial area {:.6g} mm²", area[0] * 1e6),
        signed_percent(drift) + " (largest)" +
            (left > 1e-9 ? fmt::format("; {:.2f}% of the fluid left the domain box", 100 * left)
                         : ""),
        fmt::format("within {:g}%", 100 * kAreaTolerance), std::abs(drift) <= kAreaTolerance));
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

/// The plate's impulse along the body's motion against its momentum rho A(0) u0, and the
/// balance with what the fluid still carries at the end (fragments.csv, last frame).
void Studies::momentum(const Run& r) {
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
    const double left = h.column("momentum_x").back() * r.direction.x +
                        h.column("momentum_y").back() * r.direction.y;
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

}  // namespace gannet::validation
