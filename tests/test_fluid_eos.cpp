// Tait's equation of state and its shock (fluid/eos.hpp), against their definitions and the
// acoustic limit.

#include <gtest/gtest.h>

#include <cmath>

#include "fluid/eos.hpp"

namespace gannet::fluid {
namespace {

Tait water() {
  FluidDef def;
  def.model = FluidModel::weakly_compressible;
  return Tait::of(def);  // rho0 1000 kg/m^3, c0 1483 m/s, gamma 7.15
}

TEST(Tait, DensityInvertsTheEquationOfState) {
  const Tait eos = water();
  EXPECT_DOUBLE_EQ(eos.density(0.0), 1000.0);
  for (double p : {-1e6, 1e5, 1.686e8, 6.26e8}) {
    const double rho = eos.density(p);
    EXPECT_NEAR(eos.B * (std::pow(rho / eos.rho0, eos.gamma) - 1.0), p, 1e-9 * (eos.B + p));
    EXPECT_NEAR(eos.log_density(p), std::log(rho / eos.rho0), 1e-14);
  }
}

TEST(Tait, CompressibilityIsTheDerivativeOfLogDensity) {
  const Tait eos = water();
  for (double p : {0.0, 1e7, 1.686e8, 6.26e8}) {
    const double dp = 1e3;
    const double numeric = (eos.log_density(p + dp) - eos.log_density(p - dp)) / (2.0 * dp);
    EXPECT_NEAR(eos.compressibility(p), numeric, 1e-6 * numeric);
  }
  EXPECT_NEAR(eos.sound_speed(0.0), 1483.0, 1e-9);
}

TEST(Tait, TheShockMeetsBothJumpConditions) {
  const Tait eos = water();
  for (double u0 : {100.0, 300.0}) {
    const Shock s = rankine_hugoniot(eos, u0);
    const double rho1 = eos.rho0 * (s.speed + u0) / s.speed;        // mass
    EXPECT_NEAR(eos.density(s.pressure), rho1, 1e-9 * rho1);        // Tait's p1(rho1)
    EXPECT_NEAR(s.pressure, eos.rho0 * (s.speed + u0) * u0, 1e-6);  // momentum
  }
  // The values of cases/piston.toml's comment and docs/validation.md.
  EXPECT_NEAR(rankine_hugoniot(eos, 100.0).pressure, 168.6e6, 0.05e6);
  EXPECT_NEAR(rankine_hugoniot(eos, 100.0).speed, 1586.3, 0.1);
  EXPECT_NEAR(rankine_hugoniot(eos, 300.0).pressure, 625.8e6, 0.05e6);
}

TEST(Tait, AWeakShockIsASoundWave) {
  const Tait eos = water();
  const Shock s = rankine_hugoniot(eos, 0.01);
  EXPECT_NEAR(s.speed, 1483.0, 0.05);
  EXPECT_NEAR(s.pressure, 1000.0 * 1483.0 * 0.01, 1e-4 * 1.483e4);
}

}  // namespace
}  // namespace gannet::fluid
