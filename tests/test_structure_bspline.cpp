// BSpline: de Boor evaluation, derivatives, arc length and arc-length sampling, against exact
// geometry (polylines, a straight line, the nose of docs/validation.md whose radius is 8 mm).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "structure/bspline.hpp"

using gannet::Vec2;
using gannet::structure::BSpline;

namespace {
// docs/validation.md, the pseudo leading edge: A = (-40, -100), B = (0, 100), C = (40, -100) mm.
BSpline nose() {
  return BSpline({{-0.040, -0.100}, {0.0, 0.100}, {0.040, -0.100}}, 2);
}
BSpline cubic() {
  return BSpline({{0.0, 0.0}, {0.1, 0.3}, {0.4, 0.35}, {0.5, 0.1}, {0.8, -0.2}, {1.0, 0.0}}, 3);
}
}  // namespace

TEST(BSpline, DegreeOneIsThePolyline) {
  // Exact: 2 spans, knots {0, 0, 0.5, 1, 1}; each span maps linearly onto its segment.
  const BSpline s({{0.0, 0.0}, {1.0, 0.0}, {1.0, 2.0}}, 1);
  EXPECT_NEAR(s.point(0.25).x, 0.5, 1e-15);
  EXPECT_NEAR(s.point(0.25).y, 0.0, 1e-15);
  EXPECT_NEAR(s.point(0.5).x, 1.0, 1e-15);
  EXPECT_NEAR(s.point(0.75).x, 1.0, 1e-15);
  EXPECT_NEAR(s.point(0.75).y, 1.0, 1e-15);
  EXPECT_NEAR(s.length(), 3.0, 3e-12);  // 1 + 2 m, 1e-12 relative
}

TEST(BSpline, NoseApexAndRadius) {
  const BSpline s = nose();
  const Vec2 apex = s.point(0.5);
  EXPECT_NEAR(apex.x, 0.0, 1e-15);
  EXPECT_NEAR(apex.y, 0.0, 1e-15);
  EXPECT_NEAR(s.derivative(0.5).y, 0.0, 1e-15);  // horizontal tangent
  // Exact: C' = C - A = (80, 0) mm, C'' = 2 (A - 2B + C) = (0, -800) mm, so R = 80^3 / (80 * 800) =
  // 8 mm.
  const double k = s.curvature(0.5);
  EXPECT_LT(k, 0.0);  // it turns clockwise, left to right over the top
  EXPECT_NEAR(1.0 / std::abs(k), 0.008, 0.008 * 1e-9);
}

TEST(BSpline, EndsAreTheFirstAndLastControlPoints) {
  for (const BSpline& s : {nose(), cubic()}) {
    const auto& p = s.control_points();
    EXPECT_NEAR(s.point(0.0).x, p.front().x, 1e-15);
    EXPECT_NEAR(s.point(0.0).y, p.front().y, 1e-15);
    EXPECT_NEAR(s.point(1.0).x, p.back().x, 1e-15);
    EXPECT_NEAR(s.point(1.0).y, p.back().y, 1e-15);
  }
}

TEST(BSpline, DerivativesMatchFiniteDifferences) {
  // Central differences with h = 1e-5 err by O(h^2 |C'''|) ~ 1e-9: well inside 1e-6 relative.
  const BSpline s = cubic();
  const double h = 1e-5;
  for (double u : {0.05, 0.2, 0.37, 0.5, 0.61, 0.9}) {
    for (int order : {1, 2}) {
      const Vec2 fd = order == 1 ? (0.5 / h) * (s.point(u + h) - s.point(u - h))
                                 : (0.5 / h) * (s.derivative(u + h, 1) - s.derivative(u - h, 1));
      const Vec2 d = s.derivative(u, order);
      const double scale = std::max(1.0, std::hypot(d.x, d.y));
      EXPECT_NEAR(d.x, fd.x, 1e-6 * scale) << "u = " << u << ", order " << order;
      EXPECT_NEAR(d.y, fd.y, 1e-6 * scale) << "u = " << u << ", order " << order;
    }
  }
  EXPECT_NEAR(s.derivative(0.3, 4).x, 0.0, 0.0);  // above the degree: zero
}

TEST(BSpline, StraightSplineLengthIsTheDistance) {
  // Collinear, unevenly spaced control points from (0, 0) to (0.9, 1.2): length 1.5 m exactly.
  const BSpline s({{0.0, 0.0}, {0.1, 0.4 / 3.0}, {0.6, 0.8}, {0.9, 1.2}}, 2);
  EXPECT_NEAR(s.length(), 1.5, 1.5e-12);
}

TEST(BSpline, ArcLengthSamplingIsEven) {
  const BSpline s = nose();
  const double spacing = 0.001;
  const std::vector<double> us = s.parameters_at_arc_length(spacing);
  const double n = std::round(s.length() / spacing);
  ASSERT_EQ(us.size(), static_cast<std::size_t>(n) + 1);
  EXPECT_EQ(us.front(), 0.0);
  EXPECT_EQ(us.back(), 1.0);
  double lo = 1e9, hi = 0.0;
  for (std::size_t i = 0; i + 1 < us.size(); ++i) {
    EXPECT_NEAR(s.length(us[i], us[i + 1]), s.length() / n,
                1e-10);  // arcs equal to the Newton tolerance
    const double chord = std::hypot(s.point(us[i + 1]).x - s.point(us[i]).x,
                                    s.point(us[i + 1]).y - s.point(us[i]).y);
    lo = std::min(lo, chord), hi = std::max(hi, chord);
  }
  // Chords differ from equal arcs by s^2/(24 R^2) < 0.1% at the 8 mm nose: 1% asked.
  EXPECT_LT(hi / lo - 1.0, 0.01);
}

TEST(BSpline, RejectsBadInput) {
  EXPECT_THROW(BSpline({{0.0, 0.0}, {1.0, 0.0}}, 0), std::invalid_argument);
  EXPECT_THROW(BSpline({{0.0, 0.0}, {1.0, 0.0}}, 2), std::invalid_argument);
  EXPECT_THROW(nose().parameters_at_arc_length(0.0), std::invalid_argument);
}
