// ElasticBeam: co-rotational beam elements integrated with IDA, against beam theory.
// The beam is aluminium, L = 1 m, thickness 0.02 m, 20 elements, wall nodes every 5 mm. Loads
// go through set_loads on the wall nodes (a tip load is spread over the end face's nodes) or
// through gravity. Each test states its reference and its tolerance.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "common/error.hpp"
#include "structure/elastic_beam.hpp"
#include "structure/elastic_beam_element.hpp"
#include "structure/ida_integrator.hpp"

using gannet::NumericalError;
using gannet::Vec2;
using gannet::structure::BeamEnd;
using gannet::structure::BeamFace;
using gannet::structure::ElasticBeam;
using gannet::structure::ElasticBeamDef;
using gannet::structure::IdaIntegrator;
using gannet::structure::IdaSettings;

namespace {

constexpr double kLength = 1.0;      // m
constexpr double kThickness = 0.02;  // m
constexpr double kE = 70e9;          // Pa
constexpr double kNu = 0.33;
constexpr double kRho = 2700.0;                                     // kg/m^3
constexpr double kI = kThickness * kThickness * kThickness / 12.0;  // m^4/m
constexpr double kEI = kE * kI;                                     // N m
constexpr double kRhoA = kRho * kThickness;                         // kg/m^2
// The cantilever's first angular frequency, 1.875104^2 sqrt(E I / (rho A L^4)), rad/s.
const double kOmega1 = std::pow(1.875104, 2) * std::sqrt(kEI / (kRhoA * std::pow(kLength, 4)));

ElasticBeamDef cantilever() {
  ElasticBeamDef def;
  def.name = "beam";
  def.start = {0.0, 0.0};
  def.end = {kLength, 0.0};
  def.thickness = kThickness;
  def.density = kRho;
  def.youngs_modulus = kE;
  def.poisson_ratio = kNu;
  def.elements = 20;
  def.start_condition = BeamEnd::clamped;
  def.end_condition = BeamEnd::free;
  def.node_spacing = 0.005;
  def.monitors = {{"tip", {kLength, 0.0}}, {"mid", {0.5 * kLength, 0.0}}};
  return def;
}

// A force spread evenly over the wall nodes of one face, N/m in total.
void load_face(ElasticBeam& beam, BeamFace face, Vec2 total) {
  const std::size_t n = beam.wall().x.size();
  std::vector<double> fx(n, 0.0), fy(n, 0.0);
  const std::vector<std::size_t> nodes = beam.wall_nodes_on(face);
  for (std::size_t k : nodes) {
    fx[k] += total.x / static_cast<double>(nodes.size());
    fy[k] += total.y / static_cast<double>(nodes.size());
  }
  beam.set_loads(fx, fy);
}

void unload(ElasticBeam& beam) {
  const std::size_t n = beam.wall().x.size();
  beam.set_loads(std::vector<double>(n, 0.0), std::vector<double>(n, 0.0));
}

// Puts the beam at rest in (nearly) its first mode, tip deflection about `tip` (m): static
// solves under a tip load, then twice under loads M u (the lumped masses rho A times tributary
// length, on the upper-face wall nodes above the FE nodes). Each such inverse-iteration step cuts
// mode k's share by (f1/fk)^2, so the release excites almost nothing but mode 1, and IDA need not
// resolve the beam's stiffest modes (about 3e5 rad/s).
void start_in_first_mode(ElasticBeam& beam, double tip) {
  load_face(beam, BeamFace::end, {0.0, -3.0 * kEI * tip / std::pow(kLength, 3)});
  beam.solve_static();
  const std::vector<std::size_t> upper = beam.wall_nodes_on(BeamFace::upper);
  const std::size_t per_element = (upper.size() - 1) / (beam.node_count() - 1);
  EXPECT_EQ((upper.size() - 1) % (beam.node_count() - 1), 0u)
      << "wall nodes must sit above the FE nodes";
  const double le = kLength / static_cast<double>(beam.node_count() - 1);
  for (int step = 0; step < 2; ++step) {
    const std::size_t n = beam.wall().x.size();
    const std::size_t last = beam.node_count() - 1;
    const double scale =
        tip / std::abs(beam.node_displacement(last).y);  // back to the wanted amplitude
    std::vector<double> fx(n, 0.0), fy(n, 0.0);
    for (std::size_t i = 1; i <= last; ++i) {
      const double mass = kRhoA * le * (i == last ? 0.5 : 1.0);  // kg/m
      const Vec2 u = beam.node_displacement(i);
      // omega1^2 M u: in mode 1, K^-1 (omega1^2 M u) = u.
      fx[upper[per_element * i]] = kOmega1 * kOmega1 * mass * scale * u.x;
      fy[upper[per_element * i]] = kOmega1 * kOmega1 * mass * scale * u.y;
    }
    beam.set_loads(fx, fy);
    beam.solve_static();
  }
  unload(beam);
}

double relative_error(double value, double reference) {
  return std::abs(value - reference) / std::abs(reference);
}

// Upward and downward zero crossings of a sampled signal, linearly interpolated, s.
std::vector<double> zero_crossings(const std::vector<double>& t, const std::vector<double>& v) {
  std::vector<double> out;
  for (std::size_t i = 1; i < v.size(); ++i)
    if ((v[i - 1] < 0.0) != (v[i] < 0.0))
      out.push_back(t[i - 1] + (t[i] - t[i - 1]) * v[i - 1] / (v[i - 1] - v[i]));
  return out;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// IdaIntegrator on its own

TEST(IdaIntegrator, IntegratesExponentialDecay) {
  // y' + 2 y = 0, y(0) = 1: y(1) = exp(-2). rtol 1e-9, atol 1e-12: within 1e-7 relative.
  for (bool analytic : {true, false}) {
    IdaSettings settings;
    settings.relative_tolerance = 1e-9;
    settings.absolute_tolerances = {1e-12};
    IdaIntegrator::Jacobian jacobian;
    if (analytic)
      jacobian = [](double, double cj, const double*, const double*, double* j) {
        return j[0] = 2.0 + cj, 0;
      };
    IdaIntegrator ida(1,
                      [](double, const double* y, const double* yp, double* r) {
                        return r[0] = yp[0] + 2.0 * y[0], 0;
                      },
                      jacobian, settings, 0.0, {1.0}, {-2.0});
    for (int k = 1; k <= 10; ++k) ida.advance_to(0.1 * k);
    EXPECT_NEAR(ida.time(), 1.0, 1e-15);
    EXPECT_LT(relative_error(ida.y()[0], std::exp(-2.0)), 1e-7)
        << "analytic Jacobian: " << analytic;
    EXPECT_LT(relative_error(ida.yp()[0], -2.0 * std::exp(-2.0)), 1e-6);
    const auto stats = ida.stats();
    EXPECT_GT(stats.steps, 10);
    EXPECT_GT(stats.residual_evaluations, stats.steps);
    EXPECT_GE(stats.jacobian_evaluations, 1);
    EXPECT_EQ(stats.jacobian_residual_evaluations > 0, !analytic);
    // Counters survive a restart.
    ida.reinit(1.0, ida.y(), ida.yp());
    ida.advance_to(1.5);
    EXPECT_GT(ida.stats().steps, stats.steps);
    EXPECT_EQ(ida.stats().reinitialisations, 1);
  }
}

TEST(IdaIntegrator, FailureIsANumericalErrorNamingTheCall) {
  IdaSettings settings;
  settings.absolute_tolerances = {1e-10};
  // A residual that fails for good once y drops below 0.5.
  IdaIntegrator ida(1,
                    [](double, const double* y, const double* yp, double* r) {
                      return r[0] = yp[0] + y[0], y[0] < 0.5 ? -1 : 0;
                    },
                    {}, settings, 0.0, {1.0}, {-1.0});
  try {
    ida.advance_to(2.0);
    FAIL() << "expected a NumericalError";
  } catch (const NumericalError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("IDASolve failed with flag"), std::string::npos) << what;
    EXPECT_NE(what.find("IDA_RES_FAIL"), std::string::npos) << what;
    EXPECT_NE(what.find("at t = "), std::string::npos) << what;
  }
  // A residual that throws: the exception's text is in the message, nothing escapes into C.
  IdaIntegrator throwing(1,
                         [](double, const double*, const double*, double*) -> int {
                           throw std::runtime_error("boom");
                         },
                         {}, settings, 0.0, {1.0}, {-1.0});
  try {
    throwing.advance_to(1.0);
    FAIL() << "expected a NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("boom"), std::string::npos) << e.what();
  }
  settings.absolute_tolerances = {};
  EXPECT_THROW(IdaIntegrator(1, [](double, const double*, const double*, double*) { return 0; }, {},
                             settings, 0.0, {1.0}, {0.0}),
               std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// The co-rotational element on its own

TEST(BeamElement, ForcesTangentAndPointMapAreExactDerivatives) {
  // In a rotated, stretched, bent state: f = dU/dq, K = df/dq and dp/dq against central
  // differences (step 1e-7), to 1e-7 relative. f = dU/dq is what conserves energy; K is what
  // makes Newton and IDA converge; dp/dq is what moves the wall and maps its loads.
  namespace be = gannet::structure::beam_element;
  const be::Reference r{{0.2, 0.1}, {std::cos(0.3), std::sin(0.3)}, 0.05};
  const be::Section section{1.4e9, 4.7e4};
  const double q0[6] = {0.01, -0.02, 0.4, 0.015, -0.035, 0.7};
  auto current = [&](const double* q) {
    const Vec2 x2 = r.start + r.length * r.direction;
    return be::Current{r.start + Vec2{q[0], q[1]}, x2 + Vec2{q[3], q[4]},
                       Vec2{q[3] - q[0], q[4] - q[1]}, q[2], q[5]};
  };
  be::Vector6 f;
  be::Matrix6 k;
  const be::Current c0 = current(q0);
  const be::Frame fr0 = be::frame_of(r, c0);
  be::internal_force(r, fr0, section, f, &k);
  const be::PointMap m0 = be::map_point(c0, fr0, 0.37, 0.01);
  double kmax = 0.0, fmax = 0.0;
  for (int i = 0; i < 36; ++i) kmax = std::max(kmax, std::abs(k[i]));
  for (int i = 0; i < 6; ++i) fmax = std::max(fmax, std::abs(f[i]));
  const double h = 1e-7;
  for (int j = 0; j < 6; ++j) {
    double qp[6], qm[6];
    std::copy(q0, q0 + 6, qp), std::copy(q0, q0 + 6, qm);
    qp[j] += h, qm[j] -= h;
    const be::Current cp = current(qp), cm = current(qm);
    const be::Frame frp = be::frame_of(r, cp), frm = be::frame_of(r, cm);
    be::Vector6 fp, fm;
    const double ep = be::internal_force(r, frp, section, fp, nullptr);
    const double em = be::internal_force(r, frm, section, fm, nullptr);
    EXPECT_NEAR((ep - em) / (2.0 * h), f[j], 1e-7 * fmax) << "dof " << j;
    for (int i = 0; i < 6; ++i)
      EXPECT_NEAR((fp[i] - fm[i]) / (2.0 * h), k[6 * i + j], 1e-7 * kmax) << i << ", " << j;
    const Vec2 dp = (1.0 / (2.0 * h)) * (be::map_point(cp, frp, 0.37, 0.01).position -
                                         be::map_point(cm, frm, 0.37, 0.01).position);
    EXPECT_NEAR(dp.x, m0.dp_dq[j].x, 1e-7) << "dof " << j;
    EXPECT_NEAR(dp.y, m0.dp_dq[j].y, 1e-7) << "dof " << j;
  }
}

// ---------------------------------------------------------------------------------------------
// 1. Statics: cantilever tip load, small

TEST(ElasticBeam, CantileverTipDeflection) {
  // Reference: w = P L^3 / (3 E I), with E or E/(1 - nu^2) (plane strain). Load w/L = 1e-4, so the
  // beam stays linear; tolerance 1%.
  for (bool plane_strain : {false, true}) {
    ElasticBeamDef def = cantilever();
    def.plane_strain = plane_strain;
    ElasticBeam beam(def);
    const double modulus = plane_strain ? kE / (1.0 - kNu * kNu) : kE;
    EXPECT_NEAR(beam.bending_stiffness(), modulus * kI, 1e-9 * modulus * kI);
    const double p = 3.0 * modulus * kI * 1e-4 / (kLength * kLength * kLength);  // N/m
    load_face(beam, BeamFace::end, {0.0, -p});
    beam.solve_static();
    const double reference = -p * kLength * kLength * kLength / (3.0 * modulus * kI);
    const double tip = beam.monitor_displacement(0).y;
    std::printf(
        "[ measured ] cantilever tip (plane_strain %d): %.6e m, reference %.6e m, error %.2e\n",
        plane_strain, tip, reference, relative_error(tip, reference));
    EXPECT_LT(relative_error(tip, reference), 0.01);
    // The same load with E instead of E/(1 - nu^2) would be off by nu^2 = 11%: the flag is used.
    if (plane_strain) {
      EXPECT_GT(relative_error(tip, -p / (3.0 * kEI)), 0.05);
    }
    // Report: the fluid force is the applied load.
    const auto r = beam.report();
    ASSERT_EQ(r.size(), 11u);
    EXPECT_EQ(r[0].key, "fx");
    EXPECT_EQ(r[1].key, "fy");
    EXPECT_NEAR(r[1].value, -p, 1e-12 * p);
    EXPECT_EQ(r[2].key, "tip.ux");
    EXPECT_EQ(r[3].key, "tip.uy");
    EXPECT_EQ(r[3].value, tip);
    EXPECT_EQ(r[4].key, "mid.ux");
    EXPECT_EQ(r[5].key, "mid.uy");
    EXPECT_EQ(r[6].key, "kinetic_energy");
    EXPECT_EQ(r[7].key, "strain_energy");
    EXPECT_EQ(r[8].key, "ida_steps");
    EXPECT_EQ(r[9].key, "ida_error_test_failures");
    EXPECT_EQ(r[10].key, "ida_newton_failures");
    // Clapeyron: strain energy = half the work of the load, P |w| / 2, to 1%.
    EXPECT_LT(relative_error(r[7].value, 0.5 * p * std::abs(tip)), 0.01);
  }
}

// ---------------------------------------------------------------------------------------------
// 2. Dynamics: the cantilever's first frequency

TEST(ElasticBeam, CantileverFirstFrequency) {
  // Reference: f1 = 1.875104^2 sqrt(E I / (rho A L^4)) / (2 pi); tolerance 1%. Released at rest
  // from (nearly) mode 1, measured from 16 zero crossings (8 periods) of the tip; IDA at its
  // default tolerances (rtol 1e-6, atol 1e-9 m).
  const double f1 = kOmega1 / (2.0 * std::numbers::pi);
  ElasticBeamDef def = cantilever();
  ElasticBeam beam(def);
  start_in_first_mode(beam, 1e-3);  // tip 1 mm
  const auto start = std::chrono::steady_clock::now();
  const double dt = 1.0 / (f1 * 50.0);  // 50 samples a period
  std::vector<double> t{beam.time()}, w{beam.monitor_displacement(0).y};
  for (int k = 0; k < 425; ++k) {
    beam.advance(dt);
    t.push_back(beam.time());
    w.push_back(beam.monitor_displacement(0).y);
  }
  const std::vector<double> crossings = zero_crossings(t, w);
  ASSERT_GE(crossings.size(), 17u);
  const double period = 2.0 * (crossings[16] - crossings[0]) / 16.0;
  std::printf("[ measured ] f1 = %.5f Hz, reference %.5f Hz, error %.2e; %.3f s, %ld IDA steps\n",
              1.0 / period, f1, relative_error(1.0 / period, f1), seconds_since(start),
              beam.ida_stats().steps);
  EXPECT_LT(relative_error(1.0 / period, f1), 0.01);
}

// ---------------------------------------------------------------------------------------------
// 3. Large deflection

TEST(ElasticBeam, LargeDeflectionTipLoad) {
  // Reference (the elastica, Mattiasson 1981): P L^2 / (E I) = 2 gives a horizontal shortening
  // u/L = 0.16064 and a deflection w/L = 0.49346; tolerance 1%. A vertical dead load on the end
  // face's wall nodes.
  ElasticBeam beam(cantilever());
  load_face(beam, BeamFace::end, {0.0, -2.0 * kEI / (kLength * kLength)});
  const auto start = std::chrono::steady_clock::now();
  const int iterations = beam.solve_static();
  const Vec2 tip = beam.monitor_displacement(0);
  std::printf(
      "[ measured ] u/L = %.5f (0.16064), w/L = %.5f (0.49346); %d Newton iterations, %.3f s\n",
      -tip.x / kLength, -tip.y / kLength, iterations, seconds_since(start));
  EXPECT_LT(relative_error(-tip.x / kLength, 0.16064), 0.01);
  EXPECT_LT(relative_error(-tip.y / kLength, 0.49346), 0.01);
}

// ---------------------------------------------------------------------------------------------
// 4. Energy

TEST(ElasticBeam, UndampedVibrationKeepsItsEnergy) {
  // Reference: kinetic + strain energy is constant without damping; over 10 periods it stays
  // within 1% of its initial value. IDA at rtol 1e-5, atol 1e-8 m (BDF order <= 2). A large
  // amplitude (tip 0.1 L) so that the co-rotational nonlinearity is exercised.
  const double f1 = kOmega1 / (2.0 * std::numbers::pi);
  ElasticBeamDef def = cantilever();
  def.elements = 10;  // 60 unknowns for the dense solver
  def.relative_tolerance = 1e-5;
  def.absolute_tolerance = 1e-8;
  ElasticBeam beam(def);
  start_in_first_mode(beam, 0.1 * kLength);
  const double e0 = beam.kinetic_energy() + beam.strain_energy();
  ASSERT_GT(e0, 0.0);
  EXPECT_EQ(beam.kinetic_energy(), 0.0);
  const auto start = std::chrono::steady_clock::now();
  double worst = 0.0, max_kinetic = 0.0;
  const int samples = 400;
  for (int k = 0; k < samples; ++k) {
    beam.advance(10.0 / (f1 * samples));
    const double e = beam.kinetic_energy() + beam.strain_energy();
    worst = std::max(worst, std::abs(e - e0) / e0);
    max_kinetic = std::max(max_kinetic, beam.kinetic_energy());
  }
  const auto stats = beam.ida_stats();
  std::printf(
      "[ measured ] worst energy drift %.2e over 10 periods; %.3f s; IDA: %ld steps, %ld "
      "residuals, %ld "
      "Jacobians, %ld error-test failures, %ld Newton iterations\n",
      worst, seconds_since(start), stats.steps, stats.residual_evaluations,
      stats.jacobian_evaluations, stats.error_test_failures, stats.nonlinear_iterations);
  EXPECT_LT(worst, 0.01);
  EXPECT_GT(max_kinetic, 0.9 * e0);  // it did vibrate: nearly all the energy became kinetic
}

// ---------------------------------------------------------------------------------------------
// 5. Clamped-clamped beam under a uniform load

TEST(ElasticBeam, ClampedClampedUniformLoad) {
  // Reference: midspan deflection q L^4 / (384 E I); tolerance 1%. q from gravity (rho A g), and
  // the same q as a pressure on the upper face's wall nodes (tributary lengths). w/L = 1e-4.
  const double q = 384.0 * kEI * 1e-4 / std::pow(kLength, 3);  // N/m^2
  const double reference = -q * std::pow(kLength, 4) / (384.0 * kEI);
  for (bool by_gravity : {true, false}) {
    ElasticBeamDef def = cantilever();
    def.end_condition = BeamEnd::clamped;
    if (by_gravity) def.gravity = {0.0, -q / kRhoA};
    ElasticBeam beam(def);
    if (!by_gravity) {
      const auto w = beam.wall();
      const std::vector<std::size_t> upper = beam.wall_nodes_on(BeamFace::upper);
      std::vector<double> fx(w.x.size(), 0.0), fy(w.x.size(), 0.0);
      for (std::size_t i = 0; i + 1 < upper.size(); ++i) {
        const double half = 0.5 * (w.x[upper[i + 1]] - w.x[upper[i]]);
        fy[upper[i]] -= q * half, fy[upper[i + 1]] -= q * half;
      }
      beam.set_loads(fx, fy);
      EXPECT_NEAR(beam.total_wall_force().y, -q * kLength, 1e-12 * q);
    }
    beam.solve_static();
    const double mid = beam.monitor_displacement(1).y;
    std::printf("[ measured ] clamped-clamped midspan (%s): %.6e m, reference %.6e m, error %.2e\n",
                by_gravity ? "gravity" : "upper-face pressure", mid, reference,
                relative_error(mid, reference));
    EXPECT_LT(relative_error(mid, reference), 0.01);
    EXPECT_NEAR(beam.monitor_displacement(1).x, 0.0, 1e-9);  // symmetric
  }
}

// ---------------------------------------------------------------------------------------------
// 6. Load transfer and the wall

TEST(ElasticBeam, LoadTransferConservesForceAndMoment) {
  // Reference: the FE nodal loads from set_loads have the wall loads' total force and moment
  // (about any point), to 1e-10 relative, in the reference state and in a large deflection.
  // Relative to the sum of |f| (times the lever arm for moments): random loads nearly cancel.
  ElasticBeam beam(cantilever());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> load(-1000.0, 1000.0);
  auto check = [&](const char* state) {
    const std::size_t n = beam.wall().x.size();
    std::vector<double> fx(n), fy(n);
    double scale = 0.0;
    for (std::size_t k = 0; k < n; ++k)
      fx[k] = load(rng), fy[k] = load(rng), scale += std::hypot(fx[k], fy[k]);
    beam.set_loads(fx, fy);
    const Vec2 fw = beam.total_wall_force(), fn = beam.total_nodal_force();
    EXPECT_NEAR(fn.x, fw.x, 1e-10 * scale) << state;
    EXPECT_NEAR(fn.y, fw.y, 1e-10 * scale) << state;
    double worst = std::max(std::abs(fn.x - fw.x), std::abs(fn.y - fw.y)) / scale;
    for (Vec2 about : {Vec2{0.0, 0.0}, Vec2{0.7, -0.3}, Vec2{-2.0, 5.0}}) {
      const double mw = beam.total_wall_moment(about), mn = beam.total_nodal_moment(about);
      const double moment_scale = scale * (norm(about) + kLength);
      EXPECT_NEAR(mn, mw, 1e-10 * moment_scale) << state << " about " << about.x << ", " << about.y;
      worst = std::max(worst, std::abs(mn - mw) / moment_scale);
    }
    std::printf("[ measured ] load transfer (%s): worst relative mismatch %.1e\n", state, worst);
  };
  check("reference");
  load_face(beam, BeamFace::end, {0.0, -2.0 * kEI / (kLength * kLength)});
  beam.solve_static();
  ASSERT_LT(beam.monitor_displacement(0).y, -0.4);  // a large deflection
  check("deflected");
}

TEST(ElasticBeam, WallIsTheDeformedOutlineAndMovesWithIt) {
  // (a) The outline: closed, clockwise, node 0 the upper face's start corner, area L h.
  ElasticBeam beam(cantilever());
  auto w = beam.wall();
  ASSERT_TRUE(w.closed);
  ASSERT_EQ(w.x.size(), 2u * 200u + 2u * 4u);
  auto signed_area = [](const gannet::structure::WallGeometry& g) {
    double a = 0.0;
    for (std::size_t i = 0; i < g.x.size(); ++i) {
      const std::size_t j = (i + 1) % g.x.size();
      a += 0.5 * (g.x[i] * g.y[j] - g.x[j] * g.y[i]);
    }
    return a;
  };
  EXPECT_NEAR(signed_area(w), -kLength * kThickness, 1e-12);  // clockwise: the fluid on the left
  EXPECT_NEAR(w.x[0], 0.0, 1e-15);
  EXPECT_NEAR(w.y[0], 0.5 * kThickness, 1e-15);
  for (std::size_t i = 0; i < w.x.size(); ++i) {
    const std::size_t j = (i + 1) % w.x.size();
    const double d = std::hypot(w.x[j] - w.x[i], w.y[j] - w.y[i]);
    EXPECT_NEAR(d, 0.005, 1e-12) << "segment " << i;
  }

  // (b) In the large deflection, wall nodes above FE nodes sit at the node +- h/2 along the node's
  // rotated normal (-sin theta, cos theta), to 1e-12 m; the end face is straight, through the tip.
  load_face(beam, BeamFace::end, {0.0, -2.0 * kEI / (kLength * kLength)});
  beam.solve_static();
  w = beam.wall();
  const std::vector<std::size_t> upper = beam.wall_nodes_on(BeamFace::upper);
  const std::vector<std::size_t> lower = beam.wall_nodes_on(BeamFace::lower);
  ASSERT_EQ(upper.size(), 201u);
  for (std::size_t i = 0; i < beam.node_count(); ++i) {
    const Vec2 x = beam.node_reference(i) + beam.node_displacement(i);
    const double th = beam.node_rotation(i);
    const Vec2 n{-std::sin(th), std::cos(th)};
    const std::size_t ku = upper[10 * i], kl = lower[200 - 10 * i];
    EXPECT_NEAR(w.x[ku], x.x + 0.5 * kThickness * n.x, 1e-12) << "node " << i;
    EXPECT_NEAR(w.y[ku], x.y + 0.5 * kThickness * n.y, 1e-12) << "node " << i;
    EXPECT_NEAR(w.x[kl], x.x - 0.5 * kThickness * n.x, 1e-12) << "node " << i;
    EXPECT_NEAR(w.y[kl], x.y - 0.5 * kThickness * n.y, 1e-12) << "node " << i;
  }
  {
    const std::size_t last = beam.node_count() - 1;
    const Vec2 tip = beam.node_reference(last) + beam.node_displacement(last);
    const Vec2 n{-std::sin(beam.node_rotation(last)), std::cos(beam.node_rotation(last))};
    for (std::size_t k : beam.wall_nodes_on(BeamFace::end))
      EXPECT_NEAR(std::abs(cross(n, Vec2{w.x[k], w.y[k]} - tip)), 0.0, 1e-12);
  }
  // Every upper face node is h/2 from the deformed axis to within 0.1% of h (the section stays
  // normal to the axis up to the element's local rotations).
  std::vector<Vec2> axis;
  for (int s = 0; s <= 4000; ++s) axis.push_back(beam.axis_position(kLength * s / 4000.0));
  for (std::size_t k : upper) {
    double d = 1e300;
    for (const Vec2& a : axis) d = std::min(d, std::hypot(w.x[k] - a.x, w.y[k] - a.y));
    EXPECT_NEAR(d, 0.5 * kThickness, 1e-3 * kThickness) << "wall node " << k;
  }
  EXPECT_NEAR(signed_area(w), -kLength * kThickness, 1e-3 * kLength * kThickness);

  // (c) Velocities are the rates of the positions: with rates v set on the deflected state, a
  // central difference of the wall between the states u -+ v dt (dt = 1 us) matches wall()'s
  // velocities to 1e-7 of the largest speed.
  const std::vector<double> u = beam.displacements();
  std::vector<double> v(u.size(), 0.0);
  for (std::size_t i = 1; i < beam.node_count(); ++i) {
    const double s = static_cast<double>(i) / static_cast<double>(beam.node_count() - 1);
    v[3 * i] = 3.0 * s * s, v[3 * i + 1] = -10.0 * s * s + 2.0 * s, v[3 * i + 2] = -12.0 * s;
  }
  const double dt = 1e-6;
  auto shifted = [&](double sign) {
    std::vector<double> us(u);
    for (std::size_t d = 0; d < u.size(); ++d) us[d] += sign * dt * v[d];
    beam.set_state(us, v);
    return beam.wall();
  };
  const auto before = shifted(-1.0), after = shifted(1.0), now = shifted(0.0);
  double vmax = 0.0;
  for (std::size_t k = 0; k < now.x.size(); ++k)
    vmax = std::max(vmax, std::hypot(now.vx[k], now.vy[k]));
  ASSERT_GT(vmax, 1.0);
  for (std::size_t k = 0; k < now.x.size(); ++k) {
    EXPECT_NEAR(now.vx[k], (after.x[k] - before.x[k]) / (2.0 * dt), 1e-7 * vmax)
        << "wall node " << k;
    EXPECT_NEAR(now.vy[k], (after.y[k] - before.y[k]) / (2.0 * dt), 1e-7 * vmax)
        << "wall node " << k;
  }
  // And the wall moves with the beam in time: after a free-vibration advance (the tip moves by
  // about 0.4 mm), the nodes are where the new state puts them.
  unload(beam);
  beam.advance(2e-4);
  const auto later = beam.wall();
  EXPECT_GT(std::hypot(later.x[upper.back()] - now.x[upper.back()],
                       later.y[upper.back()] - now.y[upper.back()]),
            1e-4);
  {
    const std::size_t last = beam.node_count() - 1;
    const Vec2 tip = beam.node_reference(last) + beam.node_displacement(last);
    const Vec2 n{-std::sin(beam.node_rotation(last)), std::cos(beam.node_rotation(last))};
    EXPECT_NEAR(later.x[upper.back()], tip.x + 0.5 * kThickness * n.x, 1e-12);
    EXPECT_NEAR(later.y[upper.back()], tip.y + 0.5 * kThickness * n.y, 1e-12);
  }
}

TEST(ElasticBeam, RigidMotionMovesTheWallRigidly) {
  // A free-free beam given a rigid rotation by 0.7 rad about c and a translation, with a rigid
  // velocity: the wall is the rigidly moved outline and its velocities the rigid field, to
  // 1e-12; no strain energy; forces and moments still transfer exactly.
  ElasticBeamDef def = cantilever();
  def.start_condition = def.end_condition = BeamEnd::free;
  ElasticBeam beam(def);
  const auto w0 = beam.wall();
  const double phi = 0.7, omega = 3.0;                             // rad, rad/s
  const Vec2 c{0.3, 0.1}, shift{0.05, -0.2}, velocity{1.5, -0.5};  // m, m, m/s
  auto rotate = [&](Vec2 p) {
    const Vec2 r = p - c;
    return c + shift +
           Vec2{std::cos(phi) * r.x - std::sin(phi) * r.y,
                std::sin(phi) * r.x + std::cos(phi) * r.y};
  };
  std::vector<double> u(3 * beam.node_count()), v(3 * beam.node_count());
  for (std::size_t i = 0; i < beam.node_count(); ++i) {
    const Vec2 x0 = beam.node_reference(i), x = rotate(x0);
    u[3 * i] = x.x - x0.x, u[3 * i + 1] = x.y - x0.y, u[3 * i + 2] = phi;
    v[3 * i] = velocity.x - omega * (x.y - (c + shift).y);
    v[3 * i + 1] = velocity.y + omega * (x.x - (c + shift).x);
    v[3 * i + 2] = omega;
  }
  beam.set_state(u, v);
  const auto w = beam.wall();
  for (std::size_t k = 0; k < w.x.size(); ++k) {
    const Vec2 p = rotate({w0.x[k], w0.y[k]});
    EXPECT_NEAR(w.x[k], p.x, 1e-12);
    EXPECT_NEAR(w.y[k], p.y, 1e-12);
    EXPECT_NEAR(w.vx[k], velocity.x - omega * (p.y - (c + shift).y), 1e-12);
    EXPECT_NEAR(w.vy[k], velocity.y + omega * (p.x - (c + shift).x), 1e-12);
  }
  EXPECT_LT(beam.strain_energy(), 1e-20 * kEI);
  // The kinetic energy of a rigid motion of the lumped mass: m |V_G|^2 / 2 + J_G omega^2 / 2 is not
  // asserted here (the lumped J differs from the continuum's); only that it is positive.
  EXPECT_GT(beam.kinetic_energy(), 0.0);
  const std::size_t n = w.x.size();
  std::vector<double> fx(n, 0.0), fy(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    const double s = static_cast<double>(k);
    fx[k] = std::sin(s), fy[k] = std::cos(0.3 * s);  // |f| <= 1 N/m at each of the n nodes
  }
  beam.set_loads(fx, fy);
  const double scale = static_cast<double>(n);  // N/m, a bound on the sum of |f|
  EXPECT_NEAR(beam.total_nodal_force().x, beam.total_wall_force().x, 1e-10 * scale);
  EXPECT_NEAR(beam.total_nodal_force().y, beam.total_wall_force().y, 1e-10 * scale);
  EXPECT_NEAR(beam.total_nodal_moment({1.0, 1.0}), beam.total_wall_moment({1.0, 1.0}),
              1e-10 * scale * 3.0);
}

TEST(ElasticBeam, RecoverPenetrationPushesPointsOut) {
  // Points inside the outline go to the nearest face, `clearance` off it; the others stay.
  ElasticBeam beam(cantilever());
  std::vector<double> x{0.5, 0.2, 0.999, 0.5, 1.2}, y{0.009, -0.008, 0.0, 0.02, 0.0};
  const std::vector<double> x0 = x, y0 = y;
  const double clearance = 1e-4;
  EXPECT_EQ(beam.recover_penetration(x0, y0, x, y, clearance), 3u);
  EXPECT_NEAR(x[0], 0.5, 1e-12);
  EXPECT_NEAR(y[0], 0.01 + clearance, 1e-12);  // upper face
  EXPECT_NEAR(x[1], 0.2, 1e-12);
  EXPECT_NEAR(y[1], -0.01 - clearance, 1e-12);  // lower face
  EXPECT_NEAR(x[2], 1.0 + clearance, 1e-12);    // the end face
  EXPECT_NEAR(y[2], 0.0, 1e-12);
  EXPECT_EQ(x[3], 0.5);  // outside: untouched
  EXPECT_EQ(y[3], 0.02);
  EXPECT_EQ(x[4], 1.2);
}

// ---------------------------------------------------------------------------------------------
// 7. Errors

TEST(ElasticBeam, BadParametersThrowNamingTheParameter) {
  struct Case {
    const char* parameter;
    void (*spoil)(ElasticBeamDef&);
  };
  const Case cases[] = {
      {"name", [](ElasticBeamDef& d) { d.name = ""; }},
      {"end", [](ElasticBeamDef& d) { d.end = d.start; }},
      {"start",
       [](ElasticBeamDef& d) {
         d.start = {NAN, 0.0};
       }},
      {"thickness", [](ElasticBeamDef& d) { d.thickness = 0.0; }},
      {"thickness", [](ElasticBeamDef& d) { d.thickness = 2.0; }},
      {"density", [](ElasticBeamDef& d) { d.density = -1.0; }},
      {"youngs_modulus", [](ElasticBeamDef& d) { d.youngs_modulus = 0.0; }},
      {"poisson_ratio", [](ElasticBeamDef& d) { d.poisson_ratio = 0.5; }},
      {"elements", [](ElasticBeamDef& d) { d.elements = 0; }},
      {"elements", [](ElasticBeamDef& d) { d.elements = 1, d.end_condition = BeamEnd::clamped; }},
      {"rayleigh_alpha", [](ElasticBeamDef& d) { d.rayleigh_alpha = -1.0; }},
      {"rayleigh_beta", [](ElasticBeamDef& d) { d.rayleigh_beta = INFINITY; }},
      {"node_spacing", [](ElasticBeamDef& d) { d.node_spacing = 0.0; }},
      {"gravity",
       [](ElasticBeamDef& d) {
         d.gravity = {0.0, NAN};
       }},
      {"monitor", [](ElasticBeamDef& d) { d.monitors[0].name = "a.b"; }},
      {"monitor", [](ElasticBeamDef& d) { d.monitors[1].name = d.monitors[0].name; }},
      {"relative_tolerance", [](ElasticBeamDef& d) { d.relative_tolerance = 0.0; }},
      {"absolute_tolerance", [](ElasticBeamDef& d) { d.absolute_tolerance = -1e-9; }},
      {"max_steps", [](ElasticBeamDef& d) { d.max_steps = 0; }},
  };
  for (const Case& c : cases) {
    ElasticBeamDef def = cantilever();
    c.spoil(def);
    try {
      ElasticBeam beam(def);
      ADD_FAILURE() << c.parameter << ": no exception";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(c.parameter), std::string::npos)
          << c.parameter << ": " << e.what();
    }
  }
  ElasticBeam beam(cantilever());
  EXPECT_THROW(beam.set_loads({1.0}, {1.0}), std::invalid_argument);
  EXPECT_THROW(beam.advance(0.0), std::invalid_argument);
  EXPECT_THROW(beam.restore_state(), std::logic_error);
  EXPECT_THROW(beam.axis_position(1.5), std::invalid_argument);
  EXPECT_THROW(beam.set_state(std::vector<double>(63, 0.1), std::vector<double>(63, 0.0)),
               std::invalid_argument);  // the clamped node's dofs must be 0
  ElasticBeamDef floating = cantilever();
  floating.start_condition = BeamEnd::pinned;
  EXPECT_THROW(ElasticBeam(floating).solve_static(), std::logic_error);  // a mechanism
}

TEST(ElasticBeam, IdaFailureIsANumericalErrorNamingTheCall) {
  // Two internal steps cannot cover a second of vibration: IDASolve gives up with
  // IDA_TOO_MUCH_WORK.
  ElasticBeamDef def = cantilever();
  def.max_steps = 2;
  ElasticBeam beam(def);
  load_face(beam, BeamFace::end, {0.0, -100.0});
  const std::vector<double> before = beam.displacements();
  try {
    beam.advance(1.0);
    FAIL() << "expected a NumericalError";
  } catch (const NumericalError& e) {
    const std::string what = e.what();
    std::printf("[ message  ] %s\n", what.c_str());
    EXPECT_NE(what.find("ElasticBeam 'beam'"), std::string::npos) << what;
    EXPECT_NE(what.find("IDASolve failed with flag -1 (IDA_TOO_MUCH_WORK) at t = "),
              std::string::npos)
        << what;
  }
  EXPECT_EQ(beam.displacements(), before);  // the state is the one before the call
  EXPECT_EQ(beam.time(), 0.0);
}

// ---------------------------------------------------------------------------------------------
// 8. Checkpoints

TEST(ElasticBeam, SaveRestoreAdvanceIsBitwiseTheSame) {
  // advance, save, advance 3 steps; restore, advance the same 3 steps: the same state, bit for bit.
  ElasticBeamDef def = cantilever();
  def.rayleigh_alpha = 0.5;
  def.rayleigh_beta = 1e-5;
  def.gravity = {0.0, -9.81};
  ElasticBeam beam(def);
  load_face(beam, BeamFace::upper, {20.0, -500.0});
  for (int k = 0; k < 3; ++k) beam.advance(1e-3);
  beam.save_state();
  const double t_saved = beam.time();
  auto run = [&] {
    for (int k = 0; k < 3; ++k) {
      load_face(beam, BeamFace::upper,
                {20.0 * k, -500.0 - 100.0 * k});  // coupling-style: new loads each step
      beam.advance(1e-3);
    }
    return std::make_tuple(beam.displacements(), beam.rates(), beam.time(), beam.wall().x);
  };
  const auto first = run();
  beam.restore_state();
  EXPECT_EQ(beam.time(), t_saved);
  const auto second = run();
  EXPECT_EQ(std::get<0>(first), std::get<0>(second));
  EXPECT_EQ(std::get<1>(first), std::get<1>(second));
  EXPECT_EQ(std::get<2>(first), std::get<2>(second));
  EXPECT_EQ(std::get<3>(first), std::get<3>(second));
  EXPECT_NE(std::get<0>(first), std::vector<double>(std::get<0>(first).size(), 0.0));  // it moved
}

TEST(ElasticBeam, DampingTakesEnergyOut) {
  // With Rayleigh damping (alpha = 2 zeta omega1 for zeta = 2%), the free vibration's energy decays
  // like exp(-2 zeta omega1 t) to within 10% of the exponent over 3 periods.
  const double omega1 = kOmega1;
  const double zeta = 0.02;
  ElasticBeamDef def = cantilever();
  def.rayleigh_alpha = 2.0 * zeta * omega1;
  def.elements = 10;
  ElasticBeam beam(def);
  start_in_first_mode(beam, 1e-3);
  const double e0 = beam.strain_energy();
  const double periods = 3.0, t_end = periods * 2.0 * std::numbers::pi / omega1;
  for (int k = 0; k < 60; ++k) beam.advance(t_end / 60.0);
  const double e1 = beam.kinetic_energy() + beam.strain_energy();
  const double decay = -std::log(e1 / e0) / t_end;  // 1/s
  std::printf("[ measured ] energy decay rate %.4f 1/s, reference 2 zeta omega1 = %.4f 1/s\n",
              decay, 2.0 * zeta * omega1);
  EXPECT_LT(relative_error(decay, 2.0 * zeta * omega1), 0.1);
}
