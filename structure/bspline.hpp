#pragma once
// A clamped (open uniform) B-spline curve in 2D, evaluated by de Boor's algorithm.
// Parameter domain [0, 1]; the curve starts at the first control point and ends at the last.

#include <vector>

#include "common/vec2.hpp"

namespace gannet::structure {

class BSpline {
 public:
  /// @pre degree >= 1 and control_points.size() >= degree + 1 (else std::invalid_argument); points
  /// in m.
  BSpline(std::vector<Vec2> control_points, int degree);

  /// The degree p (>= 1).
  int degree() const { return degree_; }
  /// The control points, m.
  const std::vector<Vec2>& control_points() const { return points_; }
  /// The knot vector: p+1 zeros, uniform interior knots, p+1 ones (dimensionless).
  const std::vector<double>& knots() const { return knots_; }

  /// The curve point at parameter u in [0, 1] (clamped to it), m.
  Vec2 point(double u) const;
  /// The order-th derivative d^k C/du^k at u in [0, 1], m; @pre order >= 0 (0 gives point()); zero
  /// above p.
  Vec2 derivative(double u, int order = 1) const;
  /// Signed curvature at u, 1/m: positive where the curve turns left (counter-clockwise).
  double curvature(double u) const;
  /// The whole curve's arc length, m (adaptive Gauss-Legendre per knot span, 1e-12 relative).
  double length() const;
  /// Arc length from parameter u0 to u1 (u0 <= u1, both in [0, 1]), m.
  double length(double u0, double u1) const;
  /// Parameters of n+1 points (ends included) evenly spaced in arc length, n = max(1,
  /// round(length/spacing)); spacing m > 0.
  std::vector<double> parameters_at_arc_length(double spacing) const;
  /// As above on the sub-arc [u0, u1] (0 <= u0 < u1 <= 1): the first is u0, the last u1; spacing m
  /// > 0.
  std::vector<double> parameters_at_arc_length(double spacing, double u0, double u1) const;
  /// The parameter u in [u0, 1] at arc length s (m, >= 0) from u0, by safeguarded Newton.
  double parameter_at(double u0, double s) const;

 private:
  int degree_;
  std::vector<Vec2> points_;
  std::vector<double> knots_;
  // derivs_[k]: control points of the k-th derivative curve (degree p-k, knots knots_[k .. end-k]).
  std::vector<std::vector<Vec2>> derivs_;
};

}  // namespace gannet::structure
