// The run summary of gannet sweep on a synthetic history with known answers.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "postproc/run_summary.hpp"

namespace {

using namespace gannet::postproc;

/// Steps of 1 ms to 12 ms. A body of area 0.01 m² at 10 m/s downwards (rho = 1000: momentum
/// 100 N s/m) whose momentum falls by 4 N s/m per step; first contact at 2 ms, a spike of 3e5 Pa
/// at 3 ms, then 5e4 Pa; the plate takes fx = 1 N/m and fy = -4000 N/m at every step.
Table synthetic_history() {
  std::string csv = "step,t,fragments,area,momentum_x,momentum_y,apex.p,plate.fx,plate.fy\n";
  for (int k = 0; k <= 12; ++k) {
    const double t = 1e-3 * k;
    const double p = k < 2 ? 0.0 : (k == 3 ? 3e5 : 5e4);
    const double fy = k >= 1 ? -4000.0 : 0.0;  // N/m over 12 steps of 1 ms: -48 N s/m
    csv += std::to_string(k) + "," + std::to_string(t) + "," + (k < 8 ? "1" : "2") + ",0.01,0," +
           std::to_string(-100.0 + 4.0 * k) + "," + std::to_string(p) + ",1," + std::to_string(fy) +
           "\n";
  }
  return parse_table(csv, "synthetic");
}

TEST(RunSummary, PeakPlateauImpulseAndBalance) {
  SummaryInputs in;
  in.probes = {"apex"};
  in.targets = {"plate"};
  in.direction = {0.0, -1.0};
  in.speed = 10.0;
  in.density = 1000.0;
  in.extent = 0.1;
  in.plateau_from = 0.3, in.plateau_to = 0.7;  // [2 + 3, 2 + 7] ms
  const RunSummary s = summarize_run(synthetic_history(), in);
  EXPECT_DOUBLE_EQ(s.speed, 10.0);
  EXPECT_NEAR(s.end_time, 12e-3, 1e-12);
  EXPECT_EQ(s.steps, 12.0);
  EXPECT_EQ(s.fragments, 2.0);
  ASSERT_EQ(s.probes.size(), 1u);
  EXPECT_NEAR(s.probes[0].first_contact_t, 2e-3, 1e-12);
  EXPECT_DOUBLE_EQ(s.probes[0].peak_p, 3e5);
  EXPECT_NEAR(s.probes[0].peak_t, 3e-3, 1e-12);
  // Reference: the pressure is 5e4 Pa throughout [5, 9] ms.
  EXPECT_NEAR(s.probes[0].plateau_p, 5e4, 1e-6);
  ASSERT_EQ(s.targets.size(), 1u);
  // Reference: 12 steps of 1 ms at 1 N/m and -4000 N/m.
  EXPECT_NEAR(s.targets[0].impulse_x, 12e-3, 1e-12);
  EXPECT_NEAR(s.targets[0].impulse_y, -48.0, 1e-9);
  // Reference: (48 along -y taken by the plate + 52 left in the fluid) / 100.
  EXPECT_NEAR(s.momentum_balance, 1.0, 1e-12);

  const auto columns = summary_columns(s);
  ASSERT_EQ(columns.size(), 4u + 4u + 2u + 1u);
  EXPECT_EQ(columns[0].first, "speed");
  EXPECT_EQ(columns[5].first, "apex.peak_p");
  EXPECT_EQ(columns[7].first, "apex.plateau_p");
  EXPECT_EQ(columns[9].first, "plate.impulse_y");
  EXPECT_EQ(columns.back().first, "momentum_balance");
}

TEST(RunSummary, NoPlateauWhenTheRunEndsFirstAndNoBalanceAtRest) {
  SummaryInputs in;
  in.probes = {"apex"};
  in.targets = {"plate"};
  in.speed = 10.0, in.density = 1000.0;
  in.extent = 0.2;  // T = 20 ms: the window [8, 16] ms outlasts the run
  EXPECT_TRUE(std::isnan(summarize_run(synthetic_history(), in).probes[0].plateau_p));
  in.speed = 0.0;  // a body at rest: no window, no balance
  const RunSummary s = summarize_run(synthetic_history(), in);
  EXPECT_TRUE(std::isnan(s.probes[0].plateau_p));
  EXPECT_TRUE(std::isnan(s.momentum_balance));
  in.probes = {"nope"};
  EXPECT_THROW(summarize_run(synthetic_history(), in), std::out_of_range);
}

}  // namespace
