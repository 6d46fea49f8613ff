// The rigid circle (structure/rigid_circle.hpp): its wall on the circle, clockwise and exactly
// mirror-symmetric, and a point that got inside pushed back out.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "structure/rigid_circle.hpp"

using gannet::Vec2;
using namespace gannet::structure;

namespace {

RigidCircleDef cylinder() {
  RigidCircleDef def;
  def.center = {0.0, -0.02};
  def.radius = 0.02;
  def.node_spacing = 1e-3;
  return def;
}

}  // namespace

TEST(RigidCircle, WallNodesLieOnTheCircleClockwiseFromTheTop) {
  const RigidCircle c(cylinder());
  const WallGeometry w = c.wall();
  // N = 2 round(pi R / spacing) = 2 round(62.83) = 126 nodes, their spacing 2 pi R / N.
  ASSERT_EQ(w.x.size(), 126u);
  EXPECT_TRUE(w.closed);
  for (std::size_t i = 0; i < w.x.size(); ++i)
    EXPECT_NEAR(std::hypot(w.x[i] - 0.0, w.y[i] + 0.02), 0.02, 1e-15) << i;  // round-off
  EXPECT_EQ(w.x[0], 0.0);                                                    // the top, on the axis
  EXPECT_NEAR(w.y[0], 0.0, 1e-17);
  EXPECT_LT(c.outline().signed_area(), 0.0);  // clockwise: the fluid outside is on the left
  // The polygon's area, N/2 R^2 sin(2 pi/N), within 1e-12 relative.
  const double exact = 0.5 * 126 * 0.02 * 0.02 * std::sin(2.0 * std::numbers::pi / 126);
  EXPECT_NEAR(-c.outline().signed_area(), exact, 1e-12 * exact);
}

TEST(RigidCircle, WallIsMirrorSymmetricToTheLastBit) {
  const WallGeometry w = RigidCircle(cylinder()).wall();
  const std::size_t n = w.x.size();
  for (std::size_t k = 1; k < n; ++k) {
    EXPECT_EQ(w.x[n - k], -w.x[k]) << k;
    EXPECT_EQ(w.y[n - k], w.y[k]) << k;
  }
}

TEST(RigidCircle, PushesAPointInsideBackOutToTheClearance) {
  const RigidCircle c(cylinder());
  const double clearance = 2.5e-4;  // m
  const std::vector<double> x0{0.0, 0.0}, y0{0.001, 0.05};
  std::vector<double> x{0.0005, 0.0}, y{-0.002, 0.05};  // inside, far outside
  EXPECT_EQ(c.recover_penetration(x0, y0, x, y, clearance), 1u);
  EXPECT_FALSE(c.outline().contains({x[0], y[0]}));
  EXPECT_NEAR(c.outline().distance({x[0], y[0]}), clearance, 1e-12);
  EXPECT_EQ(x[1], 0.0);
  EXPECT_EQ(y[1], 0.05);
}

TEST(RigidCircle, ReportsTheTotalForce) {
  RigidCircle c(cylinder());
  const std::size_t n = c.wall().x.size();
  c.set_loads(std::vector<double>(n, 1.0), std::vector<double>(n, -2.0));  // N/m per node
  EXPECT_DOUBLE_EQ(c.force().x, 126.0);
  EXPECT_DOUBLE_EQ(c.force().y, -252.0);
}

TEST(RigidCircle, BadDefinitionsNameTheField) {
  for (auto [field, spoil] : std::vector<std::pair<std::string, void (*)(RigidCircleDef&)>>{
           {"radius", [](RigidCircleDef& d) { d.radius = 0.0; }},
           {"node_spacing", [](RigidCircleDef& d) { d.node_spacing = 0.03; }},
           {"center", [](RigidCircleDef& d) { d.center.x = NAN; }}}) {
    RigidCircleDef def = cylinder();
    spoil(def);
    const auto problem = check(def);
    ASSERT_TRUE(problem.has_value()) << field;
    EXPECT_EQ(problem->field, field);
    EXPECT_THROW(RigidCircle{def}, std::invalid_argument) << field;
  }
}
