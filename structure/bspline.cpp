#include "structure/bspline.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace gannet::structure {
namespace {

// de Boor's algorithm for a degree-q curve with control points P[0..n) and knots t[0..n+q].
Vec2 de_boor(const std::vector<Vec2>& P, int q, const double* t, double u) {
  const int n = static_cast<int>(P.size());
  // The span k in [q, n-1] with t[k] <= u < t[k+1]; u = 1 falls into the last span.
  int k = static_cast<int>(std::upper_bound(t + q, t + n, u) - t) - 1;
  k = std::clamp(k, q, n - 1);
  std::array<Vec2, 32> d{};
  std::vector<Vec2> heap;
  Vec2* dp = d.data();
  if (q + 1 > static_cast<int>(d.size())) {
    heap.resize(static_cast<std::size_t>(q + 1));
    dp = heap.data();
  }
  for (int j = 0; j <= q; ++j) dp[j] = P[static_cast<std::size_t>(j + k - q)];
  for (int r = 1; r <= q; ++r) {
    for (int j = q; j >= r; --j) {
      const double lo = t[j + k - q];
      const double hi = t[j + 1 + k - r];
      const double alpha = hi > lo ? (u - lo) / (hi - lo) : 0.0;
      dp[j] = (1.0 - alpha) * dp[j - 1] + alpha * dp[j];
    }
  }
  return dp[q];
}

// Gauss-Legendre nodes and weights on [-1, 1], by Newton on P_n (computed once).
constexpr int kGauss = 10;
struct GaussRule {
  std::array<double, kGauss> x{}, w{};
  GaussRule() {
    constexpr double pi = 3.14159265358979323846;
    for (int i = 0; i < kGauss; ++i) {
      double z = std::cos(pi * (i + 0.75) / (kGauss + 0.5));
      double dp = 1.0;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1.0, p1 = z;
        for (int k = 2; k <= kGauss; ++k) {
          const double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
          p0 = p1, p1 = p2;
        }
        dp = kGauss * (z * p1 - p0) / (z * z - 1.0);
        const double dz = p1 / dp;
        z -= dz;
        if (std::abs(dz) < 1e-16) break;
      }
      x[static_cast<std::size_t>(i)] = z;
      w[static_cast<std::size_t>(i)] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
  }
};
const GaussRule& gauss() {
  static const GaussRule rule;
  return rule;
}

}  // namespace

BSpline::BSpline(std::vector<Vec2> control_points, int degree)
    : degree_(degree), points_(std::move(control_points)) {
  if (degree_ < 1)
    throw std::invalid_argument("BSpline: the degree must be >= 1, not " + std::to_string(degree_));
  const int m = static_cast<int>(points_.size());
  if (m < degree_ + 1)
    throw std::invalid_argument("BSpline: a degree-" + std::to_string(degree_) +
                                " spline needs at least " + std::to_string(degree_ + 1) +
                                " control points, not " + std::to_string(m));
  for (const Vec2& p : points_)
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
      throw std::invalid_argument("BSpline: control points must be finite");
  // Open uniform knots: p+1 zeros, m-p-1 uniform interior knots, p+1 ones.
  const int spans = m - degree_;
  knots_.assign(static_cast<std::size_t>(degree_ + 1), 0.0);
  for (int i = 1; i < spans; ++i) knots_.push_back(static_cast<double>(i) / spans);
  knots_.insert(knots_.end(), static_cast<std::size_t>(degree_ + 1), 1.0);
  // Control points of the derivative curves: Q_i = q (P_{i+1} - P_i) / (t_{i+q+1} - t_{i+1}).
  derivs_.push_back(points_);
  for (int k = 1; k <= degree_; ++k) {
    const std::vector<Vec2>& P = derivs_.back();
    const int q = degree_ - k + 1;
    const double* t = knots_.data() + (k - 1);
    std::vector<Vec2> Q;
    for (std::size_t i = 0; i + 1 < P.size(); ++i) {
      const double dt = t[i + static_cast<std::size_t>(q) + 1] - t[i + 1];
      Q.push_back(dt > 0.0 ? (q / dt) * (P[i + 1] - P[i]) : Vec2{0.0, 0.0});
    }
    derivs_.push_back(std::move(Q));
  }
}

Vec2 BSpline::point(double u) const {
  return derivative(u, 0);
}

Vec2 BSpline::derivative(double u, int order) const {
  if (order < 0) throw std::invalid_argument("BSpline::derivative: the order must be >= 0");
  if (order > degree_) return {0.0, 0.0};
  u = std::clamp(u, 0.0, 1.0);
  const std::size_t k = static_cast<std::size_t>(order);
  return de_boor(derivs_[k], degree_ - order, knots_.data() + k, u);
}

double BSpline::curvature(double u) const {
  const Vec2 d1 = derivative(u, 1);
  const Vec2 d2 = derivative(u, 2);
  const double speed = norm(d1);
  if (!(speed > 0.0))
    throw std::domain_error("BSpline::curvature: undefined where the derivative vanishes (u = " +
                            std::to_string(u) + ")");
  return cross(d1, d2) / (speed * speed * speed);
}

double BSpline::length() const {
  return length(0.0, 1.0);
}

double BSpline::length(double u0, double u1) const {
  u0 = std::clamp(u0, 0.0, 1.0), u1 = std::clamp(u1, 0.0, 1.0);
  if (!(u1 > u0)) return 0.0;
  const GaussRule& g = gauss();
  auto rule = [&](double a, double b) {
    const double c = 0.5 * (a + b), h = 0.5 * (b - a);
    double sum = 0.0;
    for (int i = 0; i < kGauss; ++i)
      sum += g.w[static_cast<std::size_t>(i)] *
             norm(derivative(c + h * g.x[static_cast<std::size_t>(i)]));
    return h * sum;
  };
  // The control polygon bounds the arc length; it scales the absolute tolerance.
  double polygon = 0.0;
  for (std::size_t i = 0; i + 1 < points_.size(); ++i) polygon += norm(points_[i + 1] - points_[i]);
  const double tol = 1e-14 * std::max(polygon, std::numeric_limits<double>::min());
  // Recursive halving until the halves agree with the whole (the curve is a polynomial per span).
  auto adaptive = [&](auto&& self, double a, double b, double whole, int depth) -> double {
    const double m = 0.5 * (a + b);
    const double left = rule(a, m), right = rule(m, b);
    if (std::abs(left + right - whole) <= tol || depth >= 40) return left + right;
    return self(self, a, m, left, depth + 1) + self(self, m, b, right, depth + 1);
  };
  double total = 0.0;
  double a = u0;
  for (std::size_t i = 0; i < knots_.size() && a < u1; ++i) {
    if (knots_[i] <= a) continue;
    const double b = std::min(knots_[i], u1);
    total += adaptive(adaptive, a, b, rule(a, b), 0);
    a = b;
  }
  return total;
}

double BSpline::parameter_at(double u0, double s) const {
  u0 = std::clamp(u0, 0.0, 1.0);
  if (!(s > 0.0)) return u0;
  const double rest = length(u0, 1.0);
  if (s >= rest) return 1.0;
  double lo = u0, hi = 1.0;
  const double speed0 = norm(derivative(u0));
  double u = speed0 > 0.0 ? std::min(u0 + s / speed0, 1.0) : 0.5 * (lo + hi);
  for (int it = 0; it < 200; ++it) {
    const double f = length(u0, u) - s;
    if (std::abs(f) <= 1e-14 * rest) return u;
    (f > 0.0 ? hi : lo) = u;
    const double df = norm(derivative(u));
    double next = df > 0.0 ? u - f / df : lo - 1.0;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);  // Newton left the bracket: bisect
    if (next == u || hi - lo <= 4.0 * std::numeric_limits<double>::epsilon()) return next;
    u = next;
  }
  return u;
}

std::vector<double> BSpline::parameters_at_arc_length(double spacing) const {
  return parameters_at_arc_length(spacing, 0.0, 1.0);
}

std::vector<double> BSpline::parameters_at_arc_length(double spacing, double u0, double u1) const {
  if (!(spacing > 0.0))
    throw std::invalid_argument(
        "BSpline::parameters_at_arc_length: the spacing must be > 0 m, not " +
        std::to_string(spacing));
  if (!(u0 >= 0.0 && u1 <= 1.0 && u0 < u1))
    throw std::invalid_argument("BSpline::parameters_at_arc_length: needs 0 <= u0 < u1 <= 1");
  const double total = length(u0, u1);
  const long n = std::max(1L, std::lround(total / spacing));
  std::vector<double> us{u0};
  // Each point at its cumulative arc length from u0, so that errors do not accumulate.
  for (long i = 1; i < n; ++i)
    us.push_back(parameter_at(u0, total * static_cast<double>(i) / static_cast<double>(n)));
  us.push_back(u1);
  return us;
}

}  // namespace gannet::structure
