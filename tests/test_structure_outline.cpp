// The outline every target and the case reader share (structure/outline.hpp): inside, nearest
// point and push-out on hand-made polygons whose answers are known exactly.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "structure/outline.hpp"

using gannet::Vec2;
using gannet::structure::Outline;

namespace {

/// The square [0, 1]^2, clockwise from (0, 0): its normals point outwards.
Outline square() {
  return Outline({{0.0, 0.0}, {0.0, 1.0}, {1.0, 1.0}, {1.0, 0.0}}, true);
}

}  // namespace

TEST(Outline, InsideIsHalfOpenSoARayThroughACornerCountsOnce) {
  const Outline diamond({{0.0, -1.0}, {-1.0, 0.0}, {0.0, 1.0}, {1.0, 0.0}}, true);
  EXPECT_TRUE(diamond.contains({0.0, 0.0}));
  EXPECT_TRUE(diamond.contains({-0.5, 0.0}));  // level with the corners (-1, 0) and (1, 0)
  EXPECT_FALSE(diamond.contains({-1.5, 0.0}));
  EXPECT_FALSE(diamond.contains({1.5, 0.0}));
  EXPECT_FALSE(diamond.contains({0.0, 1.5}));
  EXPECT_FALSE(Outline({{0.0, 0.0}, {1.0, 0.0}}, false).contains({0.5, 0.0}));  // open: no inside
}

TEST(Outline, NearestPointAndDistance) {
  const Outline s = square();
  const Outline::Nearest n = s.nearest({0.5, 1.25});
  EXPECT_EQ(n.segment, 1u);  // (0, 1) -> (1, 1)
  EXPECT_DOUBLE_EQ(n.distance, 0.25);
  EXPECT_DOUBLE_EQ(n.point.x, 0.5);
  EXPECT_DOUBLE_EQ(n.point.y, 1.0);
  EXPECT_DOUBLE_EQ(s.distance({2.0, 2.0}), std::sqrt(2.0));  // to the corner (1, 1)
  // Of two equally near segments, the first.
  EXPECT_EQ(s.nearest({-0.5, -0.5}).segment, 0u);
}

TEST(Outline, NormalsOfAClockwiseOutlinePointOut) {
  const Outline s = square();
  EXPECT_DOUBLE_EQ(s.normal(0).x, -1.0);  // the left side
  EXPECT_DOUBLE_EQ(s.normal(1).y, 1.0);   // the top
  EXPECT_LT(s.signed_area(), 0.0);
  EXPECT_DOUBLE_EQ(s.signed_area(), -1.0);
}

TEST(Outline, PushOutGoesToTheClearanceOffTheNearestSide) {
  const Outline s = square();
  const Vec2 q = s.push_out({0.9, 0.5}, 0.01);  // nearest the right side
  EXPECT_NEAR(q.x, 1.01, 1e-15);
  EXPECT_NEAR(q.y, 0.5, 1e-15);
  // Outside and far enough: unchanged; outside but too near: out to the clearance.
  EXPECT_EQ(s.push_out({1.5, 0.5}, 0.01).x, 1.5);
  EXPECT_NEAR(s.push_out({1.005, 0.5}, 0.01).x, 1.01, 1e-15);
}

TEST(Outline, PushOutOfACornerTieGoesAlongTheBisector) {
  // (0.9, 0.9) is as near the top as the right side: out along the bisector of the corner
  // (1, 1), at the clearance from it, not along either side's normal.
  const Vec2 q = square().push_out({0.9, 0.9}, 0.01);
  EXPECT_NEAR(q.x, 1.0 + 0.01 / std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(q.y, 1.0 + 0.01 / std::sqrt(2.0), 1e-15);
}

TEST(Outline, PushOutInsideMovesOnlyThePointsInside) {
  std::vector<double> x{0.5, 2.0, 0.1}, y{0.6, 2.0, 0.5};
  EXPECT_EQ(square().push_out_inside(x, y, 0.01), 2u);
  EXPECT_NEAR(x[0], 0.5, 1e-15);  // nearest the top
  EXPECT_NEAR(y[0], 1.01, 1e-15);
  EXPECT_EQ(x[1], 2.0);
  EXPECT_NEAR(x[2], -0.01, 1e-15);  // nearest the left side
}

TEST(Outline, SelfIntersectionFindsCrossingEdges) {
  EXPECT_FALSE(square().self_intersection().has_value());
  const Outline bow({{0.0, 0.0}, {1.0, 1.0}, {1.0, 0.0}, {0.0, 1.0}}, true);  // a bow tie
  const auto cross = bow.self_intersection();
  ASSERT_TRUE(cross.has_value());
  EXPECT_EQ(cross->first, 0u);
  EXPECT_EQ(cross->second, 2u);
}
