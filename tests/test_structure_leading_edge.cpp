// RigidLeadingEdge: the pseudo leading edge of docs/validation.md (nose A, B, C; straight C -> D ->
// A).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "structure/rigid_leading_edge.hpp"

using gannet::Vec2;
using gannet::structure::RigidLeadingEdge;
using gannet::structure::RigidLeadingEdgeDef;

namespace {
RigidLeadingEdgeDef reference_def(double spacing = 0.001) {
  RigidLeadingEdgeDef def;
  def.name = "le";
  def.nose_control_points = {{-0.040, -0.100}, {0.0, 0.100}, {0.040, -0.100}};  // A, B, C
  def.degree = 2;
  def.straight_points = {{0.0, -0.300}};  // D
  def.node_spacing = spacing;
  return def;
}
double brute_distance(const gannet::structure::WallGeometry& w, Vec2 p) {
  double d = 1e300;
  for (std::size_t i = 0; i < w.x.size(); ++i) {
    const std::size_t j = (i + 1) % w.x.size();
    d = std::min(d, gannet::distance_to_segment(p, {w.x[i], w.y[i]}, {w.x[j], w.y[j]}));
  }
  return d;
}
}  // namespace

TEST(RigidLeadingEdge, NodesFollowTheOutline) {
  const RigidLeadingEdge le(reference_def());
  const auto w = le.wall();
  ASSERT_TRUE(w.closed);
  const double perimeter = le.nose().length() + std::hypot(0.04, 0.2) * 2.0;  // nose + CD + DA
  EXPECT_NEAR(static_cast<double>(w.x.size()), perimeter / 0.001, 2.0);
  // A node exactly at the apex (0, 0).
  bool apex = false;
  for (std::size_t i = 0; i < w.x.size(); ++i)
    apex = apex || (std::abs(w.x[i]) <= 1e-12 && std::abs(w.y[i]) <= 1e-12);
  EXPECT_TRUE(apex);
  EXPECT_NEAR(le.apex().x, 0.0, 1e-12);
  EXPECT_NEAR(le.apex().y, 0.0, 1e-12);
  double area = 0.0;
  for (std::size_t i = 0; i < w.x.size(); ++i) {
    const std::size_t j = (i + 1) % w.x.size();
    const double d = std::hypot(w.x[j] - w.x[i], w.y[j] - w.y[i]);
    EXPECT_GE(d, 0.5 * 0.001) << "segment " << i;
    EXPECT_LE(d, 1.5 * 0.001) << "segment " << i;
    area += 0.5 * (w.x[i] * w.y[j] - w.x[j] * w.y[i]);
    EXPECT_EQ(w.vx[i], 0.0);
    EXPECT_EQ(w.vy[i], 0.0);
  }
  EXPECT_LT(area, 0.0);  // clockwise: the fluid outside is on the left of each a -> b
}

TEST(RigidLeadingEdge, GeometricQueries) {
  const RigidLeadingEdge le(reference_def());
  // 10 mm above the apex node: the nearest wall point is the apex node itself, so the exact
  // answer is 0.010 m. Distances are computed in double; 1e-6 leaves room for the single-
  // precision Box2D tree that picks the candidates (float AABBs, ~1e-7 relative).
  EXPECT_NEAR(le.distance({0.0, 0.010}), 0.010, 1e-6);
  EXPECT_TRUE(le.inside({0.0, -0.1}));
  EXPECT_FALSE(le.inside({0.0, 0.01}));
  EXPECT_FALSE(le.inside({0.5, -0.1}));
  // The tree search finds the same nearest segment as a brute-force scan.
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> ux(-0.1, 0.1), uy(-0.35, 0.05);
  const auto w = le.wall();
  for (int i = 0; i < 500; ++i) {
    const Vec2 p{ux(rng), uy(rng)};
    EXPECT_NEAR(le.distance(p), brute_distance(w, p), 1e-15) << p.x << ", " << p.y;
  }
}

TEST(RigidLeadingEdge, PushOut) {
  const RigidLeadingEdge le(reference_def());
  // 1 mm under the apex, on the symmetry axis: equidistant from both apex segments, it goes out
  // along the axis to 1e-4 m above the apex node.
  const Vec2 q = le.push_out({0.0, -0.001}, 1e-4);
  EXPECT_NEAR(q.x, 0.0, 1e-6);
  EXPECT_NEAR(q.y, 1e-4, 1e-6);
  EXPECT_FALSE(le.inside(q));
  EXPECT_NEAR(le.distance(q), 1e-4, 1e-12);
  // Inside under the middle of the straight side D -> A: out along its normal, at 1e-4 m.
  const Vec2 mid{-0.020, -0.200};
  const Vec2 n{-0.2 / std::hypot(0.04, 0.2),
               -0.04 / std::hypot(0.04, 0.2)};  // outward normal of D -> A
  const Vec2 r = le.push_out(mid - 0.002 * n, 1e-4);
  EXPECT_FALSE(le.inside(r));
  EXPECT_NEAR(le.distance(r), 1e-4, 1e-12);
  EXPECT_NEAR(r.x, mid.x + 1e-4 * n.x, 1e-12);
  EXPECT_NEAR(r.y, mid.y + 1e-4 * n.y, 1e-12);
  // Already outside and farther than the clearance: unchanged.
  const Vec2 far = le.push_out({0.0, 0.05}, 1e-4);
  EXPECT_EQ(far.x, 0.0);
  EXPECT_EQ(far.y, 0.05);
}

TEST(RigidLeadingEdge, LoadsSum) {
  RigidLeadingEdge le(reference_def());
  const auto w = le.wall();
  const std::size_t n = w.x.size();
  // Exact: fx = 1, fy = 2 N/m at each node; the moment about the apex (0, 0) is sum(2 x - y).
  std::vector<double> fx(n, 1.0), fy(n, 2.0);
  double moment = 0.0;
  for (std::size_t i = 0; i < n; ++i) moment += 2.0 * w.x[i] - w.y[i];
  le.set_loads(fx, fy);
  const auto rep = le.report();
  ASSERT_EQ(rep.size(), 2u);
  EXPECT_EQ(rep[0].key, "fx");
  EXPECT_EQ(rep[1].key, "fy");
  EXPECT_NEAR(rep[0].value, static_cast<double>(n), 1e-9);
  EXPECT_NEAR(rep[1].value, 2.0 * static_cast<double>(n), 1e-9);
  EXPECT_NEAR(le.moment(), moment, 1e-12);
  EXPECT_THROW(le.set_loads(std::vector<double>(n - 1, 0.0), fy), std::invalid_argument);
}

TEST(RigidLeadingEdge, RejectsBadInput) {
  // 0.05 mm is 0.005 Box2D units = b2_linearSlop: below 2 b2_linearSlop.
  EXPECT_THROW(RigidLeadingEdge(reference_def(5e-5)), std::invalid_argument);
  EXPECT_THROW(RigidLeadingEdge(reference_def(0.0)), std::invalid_argument);
  RigidLeadingEdgeDef few = reference_def();
  few.nose_control_points.resize(2);
  EXPECT_THROW(RigidLeadingEdge{few}, std::invalid_argument);
}
