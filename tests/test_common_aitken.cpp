// Aitken's dynamic relaxation factor (common/aitken.hpp) on a scalar linear fixed point and on
// the bounds and fallbacks of its rule.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/aitken.hpp"

using gannet::aitken_factor;
using gannet::AitkenRule;

// x = a x + b has its fixed point at b / (1 - a). With residuals r = a x + b - x, relaxed
// iterates x_{k+1} = x_k + omega_k r_k and Aitken's factor from the first two residuals, the
// secant is exact for a linear map: the second update lands on the fixed point. Reference: the
// analytic fixed point; tolerance 1e-12 relative (a few round-offs of the three updates).
TEST(CommonAitken, SecantFactorSolvesALinearFixedPointInOneStep) {
  for (const double a : {0.7, -0.9, 3.0}) {
    const double b = 3.0, fixed = b / (1.0 - a);
    auto residual = [&](double x) { return a * x + b - x; };
    const double omega0 = 0.5;
    const double x0 = 0.0, r0 = residual(x0);
    const double x1 = x0 + omega0 * r0, r1 = residual(x1);
    const double omega1 =
        aitken_factor(omega0, r0 * (r1 - r0), (r1 - r0) * (r1 - r0), AitkenRule{});
    SCOPED_TRACE(a);
    EXPECT_NEAR(omega1, 1.0 / (1.0 - a), 1e-12 * std::abs(1.0 / (1.0 - a)));
    EXPECT_NEAR(x1 + omega1 * r1, fixed, 1e-12 * std::abs(fixed));
  }
}

// The raw factor -omega num / den is clamped into [lo, hi]; exact (the bounds are returned).
TEST(CommonAitken, RuleBoundsTheFactor) {
  const AitkenRule picard{0.1, 1.0, 1.0};
  EXPECT_EQ(aitken_factor(0.5, -1.0, 0.25, picard), 1.0);       // raw 2
  EXPECT_EQ(aitken_factor(0.5, -0.01, 1.0, picard), 0.1);       // raw 0.005
  EXPECT_EQ(aitken_factor(0.5, -1.0, 1.0, picard), 0.5);        // raw 0.5, inside
  EXPECT_EQ(aitken_factor(0.5, 1.0, 1.0, picard), 0.1);         // raw -0.5
  EXPECT_EQ(aitken_factor(0.5, 1.0, 1.0, AitkenRule{}), -0.5);  // unbounded: negative is kept
}

// No secant (den == 0): the rule's no_secant factor, or the last factor when it has none. A raw
// factor that is not finite or is 0 keeps the last factor too. Exact.
TEST(CommonAitken, NoSecantAndDegenerateFactors) {
  EXPECT_EQ(aitken_factor(0.3, 0.0, 0.0, AitkenRule{0.1, 1.0, 1.0}), 1.0);
  EXPECT_EQ(aitken_factor(0.3, 0.0, 0.0, AitkenRule{}), 0.3);
  EXPECT_EQ(aitken_factor(0.3, 1.0, std::numeric_limits<double>::quiet_NaN(), AitkenRule{}), 0.3);
  EXPECT_EQ(aitken_factor(0.3, 0.0, 1.0, AitkenRule{}), 0.3);  // raw 0
  const double huge = std::numeric_limits<double>::max();
  EXPECT_EQ(aitken_factor(0.3, -huge, std::numeric_limits<double>::denorm_min(), AitkenRule{}),
            0.3);
  EXPECT_EQ(aitken_factor(0.3, 0.0, 1.0, AitkenRule{0.5, 1.0, std::nullopt}),
            0.5);  // kept, clamped
}
