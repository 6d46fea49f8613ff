// The coupling accelerators (coupling/aitken.hpp, coupling/iqn_ils.hpp) on fixed-point problems
// x = H(x) with no fluid, whose fixed point x* is known. An iteration is one evaluation of H,
// as in the coupling loop: a problem converges at iteration k when |H(x_k) - x_k| <= tol |H(x_k)|.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "coupling/accelerator.hpp"
#include "coupling/aitken.hpp"
#include "coupling/iqn_ils.hpp"

namespace gannet::coupling {
namespace {

using Map = std::function<InterfaceVector(const InterfaceVector&)>;
using Matrix = std::vector<std::vector<double>>;

struct Outcome {
  int iterations = 0;
  bool converged = false;
  InterfaceVector x;  ///< the last H(x_k)
};

/// The coupling loop's iteration on H from x, as Simulation::step_implicit does it.
Outcome solve(Accelerator& a, const Map& H, InterfaceVector x, double tol, int max_iterations) {
  a.begin_step();
  for (int k = 1;; ++k) {
    const InterfaceVector h = H(x);
    const bool done = relative_residual(x, h, 0.0) <= tol;
    if (done || k == max_iterations) {
      a.end_step(x, h);
      return {k, done, h};
    }
    x = a.next(x, h);
  }
}

/// A symmetric matrix Q diag(lambda) Q^T, Q the Householder reflection along (1, 2, ..., n).
Matrix symmetric(const std::vector<double>& lambda) {
  const std::size_t n = lambda.size();
  std::vector<double> u(n);
  double uu = 0.0;
  for (std::size_t i = 0; i < n; ++i) u[i] = 1.0 + static_cast<double>(i), uu += u[i] * u[i];
  Matrix Q(n, std::vector<double>(n));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) Q[i][j] = (i == j ? 1.0 : 0.0) - 2.0 * u[i] * u[j] / uu;
  Matrix A(n, std::vector<double>(n, 0.0));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      for (std::size_t k = 0; k < n; ++k) A[i][j] += Q[i][k] * lambda[k] * Q[j][k];
  return A;
}

/// n eigenvalues evenly spaced in [lo, hi].
std::vector<double> spaced(std::size_t n, double lo, double hi) {
  std::vector<double> l(n);
  for (std::size_t i = 0; i < n; ++i)
    l[i] = lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(n - 1);
  return l;
}

/// The fixed point of the tests: x*_i = (-1)^i (i + 1) / 10.
InterfaceVector fixed_point(std::size_t n) {
  InterfaceVector x(n);
  for (std::size_t i = 0; i < n; ++i)
    x[i] = (i % 2 ? -1.0 : 1.0) * static_cast<double>(i + 1) / 10.0;
  return x;
}

/// H(x) = x* + A (x - x*) + beta (x - x*)^2 (element-wise square): x* is its fixed point.
Map affine_map(const Matrix& A, const InterfaceVector& xs, double beta = 0.0) {
  return [A, xs, beta](const InterfaceVector& x) {
    const std::size_t n = xs.size();
    InterfaceVector h(xs);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) h[i] += A[i][j] * (x[j] - xs[j]);
      h[i] += beta * (x[i] - xs[i]) * (x[i] - xs[i]);
    }
    return h;
  };
}

double distance(const InterfaceVector& a, const InterfaceVector& b) {
  double d = 0.0, s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d += (a[i] - b[i]) * (a[i] - b[i]), s += b[i] * b[i];
  return std::sqrt(d / s);
}

constexpr double kTol = 1e-10;

TEST(CouplingAcceleration, RelativeResidual) {
  // |(3, 4) - (0, 0)| / |(3, 4)| = 1; with a floor above |h| it divides by the floor.
  EXPECT_DOUBLE_EQ(relative_residual({0.0, 0.0}, {3.0, 4.0}, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(relative_residual({3.0, 3.0}, {3.0, 4.0}, 10.0), 0.1);
  EXPECT_EQ(relative_residual({0.0, 0.0}, {0.0, 0.0}, 0.0), 0.0);
}

TEST(CouplingAcceleration, AitkenIsTheSecantStepOnAScalarMap) {
  // H(x) = x* + lambda (x - x*) with lambda = -3 (plain Gauss-Seidel diverges, factor 3): the
  // first iteration relaxes by 0.5, the second's secant factor is exactly 1 / (1 - lambda),
  // which lands on x*: the third iteration converges.
  const std::size_t n = 5;
  const InterfaceVector xs = fixed_point(n);
  const Map H = affine_map(symmetric(std::vector<double>(n, -3.0)), xs);
  Aitken aitken({0.5});
  const Outcome o = solve(aitken, H, InterfaceVector(n, 0.0), kTol, 10);
  EXPECT_TRUE(o.converged);
  EXPECT_EQ(o.iterations, 3);
  EXPECT_NEAR(aitken.omega(), 0.25, 1e-12);
  EXPECT_LT(distance(o.x, xs), 1e-12);
}

TEST(CouplingAcceleration, BothConvergeOnANonlinearMap) {
  // A quadratic perturbation of a contraction-free linear map (eigenvalues in [-2, 0.5]); from
  // x = 0, both reach x* to 1e-9; IQN-ILS needs fewer iterations.
  const std::size_t n = 6;
  const InterfaceVector xs = fixed_point(n);
  const Map H = affine_map(symmetric(spaced(n, -2.0, 0.5)), xs, 0.5);
  Aitken aitken({0.5});
  IqnIls iqn({0.5, 0, 1e-2});
  const Outcome a = solve(aitken, H, InterfaceVector(n, 0.0), kTol, 200);
  const Outcome q = solve(iqn, H, InterfaceVector(n, 0.0), kTol, 200);
  ASSERT_TRUE(a.converged);
  ASSERT_TRUE(q.converged);
  EXPECT_LT(distance(a.x, xs), 1e-9);
  EXPECT_LT(distance(q.x, xs), 1e-9);
  EXPECT_LT(q.iterations, a.iterations);
  RecordProperty("aitken_iterations", a.iterations);
  RecordProperty("iqn_ils_iterations", q.iterations);
}

TEST(CouplingAcceleration, IqnIlsBeatsAitkenOnAStiffLinearMap) {
  // Eigenvalues evenly spread over [-4, 0.8]: one relaxation factor cannot damp every mode
  // (the best constant one reduces the error by 0.92 per iteration). Aitken still converges;
  // IQN-ILS, a multi-secant method, is at least 4 times faster.
  const std::size_t n = 8;
  const InterfaceVector xs = fixed_point(n);
  const Map H = affine_map(symmetric(spaced(n, -4.0, 0.8)), xs);
  Aitken aitken({0.5});
  IqnIls iqn({0.5, 0, 1e-2});
  const Outcome a = solve(aitken, H, InterfaceVector(n, 0.0), kTol, 2000);
  const Outcome q = solve(iqn, H, InterfaceVector(n, 0.0), kTol, 2000);
  ASSERT_TRUE(a.converged);
  ASSERT_TRUE(q.converged);
  EXPECT_LT(distance(a.x, xs), 1e-8);
  EXPECT_LT(distance(q.x, xs), 1e-8);
  EXPECT_LE(4 * q.iterations, a.iterations)
      << "IQN-ILS " << q.iterations << ", Aitken " << a.iterations;
  RecordProperty("aitken_iterations", a.iterations);
  RecordProperty("iqn_ils_iterations", q.iterations);
}

TEST(CouplingAcceleration, IqnIlsSolvesALinearMapOfDimensionNInNPlusOneIterations) {
  // Non-symmetric linear maps of dimension n = 3, 7 and 20, entries uniform in
  // [-2, 2] / sqrt(n) from a fixed linear congruential sequence (spectral radius about 2: plain
  // iteration diverges). After n + 1 evaluations of H the least-squares step is exact (the
  // residual differences span R^n), so the iterate they give is x* to 1e-10, which the next
  // evaluation confirms: n + 1 iterations of the method, n + 2 evaluations of H in all.
  for (std::size_t n : {3u, 7u, 20u}) {
    Matrix A(n, std::vector<double>(n));
    std::uint64_t seed = 12345;
    auto uniform = [&seed] {  // in [-1, 1)
      seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
      return static_cast<double>(seed >> 11) / static_cast<double>(1ULL << 53) * 2.0 - 1.0;
    };
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j)
        A[i][j] = 2.0 * uniform() / std::sqrt(static_cast<double>(n));
    const InterfaceVector xs = fixed_point(n);
    const Map H = affine_map(A, xs);
    IqnIls iqn({0.5, 0, 1e-2});
    iqn.begin_step();
    InterfaceVector x(n, 0.0);
    for (std::size_t k = 1; k <= n + 1; ++k) x = iqn.next(x, H(x));
    EXPECT_LT(distance(x, xs), 1e-10) << "n = " << n;
    IqnIls fresh({0.5, 0, 1e-2});
    const Outcome o = solve(fresh, H, InterfaceVector(n, 0.0), kTol, 100);
    EXPECT_TRUE(o.converged);
    EXPECT_LE(o.iterations, static_cast<int>(n) + 2) << "n = " << n;
  }
}

TEST(CouplingAcceleration, IqnIlsReusesPastStepsAndFiltersDependentColumns) {
  // Three "steps" on the same linear map of dimension 6 from different starts. With reuse = 5,
  // the columns of the first step span the space: the second and third steps converge in 2
  // iterations (one exact quasi-Newton step, one to confirm), and the filter has dropped the
  // columns made dependent by the newer ones, never keeping more than n. Without reuse, every
  // step takes as long as the first.
  const std::size_t n = 6;
  const InterfaceVector xs = fixed_point(n);
  const Map H = affine_map(symmetric(spaced(n, -4.0, 0.8)), xs);
  IqnIls reuse({0.5, 5, 1e-2}), none({0.5, 0, 1e-2});
  std::vector<int> with, without;
  for (int step = 0; step < 3; ++step) {
    const InterfaceVector start(n, 0.3 * step - 0.2);
    const Outcome a = solve(reuse, H, start, kTol, 100), b = solve(none, H, start, kTol, 100);
    ASSERT_TRUE(a.converged && b.converged);
    EXPECT_LT(distance(a.x, xs), 1e-9);
    EXPECT_LE(reuse.columns(), n);
    with.push_back(a.iterations), without.push_back(b.iterations);
  }
  for (int step = 0; step < 3; ++step) {
    RecordProperty("reuse_step" + std::to_string(step + 1), with[static_cast<std::size_t>(step)]);
    RecordProperty("no_reuse_step" + std::to_string(step + 1),
                   without[static_cast<std::size_t>(step)]);
  }
  RecordProperty("dropped", static_cast<int>(reuse.dropped()));
  EXPECT_EQ(with[1], 2);
  EXPECT_EQ(with[2], 2);
  EXPECT_GT(reuse.dropped(), 0u);
  EXPECT_GE(without[1], with[0] - 1);
  EXPECT_EQ(none.columns(), 0u);  // reuse = 0: nothing survives end_step
  // reset() forgets the reused columns: the next step starts from a plain relaxation again.
  reuse.reset();
  EXPECT_EQ(reuse.columns(), 0u);
  EXPECT_GT(solve(reuse, H, InterfaceVector(n, 0.0), kTol, 100).iterations, 2);
}

}  // namespace
}  // namespace gannet::coupling
