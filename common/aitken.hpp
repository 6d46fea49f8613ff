#pragma once
// Aitken's dynamic relaxation factor, one formula for every fixed-point iteration that relaxes
// with it: the fluid's Picard iterations and the coupling's Gauss-Seidel iterations.

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace gannet {

/// How a caller bounds Aitken's factor: [lo, hi], and the factor when there is no secant
/// (den == 0; nullopt keeps the last factor).
struct AitkenRule {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  std::optional<double> no_secant;
};

/// Aitken's dynamic relaxation (Irons and Tuck 1969): the next factor from the last one, omega,
/// and the sums num = r_{k-1}.(r_k - r_{k-1}), den = |r_k - r_{k-1}|^2 that the caller forms
/// over its own layout.
inline double aitken_factor(double omega, double num, double den, const AitkenRule& rule) {
  if (!(den > 0.0)) return rule.no_secant.value_or(omega);
  const double raw = -omega * num / den;
  // A factor that is not finite or is 0 would stop the iteration: keep the last one.
  const double next = std::isfinite(raw) && raw != 0.0 ? raw : omega;
  return std::clamp(next, rule.lo, rule.hi);
}

}  // namespace gannet
