// A water column at rest on a clamped elastic plate: the coupled fluid (PFEM), elastic
// beam (ElasticBeam on IDA) and rigid side walls settle at the static deflection of a clamped-
// clamped plate under a uniform load. The plate carries the water's hydrostatic pressure at its
// foot, rho_w g H, and its own weight, rho_s g t (the beam has the fluid's gravity):
//   q = rho_w g H + rho_s g t = 19620 + 1324 = 20944 Pa,
//   D = E t^3 / (12 (1 - nu^2)) = 7.950e5 N m (plane strain),
//   w(L/2) = -q L^4 / (384 D) = -6.860e-5 m (Timoshenko, plates; clamped-clamped beam).
// Tolerance: 5%, for the coarse fluid (h = 0.05 m, 20 particles across) and the residual motion.
// The beam's mass-proportional Rayleigh damping settles the oscillation (about 150 Hz with the
// water's added mass) within the run.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "coupling/simulation.hpp"
#include "structure/elastic_beam.hpp"
#include "structure/fixed_target.hpp"

namespace gannet::coupling {
namespace {

constexpr double kRhoWater = 1000.0;  // kg/m^3
constexpr double kG = 9.81;           // m/s^2, downwards
constexpr double kDepth = 2.0;        // H, the water column's height, m
constexpr double kSpan = 1.0;         // L, m
constexpr double kThickness = 0.05;   // t, m
constexpr double kRhoPlate = 2700.0;  // kg/m^3, aluminium
constexpr double kE = 67.5e9;         // Pa
constexpr double kNu = 0.34;
constexpr double kH = 0.05;               // particle spacing, m
constexpr double kDt = 5.0e-4;            // s
constexpr double kEnd = 0.1;              // s
constexpr double kReference = -6.860e-5;  // m, the formula above

/// A fixed straight wall from a to b, m, with nodes at most h apart.
class SideWall final : public structure::FixedTarget {
 public:
  SideWall(std::string name, Vec2 a, Vec2 b, double h) : FixedTarget(std::move(name)) {
    const int n = std::max(1, static_cast<int>(std::ceil(norm(b - a) / h - 1e-9)));
    for (int k = 0; k <= n; ++k) {
      const double s = static_cast<double>(k) / n;
      wall_.x.push_back(a.x + s * (b.x - a.x)), wall_.y.push_back(a.y + s * (b.y - a.y));
      wall_.vx.push_back(0.0), wall_.vy.push_back(0.0);
    }
  }
  std::size_t recover_penetration(const std::vector<double>&, const std::vector<double>&,
                                  std::vector<double>&, std::vector<double>&,
                                  double) const override {
    return 0;  // the water rests against the sides; nothing crosses them
  }
};

TEST(HydrostaticBeam, MidSpanDeflectionSettlesAtTheClampedPlateValue) {
  // The formula's reference, recomputed from the data.
  const double d = kE * std::pow(kThickness, 3) / (12.0 * (1.0 - kNu * kNu));
  const double q = kRhoWater * kG * kDepth + kRhoPlate * kG * kThickness;
  ASSERT_NEAR(-q * std::pow(kSpan, 4) / (384.0 * d), kReference, 1e-3 * std::abs(kReference));

  fluid::FluidDef fd;
  fd.density = kRhoWater;
  fd.viscosity = 1e-3;
  fd.spacing = kH;
  fd.gravity = {0.0, -kG};
  fd.contact_distance = 0.6;  // particles sit h/2 from the walls
  fd.scaling_velocity = std::sqrt(kG * kDepth);
  fd.domain = {{-0.5, -0.5}, {1.5, 2.5}};
  const int columns = static_cast<int>(std::lround(kSpan / kH));
  const int rows = static_cast<int>(std::lround(kDepth / kH));
  fluid::Particles P;
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < columns; ++i) P.push_back((i + 0.5) * kH, (j + 0.5) * kH, 0.0, 0.0);

  structure::ElasticBeamDef bd;
  bd.name = "plate";
  bd.start = {0.0, -0.5 * kThickness};  // the upper face at y = 0, on the left of start -> end
  bd.end = {kSpan, -0.5 * kThickness};
  bd.thickness = kThickness;
  bd.density = kRhoPlate;
  bd.youngs_modulus = kE;
  bd.poisson_ratio = kNu;
  bd.plane_strain = true;
  bd.elements = 20;
  bd.start_condition = structure::BeamEnd::clamped;
  bd.end_condition = structure::BeamEnd::clamped;
  bd.rayleigh_alpha = 3000.0;  // 1/s: about critical for the first mode with the water on it
  bd.node_spacing = kH;
  bd.gravity = {0.0, -kG};
  bd.monitors = {{"mid", {0.5 * kSpan, -0.5 * kThickness}}};

  std::vector<std::unique_ptr<structure::Target>> targets;
  targets.push_back(
      std::make_unique<SideWall>("left", Vec2{0.0, kDepth + kH}, Vec2{0.0, 0.5 * kH}, kH));
  targets.push_back(std::make_unique<structure::ElasticBeam>(bd));
  targets.push_back(
      std::make_unique<SideWall>("right", Vec2{kSpan, 0.5 * kH}, Vec2{kSpan, kDepth + kH}, kH));
  const auto* plate = static_cast<const structure::ElasticBeam*>(targets[1].get());

  CouplingDef cd;
  cd.scheme = Scheme::iqn_ils;
  cd.dt = kDt;
  cd.end_time = kEnd;
  cd.max_retries = 2;
  cd.tolerance = 1e-5;
  cd.max_iterations = 30;
  Simulation sim(cd, fluid::FluidSolver(fd, std::move(P)), std::move(targets));
  const auto start = std::chrono::steady_clock::now();
  sim.initialize();
  std::vector<double> w;  // mid-span deflection at each step, m
  while (sim.is_ongoing()) {
    sim.advance();
    w.push_back(plate->monitor_displacement(0).y);
  }
  sim.finalize();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // Settled: the mean over the last 10% of the run, which moves less than 1% within it.
  const std::size_t tail = std::max<std::size_t>(1, w.size() / 10);
  double mean = 0.0, lo = w.back(), hi = w.back();
  for (std::size_t k = w.size() - tail; k < w.size(); ++k)
    mean += w[k], lo = std::min(lo, w[k]), hi = std::max(hi, w[k]);
  mean /= static_cast<double>(tail);
  std::printf(
      "hydrostatic beam: w(L/2) = %.4e m (reference %.4e m, ratio %.4f), last 10%% in "
      "[%.4e, %.4e] m, %zu steps in %.1f s\n",
      mean, kReference, mean / kReference, lo, hi, w.size(), seconds);
  EXPECT_LT(hi - lo, 0.01 * std::abs(kReference)) << "not settled";
  EXPECT_NEAR(mean, kReference, 0.05 * std::abs(kReference));
}

}  // namespace
}  // namespace gannet::coupling
