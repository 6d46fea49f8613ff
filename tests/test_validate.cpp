// Tests of `gannet validate` (validation/) without its simulations: the metrics on
// synthetic histories whose answers are known in closed form, the report and its exit status,
// the child-process runner on runs of a few steps, and bad input on the command line.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "validation/metrics.hpp"
#include "validation/plan.hpp"
#include "validation/report.hpp"
#include "validation/validate.hpp"

namespace {

namespace fs = std::filesystem;
using namespace gannet::validation;

constexpr double kPi = std::numbers::pi;

/// Samples f at t = t_begin + k dt, k = 0..n (n + 1 samples), s.
template <class F>
void sample(double t_begin, double dt, int n, F f, std::vector<double>& t, std::vector<double>& y) {
  t.clear(), y.clear();
  for (int k = 0; k <= n; ++k) {
    t.push_back(t_begin + dt * k);
    y.push_back(f(t.back()));
  }
}

// ---------------------------------------------------------------------------------------------
// Metrics

TEST(ValidateMetrics, FirstContactIsTheFirstNonZeroRow) {
  // A probe that reads 0 Pa until the jet arrives at row 3 (t = 3e-5 s).
  const std::vector<double> t{0.0, 0.0, 1e-5, 2e-5, 3e-5, 4e-5};
  const std::vector<double> p{0.0, 0.0, 0.0, 0.0, 4.2e6, 9e4};
  ASSERT_TRUE(first_nonzero_time(t, p).has_value());
  EXPECT_EQ(*first_nonzero_time(t, p), 3e-5);
  // A negative pressure is a contact too.
  const std::vector<double> q{0.0, 0.0, 0.0, -1.0, 0.0, 0.0};
  EXPECT_EQ(*first_nonzero_time(t, q), 2e-5);
  const std::vector<double> zero(t.size(), 0.0);
  EXPECT_FALSE(first_nonzero_time(t, zero).has_value());
}

TEST(ValidateMetrics, InterpolateIsPiecewiseLinear) {
  const std::vector<double> x{0.0, 1.0, 1.0, 3.0};  // a repeated x: the later sample wins
  const std::vector<double> y{0.0, 2.0, 4.0, 0.0};
  EXPECT_DOUBLE_EQ(interpolate(x, y, 0.25), 0.5);
  EXPECT_DOUBLE_EQ(interpolate(x, y, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(interpolate(x, y, 2.0), 2.0);
  EXPECT_DOUBLE_EQ(interpolate(x, y, 3.0), 0.0);
  EXPECT_THROW(interpolate(x, y, 3.5), std::domain_error);
  EXPECT_THROW(interpolate(x, y, -0.1), std::domain_error);
}

TEST(ValidateMetrics, PlateauOfAStepIsItsLevel) {
  // A jet at u0 = 10 m/s, T = H/u0 = 10 ms: zero until t0 = 0.1 ms, then a spike of 80 P0 for one
  // step, then exactly P0 = 50 kPa. The plateau window [t0 + 0.3T, t0 + 0.7T] sees P0 only.
  const double P0 = 5.0e4, T = 0.01, dt = T / 300.0;
  std::vector<double> t, p;
  sample(
      0.0, dt, 400, [](double) { return 0.0; }, t, p);
  for (std::size_t k = 0; k < t.size(); ++k)
    p[k] = t[k] < 3 * dt - 1e-12 ? 0.0 : (k == 3 ? 80.0 * P0 : P0);
  const double t0 = first_nonzero_time(t, p).value();
  EXPECT_DOUBLE_EQ(t0, 3 * dt);
  EXPECT_NEAR(time_mean(t, p, t0 + 0.3 * T, t0 + 0.7 * T), P0, 1e-9 * P0);
}

TEST(ValidateMetrics, StagnationPressureOfAKnownIntegral) {
  // p(t) = P0 (1 + sin(2 pi (t - t0)/T)) on [t0, t0 + T] has the mean P0 exactly; the trapezoid
  // rule on 300 steps is within (2 pi/300)^2/12 ~ 4e-5 of it (here far better: a whole period).
  const double P0 = 5.0e6, T = 1e-3, t0 = 2e-5;
  std::vector<double> t, p;
  sample(
      t0, T / 300.0, 360, [&](double s) { return P0 * (1.0 + std::sin(2 * kPi * (s - t0) / T)); },
      t, p);
  EXPECT_NEAR(time_mean(t, p, t0, t0 + T), P0, 1e-6 * P0);
  // A linear decay from 2 P0 to 0 over T: the trapezoid rule is exact, mean P0.
  sample(
      t0, T / 7.0, 7, [&](double s) { return 2.0 * P0 * (1.0 - (s - t0) / T); }, t, p);
  EXPECT_NEAR(time_mean(t, p, t0, t0 + T), P0, 1e-9 * P0);
}

TEST(ValidateMetrics, IntegrateInterpolatesTheWindowEndsAndSkipsRepeatedTimes) {
  // y = t on [0, 1] sampled at 0, 1 only (and row 0 twice, as history.csv has it): the integral
  // over [0.25, 0.75] is (0.75^2 - 0.25^2)/2 = 0.25 exactly.
  const std::vector<double> t{0.0, 0.0, 1.0}, y{0.0, 0.0, 1.0};
  EXPECT_DOUBLE_EQ(integrate(t, y, 0.25, 0.75), 0.25);
  EXPECT_DOUBLE_EQ(integrate(t, y, 0.0, 1.0), 0.5);
  EXPECT_DOUBLE_EQ(integrate(t, y, 0.5, 0.5), 0.0);
  // A window past the end of the samples is an error, not a silently short integral.
  EXPECT_THROW(integrate(t, y, 0.5, 1.5), std::domain_error);
  EXPECT_THROW(time_mean(t, y, 0.5, 0.5), std::domain_error);
}

TEST(ValidateMetrics, StepIntegralWeightsEachRowByItsOwnStep) {
  // An impact spike F in a retried step of dt/2 between steps of dt: its impulse is F dt/2. The
  // trapezoid rule would give F (dt/2 + dt)/2, 1.5 times too much.
  const double F = 1.0e5, dt = 2.0e-5;  // N/m, s
  const std::vector<double> t{0.0, dt, 1.5 * dt, 2.5 * dt}, y{0.0, 0.0, F, 0.0};
  EXPECT_DOUBLE_EQ(step_integral(t, y), 0.5 * F * dt);
  EXPECT_DOUBLE_EQ(integrate(t, y, 0.0, t.back()), 0.75 * F * dt);
  EXPECT_THROW(step_integral(t, std::vector<double>{1.0}), std::invalid_argument);
}

TEST(ValidateMetrics, RmsDifferenceOfKnownCurves) {
  const double T = 0.01;
  std::vector<double> ta, ya, tb, yb;
  // Curves that differ by a constant 3 kPa: RMS 3 kPa.
  sample(
      0.0, T / 200.0, 240, [&](double s) { return 5e4 * std::sin(kPi * s / T); }, ta, ya);
  sample(
      0.0, T / 130.0, 160, [&](double s) { return 5e4 * std::sin(kPi * s / T) + 3e3; }, tb, yb);
  // Linear interpolation of sin on 130 steps is within 5e4 (pi/130)^2/8 ~ 4 Pa.
  EXPECT_NEAR(rms_difference(ta, ya, 0.0, tb, yb, 0.0, T), 3e3, 10.0);
  // The same curve, started at different t0 (a jet that starts higher): RMS 0 from their own t0.
  sample(
      1e-4, T / 200.0, 240, [&](double s) { return 1.0 - (s - 1e-4) / T; }, ta, ya);
  sample(
      2e-4, T / 100.0, 120, [&](double s) { return 1.0 - (s - 2e-4) / T; }, tb, yb);
  EXPECT_NEAR(rms_difference(ta, ya, 1e-4, tb, yb, 2e-4, T), 0.0, 1e-12);
  // sin and 0 over a whole period: RMS 1/sqrt(2).
  sample(
      0.0, T / 1000.0, 1000, [&](double s) { return std::sin(2 * kPi * s / T); }, ta, ya);
  const std::vector<double> tz{0.0, T}, zero{0.0, 0.0};
  EXPECT_NEAR(rms_difference(ta, ya, 0.0, tz, zero, 0.0, T), 1.0 / std::sqrt(2.0), 1e-5);
  EXPECT_THROW(rms_difference(ta, ya, 0.0, tz, zero, 0.0, 2.0 * T), std::domain_error);
}

TEST(ValidateMetrics, AreaDriftIsTheLargestSignedDeviation) {
  // 2000 mm² that grows by 1% and then loses 3%, against its initial value: drift -3%.
  const std::vector<double> area{2.0e-3, 2.02e-3, 1.94e-3, 1.99e-3}, initial(4, 2.0e-3);
  EXPECT_NEAR(max_relative_drift(area, initial), -0.03, 1e-12);
  const std::vector<double> grows{2.0e-3, 2.062e-3, 2.01e-3};
  EXPECT_NEAR(max_relative_drift(grows, std::vector<double>(3, 2.0e-3)), 0.031, 1e-12);
  EXPECT_THROW(max_relative_drift(std::vector<double>{}, std::vector<double>{}),
               std::invalid_argument);
  // Against a reference that falls as fluid leaves the domain: 100 -> 90 with the area 100, 97,
  // 91, the drift is the area's 1 over the 90 left, relative to the initial 100.
  const std::vector<double> a{100.0, 97.0, 91.0}, v{100.0, 96.0, 90.0};
  EXPECT_NEAR(max_relative_drift(a, v), 0.01, 1e-12);
  EXPECT_THROW(max_relative_drift(a, std::vector<double>{100.0}), std::invalid_argument);
}

TEST(ValidateMetrics, FirstTimeBelowALevel) {
  // p/P_s falls linearly from 1.5 at tau = 0 to 0 at tau = 1.5: below 0.5 from tau = 1.
  std::vector<double> tau, y;
  sample(
      0.0, 0.1, 15, [](double s) { return 1.5 - s; }, tau, y);
  ASSERT_TRUE(first_time_below(tau, y, 0.3, 0.5).has_value());
  EXPECT_NEAR(*first_time_below(tau, y, 0.3, 0.5), 1.0, 1e-12);
  // Already below at `from`: `from` itself.
  EXPECT_NEAR(*first_time_below(tau, y, 1.25, 0.5), 1.25, 1e-12);
  // An early dip before `from` does not count.
  y[1] = 0.0;
  EXPECT_NEAR(*first_time_below(tau, y, 0.3, 0.5), 1.0, 1e-12);
  EXPECT_FALSE(first_time_below(tau, y, 0.3, -1.0).has_value());
}

TEST(ValidateMetrics, ProfileDifferenceAgainstAMirroredReference) {
  // Reference p = 1 - x^2 tabulated on [0, 2] every 0.05 (exact at the nodes); the profile is
  // the reference on both sides of x = 0, except 0.07 too high at x = -0.3 and far off beyond
  // |x| = 1.5, which is not compared.
  std::vector<double> xr, pr;
  for (int k = 0; k <= 40; ++k) xr.push_back(0.05 * k), pr.push_back(1.0 - xr.back() * xr.back());
  std::vector<double> x, p;
  for (int k = -40; k <= 40; ++k) {
    const double xi = 0.05 * k;
    x.push_back(xi);
    p.push_back(1.0 - xi * xi + (k == -6 ? 0.07 : 0.0) + (std::abs(xi) > 1.51 ? 5.0 : 0.0));
  }
  const auto d = max_profile_difference(x, p, xr, pr, 1.5);
  ASSERT_TRUE(d.has_value());
  EXPECT_NEAR(d->value, 0.07, 1e-9);
  EXPECT_NEAR(d->at, -0.3, 1e-12);
  EXPECT_EQ(d->samples, 59u);  // |x| < 1.5 at spacing 0.05: -1.45 ... 1.45
  // Between the reference's nodes it interpolates: p = 1 - x^2 at x = 0.025 against the chord.
  const std::vector<double> xm{0.025}, pm{1.0 - 0.025 * 0.025};
  EXPECT_NEAR(max_profile_difference(xm, pm, xr, pr, 1.5)->value, 0.025 * 0.025, 1e-12);
  EXPECT_FALSE(max_profile_difference(x, p, xr, pr, 0.0).has_value());
}

TEST(ValidateMetrics, ParseTableReadsHistoryAndRejectsBadRows) {
  const Table t = parse_table(
      "# a comment\nstep,t,center.p\n0,0,0\n1,3.3e-05,4.2e6\n\n2,6.6e-05,-1e3\n", "history.csv");
  ASSERT_EQ(t.rows(), 3u);
  EXPECT_EQ(t.column("center.p")[1], 4.2e6);
  EXPECT_TRUE(t.has("t"));
  EXPECT_THROW(t.column("plate.fy"), std::out_of_range);
  try {
    parse_table("a,b\n1,2\n3\n", "x.csv");
    FAIL() << "a short row must be rejected";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("x.csv:3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_table("a,b\n1,nan?\n", "x.csv"), std::runtime_error);
  EXPECT_THROW(parse_table("", "x.csv"), std::runtime_error);
}

TEST(ValidateMetrics, ParseSeriesSubtractsEachSeriesFirstValue) {
  // Interleaved series, comments, blanks and spaces: each series keeps its file order and
  // starts at 0, less its own first value.
  const auto s = parse_series(
      "# Antoci-like\n# units: s, m\nseries,t,value\nexp_x,0.0,-0.5\nsph_x, 0.0, 2.0\n\n"
      "exp_x,0.1,1.5\nexp_x,0.2,0.5\nsph_x,0.1,3.0\n",
      "ref.csv");
  ASSERT_EQ(s.size(), 2u);
  const Series& x = s.at("exp_x");
  EXPECT_EQ(x.t, (std::vector<double>{0.0, 0.1, 0.2}));
  EXPECT_EQ(x.value, (std::vector<double>{0.0, 2.0, 1.0}));
  EXPECT_EQ(s.at("sph_x").value, (std::vector<double>{0.0, 1.0}));
  EXPECT_THROW(parse_series("name,t,value\nexp_x,0,0\n", "ref.csv"), std::runtime_error);
  EXPECT_THROW(parse_series("series,t,value\nexp_x,0\n", "ref.csv"), std::runtime_error);
  EXPECT_THROW(parse_series("series,t,value\nexp_x,0,abc\n", "ref.csv"), std::runtime_error);
  EXPECT_THROW(parse_series("# only comments\n", "ref.csv"), std::runtime_error);
  try {
    parse_series("series,t,value\nexp_x,0,1\nexp_y,1\n", "ref.csv");
    FAIL() << "a short row must be rejected";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("ref.csv:3"), std::string::npos) << e.what();
  }
  EXPECT_EQ(offset_from_first(std::vector<double>{3.0, 4.0, 1.0}),
            (std::vector<double>{0.0, 1.0, -2.0}));
  EXPECT_TRUE(offset_from_first(std::vector<double>{}).empty());
}

TEST(ValidateMetrics, PeakFinderFindsTheFirstLargestSample) {
  // A damped response: its largest sample, at the first of two equal maxima.
  std::vector<double> t, y;
  sample(
      0.0, 0.001, 400, [](double s) { return 0.05 * std::sin(kPi * s / 0.32); }, t, y);
  const Peak p = find_peak(t, y);
  EXPECT_EQ(p.index, 160u);
  EXPECT_NEAR(p.t, 0.16, 1e-12);
  EXPECT_NEAR(p.value, 0.05, 1e-12);
  const Peak q =
      find_peak(std::vector<double>{0.0, 1.0, 2.0, 3.0}, std::vector<double>{-1.0, 2.0, 2.0, 0.5});
  EXPECT_EQ(q.index, 1u);
  EXPECT_EQ(q.t, 1.0);
  EXPECT_THROW(find_peak(std::vector<double>{}, std::vector<double>{}), std::invalid_argument);
  EXPECT_THROW(find_peak(std::vector<double>{0.0}, std::vector<double>{1.0, 2.0}),
               std::invalid_argument);
}

TEST(ValidateMetrics, RmsAtSamplesOfAShiftedCurve) {
  // y = 2 t against y_ref = 2 t + 0.3 at the reference's times: RMS 0.3; the sample beyond the
  // curve is skipped.
  const std::vector<double> t{0.0, 1.0, 2.0}, y{0.0, 2.0, 4.0};
  const auto r = rms_at_samples(t, y, std::vector<double>{0.25, 1.5, 2.0, 3.0},
                                std::vector<double>{0.8, 3.3, 4.3, 6.3});
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->value, 0.3, 1e-12);
  EXPECT_EQ(r->samples, 3u);
  EXPECT_FALSE(rms_at_samples(t, y, std::vector<double>{5.0}, std::vector<double>{1.0}));
}

TEST(ValidateMetrics, MeanAbsAtSamplesInAWindow) {
  // y = 2 t against y_ref = 2 t + 0.3 and 2 t - 0.1 inside [0.5, 2]: mean |Δ| 0.2; the samples
  // outside the window or the curve are skipped.
  const std::vector<double> t{0.0, 1.0, 2.0}, y{0.0, 2.0, 4.0};
  const auto r = mean_abs_at_samples(t, y, std::vector<double>{0.25, 1.0, 1.5, 3.0},
                                     std::vector<double>{9.0, 2.3, 2.9, 9.0}, 0.5, 2.0);
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->value, 0.2, 1e-12);
  EXPECT_EQ(r->samples, 2u);
  EXPECT_FALSE(
      mean_abs_at_samples(t, y, std::vector<double>{0.25}, std::vector<double>{1.0}, 0.5, 2.0));
}

TEST(ValidateMetrics, SplitTakesTheTwoLargestFragmentsAsHalvesLeftAndRight) {
  // Four fragments: the two largest (3 on the right, 2.5 on the left) are the halves, the
  // others (0.3 and 0.2) the spray.
  const Split s =
      split_of(std::vector<double>{0.3, 3.0, 0.2, 2.5}, std::vector<double>{0.0, 1.0, 5.0, -0.9},
               std::vector<double>{0.1, -2.0, 0.3, -2.1});
  EXPECT_DOUBLE_EQ(s.total, 6.0);
  EXPECT_DOUBLE_EQ(s.left_area, 2.5);
  EXPECT_DOUBLE_EQ(s.right_area, 3.0);
  EXPECT_DOUBLE_EQ(s.left_cx, -0.9);
  EXPECT_DOUBLE_EQ(s.right_cy, -2.0);
  EXPECT_EQ(s.spray_count, 2u);
  EXPECT_NEAR(s.spray_area, 0.5, 1e-15);
  EXPECT_NEAR(s.smaller_share(), 2.5 / 6.0, 1e-15);
  // One body is no split.
  const Split one =
      split_of(std::vector<double>{1.0}, std::vector<double>{0.0}, std::vector<double>{0.0});
  EXPECT_EQ(one.smaller_share(), 0.0);
  EXPECT_EQ(one.spray_count, 0u);
}

// ---------------------------------------------------------------------------------------------
// The report

Report sample_report(Outcome second) {
  Report r;
  r.command = "gannet validate --quick";
  r.commit = "0123abc";
  r.date = "2026-01-01 00:00:00 UTC";
  r.machine = "2 cores, 2 runs at a time";
  r.wall_s = 125.0;
  r.plots_note = "matplotlib";
  r.checks.push_back(checked("speed", "plateau, u0 = 10 m/s", "½ ρ u0² = 50 kPa", "1.0100 (+1.00%)",
                             "within 3%", true));
  r.checks.push_back(checked("bookkeeping", "area drift, jet | a", "initial area 2000 mm²",
                             "+3.10%", "within 1%", second == Outcome::pass));
  if (second == Outcome::info) r.checks.back().outcome = Outcome::info;
  r.checks.push_back(reported("convergence", "L2 difference", "0 when converged", "0.02"));
  r.plots.push_back({"speed", "speed.png", {"speed.csv"}, "The speeds.", ""});
  r.plots.push_back({"profile", "profile.png", {"profile.csv"}, "The profile.", "plots skipped"});
  r.runs.push_back({"jet_u10_L20",
                    "jet_plate.toml",
                    {"body.jet.velocity=[0,-10]"},
                    "exit 0",
                    true,
                    31.0,
                    "runs/jet_u10_L20/run.log"});
  r.runs.push_back(
      {"jet_u400_L20", "jet_plate.toml", {}, "exit 3", false, 12.0, "runs/jet_u400_L20/run.log"});
  return r;
}

TEST(ValidateReport, RowsSayPassFailAndReportOnly) {
  const std::string md = report_markdown(sample_report(Outcome::fail));
  EXPECT_NE(md.find("| speed | plateau, u0 = 10 m/s | ½ ρ u0² = 50 kPa | 1.0100 (+1.00%) | within "
                    "3% | PASS |"),
            std::string::npos)
      << md;
  // A '|' inside a cell is escaped, so the table keeps its columns.
  EXPECT_NE(md.find("| bookkeeping | area drift, jet \\| a | initial area 2000 mm² | +3.10% | "
                    "within 1% | **FAIL** |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| 0.02 | report only | report only |"), std::string::npos) << md;
  EXPECT_NE(md.find("**FAIL**: 2 checks, 1 PASS, 1 FAIL; 1 more value reported only."),
            std::string::npos);
  EXPECT_NE(md.find("0123abc"), std::string::npos);
  EXPECT_NE(md.find("2026-01-01 00:00:00 UTC"), std::string::npos);
  EXPECT_NE(md.find("![speed](speed.png)"), std::string::npos);
  EXPECT_NE(md.find("*No plot: plots skipped.*"), std::string::npos);  // no image of a missing plot
  EXPECT_EQ(md.find("![profile]"), std::string::npos);
  EXPECT_NE(
      md.find(
          "| jet_u400_L20 | jet_plate.toml |  | **exit 3** | 12 s | [runs/jet_u400_L20/run.log]"),
      std::string::npos)
      << md;
  EXPECT_NE(md.find("2 min 05 s"), std::string::npos);
}

TEST(ValidateReport, ExitStatusIsOneWhenACheckFails) {
  EXPECT_EQ(exit_status(sample_report(Outcome::fail).checks), gannet::kExitFailure);
  EXPECT_EQ(exit_status(sample_report(Outcome::pass).checks), gannet::kExitSuccess);
  // A value that is only reported never fails the validation.
  EXPECT_EQ(exit_status(sample_report(Outcome::info).checks), gannet::kExitSuccess);
  // A check that could not be measured (a failed run) is a FAIL.
  const Check missing =
      not_measured("speed", "plateau", "½ ρ u0²", "run jet failed: exit 3", "within 3%");
  EXPECT_EQ(missing.outcome, Outcome::fail);
  EXPECT_EQ(exit_status({missing}), gannet::kExitFailure);
  EXPECT_EQ(report_markdown(sample_report(Outcome::pass)).find("**FAIL**"), std::string::npos);
}

// ---------------------------------------------------------------------------------------------
// Studies and the command line

TEST(ValidateStudies, SelectionKeepsReportOrderAndQuickDropsSimilarityBirdsAndTheGate) {
  EXPECT_EQ(select_studies({}, false),
            (std::vector<std::string>{"speed", "similarity", "convergence", "profile", "birds",
                                      "symmetry", "dam_break", "gate", "piston"}));
  EXPECT_EQ(select_studies({}, true),
            (std::vector<std::string>{"speed", "convergence", "profile", "symmetry", "dam_break",
                                      "piston"}));
  EXPECT_EQ(select_studies({"profile", "speed"}, false),
            (std::vector<std::string>{"speed", "profile"}));
  EXPECT_EQ(select_studies({"birds"}, true), (std::vector<std::string>{"birds"}));  // named: run
  EXPECT_EQ(select_studies({"gate", "profile"}, true),
            (std::vector<std::string>{"profile", "gate"}));
  EXPECT_THROW(select_studies({"speed", "sped"}, false), gannet::InputError);
}

TEST(ValidateStudies, MirrorOverridesFlipTheBodiesAcrossX) {
  gannet::cases::CaseDef def;
  gannet::cases::BodyDef jet;
  jet.name = "jet";
  jet.center = {0.0, 0.101};
  jet.velocity = {0.0, -10.0};
  gannet::cases::BodyDef bird;
  bird.name = "bird";
  bird.shape = "bird_hemi";
  bird.tip = {0.02, 0.015};
  bird.direction = {0.6, -0.8};
  bird.velocity = {60.0, -80.0};
  def.bodies = {jet, bird};
  EXPECT_EQ(
      mirror_overrides(def),
      (std::vector<std::string>{"body.jet.center=[0,0.101]", "body.jet.velocity=[0,-10]",
                                "body.bird.tip=[-0.02,0.015]", "body.bird.direction=[-0.6,-0.8]",
                                "body.bird.velocity=[-60,-80]"}));
}

class ValidateCli : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    dir_ = fs::temp_directory_path() /
           fmt::format("gannet_test_validate_{}_{}", test, std::random_device{}());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// `gannet ARGS` in the test's folder: its exit code and its output.
  std::pair<int, std::string> gannet(const std::string& args) const {
    const fs::path log = dir_ / "output.txt";
    const std::string command = fmt::format("cd '{}' && '{}' {} > '{}' 2>&1", dir_.string(),
                                            GANNET_BINARY, args, log.string());
    const int status = std::system(command.c_str());
    std::ostringstream text;
    text << std::ifstream(log).rdbuf();
    return {status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1, text.str()};
  }

  fs::path dir_;
};

TEST_F(ValidateCli, UnknownStudyExitsWith2AndListsTheStudies) {
  const auto [code, output] = gannet("validate speed nosuchstudy --out v");
  EXPECT_EQ(code, 2) << output;
  EXPECT_NE(output.find("unknown study 'nosuchstudy'"), std::string::npos) << output;
  EXPECT_NE(
      output.find("speed, similarity, convergence, profile, birds, symmetry, dam_break, gate"),
      std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / "v"));  // nothing is run or written
}

TEST_F(ValidateCli, UnwritableOutExitsWith2) {
  std::ofstream(dir_ / "afile") << "not a folder\n";
  const auto [code, output] = gannet("validate profile --out afile/v");
  EXPECT_EQ(code, 2) << output;
  EXPECT_NE(output.find("afile/v"), std::string::npos) << output;
}

TEST_F(ValidateCli, BadJobsExitsWith2AndHelpExitsWith0) {
  EXPECT_EQ(gannet("validate --jobs 0").first, 2);
  const auto [code, output] = gannet("validate --help");
  EXPECT_EQ(code, 0);
  EXPECT_NE(output.find("--quick"), std::string::npos);
  EXPECT_NE(output.find("birds"), std::string::npos);
  EXPECT_NE(output.find("gate"), std::string::npos);
}

TEST(ValidateEndToEnd, FailedAndCrashedRunsAreFailsInTheReport) {
  // validate() with a stand-in for gannet that fails at once: every run exits 3 or crashes, and
  // validate still writes report.md, marks the runs and their checks FAIL with the log's path,
  // and returns 1. No plots: GANNET_PYTHON names no program, so they are skipped, and said so.
  const fs::path dir = fs::temp_directory_path() /
                       fmt::format("gannet_test_validate_e2e_{}", std::random_device{}());
  fs::create_directories(dir);
  ASSERT_EQ(::setenv("GANNET_PYTHON", (dir / "no_python3").c_str(), 1), 0);
  for (const auto& [name, body] :
       {std::pair<std::string, std::string>{"exit3", "echo 'gannet: numerical failure'; exit 3"},
        {"crash", "kill -SEGV $$"}}) {
    const fs::path fake = dir / (name + ".sh");
    std::ofstream(fake) << "#!/bin/sh\n" << body << "\n";
    fs::permissions(fake, fs::perms::owner_all);
    ValidateOptions o;
    o.studies = {"profile", "birds", "gate"};
    o.out_dir = dir / name;
    o.jobs = 2;
    o.program = fake.string();
    o.command = "gannet validate profile birds gate";
    EXPECT_EQ(validate(o), gannet::kExitFailure);
    std::ostringstream text;
    text << std::ifstream(dir / name / "report.md").rdbuf();
    const std::string md = text.str();
    const std::string status = name == "exit3" ? "exit 3" : "killed by signal 11";
    EXPECT_NE(
        md.find(fmt::format("| bookkeeping | run bird_plate_hemi completes | exit 0 | {}", status)),
        std::string::npos)
        << md;
    EXPECT_NE(md.find("see runs/bird_plate_hemi/run.log | exit 0 | **FAIL** |"), std::string::npos)
        << md;
    // The profile is checked on the long jet, with free slip and with no slip.
    for (const char* wall : {"free slip", "no slip"})
      EXPECT_NE(
          md.find(fmt::format("{} | exact steady planar jet (planar_jet_pressure_profile.csv) | "
                              "not measured: run long_jet_u10_L20{} failed",
                              wall, std::string(wall) == "free slip" ? "_free_slip" : "")),
          std::string::npos)
          << md;
    EXPECT_TRUE(fs::exists(dir / name / "profile_no_slip.csv"));
    EXPECT_NE(md.find("**skipped**: no python3 with matplotlib"), std::string::npos) << md;
    EXPECT_EQ(md.find("| PASS |"), std::string::npos) << md;
    // The CSVs are written all the same, and each run has its log.
    EXPECT_TRUE(fs::exists(dir / name / "birds.csv"));
    EXPECT_NE(md.find("| gate | peak horizontal tip displacement |"), std::string::npos) << md;
    EXPECT_NE(md.find("not measured: run gate_dam_break failed"), std::string::npos) << md;
    EXPECT_TRUE(fs::exists(dir / name / "gate.csv"));  // the reference series at least
    EXPECT_TRUE(fs::exists(dir / name / "runs" / "long_jet_u10_L20" / "run.log"));
  }
  ::unsetenv("GANNET_PYTHON");
  fs::remove_all(dir);
}

}  // namespace
