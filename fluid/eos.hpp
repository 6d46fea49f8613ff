#pragma once
// The equation of state of the weakly compressible fluid (FluidDef::model): Tait's for water,
// p = B ((rho / rho0)^gamma - 1), B = rho0 c0^2 / gamma. The continuity equation then reads
// (1/rho) D rho/Dt + div u = 0, with (1/rho) d rho/dp = 1 / (gamma (B + p)).

#include <algorithm>
#include <cmath>

#include "fluid/fluid_def.hpp"

namespace gannet::fluid {

struct Tait {
  double rho0 = 1000.0;  ///< density at p = 0, kg/m^3
  double gamma = 7.15;   ///< exponent
  double B = 0.0;        ///< rho0 c0^2 / gamma, Pa

  static Tait of(const FluidDef& def) {
    return {def.density, def.tait_exponent,
            def.density * def.sound_speed * def.sound_speed / def.tait_exponent};
  }
  /// 1 + p/B, kept above 1e-3: water cavitates long before p = -B.
  double ratio(double p) const { return std::max(1.0 + p / B, 1e-3); }
  /// ln(rho / rho0) at p (Pa).
  double log_density(double p) const { return std::log(ratio(p)) / gamma; }
  /// rho at p (Pa), kg/m^3.
  double density(double p) const { return rho0 * std::pow(ratio(p), 1.0 / gamma); }
  /// (1/rho) d rho/dp at p, 1/Pa.
  double compressibility(double p) const { return 1.0 / (gamma * B * ratio(p)); }
  /// The sound speed at p, m/s: sqrt(dp/drho).
  double sound_speed(double p) const { return std::sqrt(1.0 / (density(p) * compressibility(p))); }
};

/// The shock of water at rest ahead (p = 0, rho0) that brings it from u0 (m/s, > 0, towards a
/// rigid wall) to rest: the Rankine-Hugoniot conditions rho0 (U + u0) = rho1 U and
/// p1 = rho0 (U + u0) u0 with Tait's p1(rho1). U is the shock's speed from the wall, m/s.
struct Shock {
  double speed = 0.0;     ///< U, m/s
  double pressure = 0.0;  ///< p1, Pa
};
inline Shock rankine_hugoniot(const Tait& eos, double u0) {
  // f(U) = momentum's p1 - Tait's p1, decreasing in U: bisection on [u0 / 1e3, 1e3 c0].
  const auto f = [&](double U) {
    return eos.rho0 * (U + u0) * u0 - eos.B * (std::pow((U + u0) / U, eos.gamma) - 1.0);
  };
  double lo = 1e-3 * u0, hi = 1e3 * std::sqrt(eos.gamma * eos.B / eos.rho0);
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) < 0.0 ? lo : hi) = mid;
  }
  const double U = 0.5 * (lo + hi);
  return {U, eos.rho0 * (U + u0) * u0};
}

}  // namespace gannet::fluid
