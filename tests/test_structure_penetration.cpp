// Penetration recovery: a particle whose move crosses a target's wall goes back to the
// fluid side, `clearance` off the wall; the others are left exactly where they are.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "structure/rigid_leading_edge.hpp"
#include "structure/rigid_plate.hpp"

using gannet::Vec2;
using namespace gannet::structure;

TEST(PenetrationRecovery, PlatePutsACrossingParticleBackAboveWhereItCrossed) {
  RigidPlateDef def;
  def.start = {-0.1, 0.0}, def.end = {0.1, 0.0},
  def.node_spacing = 0.001;  // fluid above (left of start -> end)
  const RigidPlate plate(def);
  const double clearance = 2.5e-4;  // m
  // 0: crosses at x = 0.02; 1: stays above; 2: passes beside the plate's end; 3: crosses upward.
  const std::vector<double> x0{0.01, 0.0, 0.11, 0.05}, y0{0.001, 0.001, 0.001, -0.001};
  std::vector<double> x{0.03, 0.0, 0.12, 0.05}, y{-0.001, 0.0005, -0.001, 0.001};
  EXPECT_EQ(plate.recover_penetration(x0, y0, x, y, clearance), 2u);
  EXPECT_NEAR(x[0], 0.02, 1e-12);
  EXPECT_NEAR(y[0], clearance, 1e-12);
  EXPECT_EQ(x[1], 0.0);
  EXPECT_EQ(y[1], 0.0005);
  EXPECT_EQ(x[2], 0.12);
  EXPECT_EQ(y[2], -0.001);
  EXPECT_NEAR(x[3], 0.05, 1e-12);
  EXPECT_NEAR(y[3], -clearance, 1e-12);  // it came from below: back below
}

TEST(PenetrationRecovery, LeadingEdgePushesAParticleInsideOutToTheClearance) {
  RigidLeadingEdgeDef def;
  def.nose_control_points = {{-0.040, -0.100}, {0.0, 0.100}, {0.040, -0.100}};
  def.straight_points = {{0.0, -0.300}};
  def.node_spacing = 0.002;
  const RigidLeadingEdge le(def);
  const double clearance = 5e-4;  // m
  const std::vector<double> x0{0.0, 0.0, 0.03}, y0{0.002, -0.05, 0.0};
  std::vector<double> x{0.0, 0.01, 0.03}, y{-0.003, -0.05, 0.0};  // in, in, out
  EXPECT_EQ(le.recover_penetration(x0, y0, x, y, clearance), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_FALSE(le.inside({x[i], y[i]})) << i;
    EXPECT_NEAR(le.distance({x[i], y[i]}), clearance, 1e-9) << i;
  }
  EXPECT_NEAR(x[0], 0.0, 1e-9);  // below the symmetric apex: straight back up
  EXPECT_EQ(x[2], 0.03);
  EXPECT_EQ(y[2], 0.0);
}
