#include "fluid/linear_solver.hpp"

#include <dlfcn.h>
#include <fmt/format.h>
#include <malloc.h>

#include <Eigen/UmfPackSupport>

#include "common/error.hpp"

namespace gannet::fluid {

namespace {

/// Iterative refinement with a previous factorization: the relative residual it must reach, and
/// the most refinement steps before a fresh factorization is made.
constexpr double kRefinementTolerance = 1e-12;
constexpr int kRefinementSteps = 4;

/// OpenBLAS threads on 2 cores oversubscribe and spin (STACK.md); the PFEM systems are far too
/// small to gain from them, so BLAS runs on one thread when OpenBLAS is the BLAS in use.
void use_one_blas_thread() {
  using SetThreads = void (*)(int);
  if (auto set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) set(1);
}

/// UMFPACK through Eigen. The symbolic analysis is made once per pattern; later solves reuse
/// the last factorization, with iterative refinement against the new matrix (Picard iterations
/// change it only through the geometry, by dt/2 times the change of velocity), and refactorize
/// when refinement stalls.
class UmfpackSolver final : public LinearSolver {
 public:
  UmfpackSolver() {
    use_one_blas_thread();
    // UMFPACK allocates and frees its large workspaces at every factorization; glibc would map
    // and unmap them from the kernel each time (a quarter of the CPU time, bench/RESULTS.md).
    // Keeping them in the heap makes a step 1.3 to 2.3 times faster.
    mallopt(M_MMAP_THRESHOLD, 256 << 20);
    mallopt(M_TRIM_THRESHOLD, 512 << 20);
  }
  bool needs_schur() const override { return false; }
  void new_pattern(const std::vector<char>&) override { analyzed_ = factorized_ = false; }
  SolveStats solve(const SparseMatrix& a, const SparseMatrix&, const Eigen::VectorXd& b,
                   Eigen::VectorXd& x) override {
    SolveStats stats;
    if (!analyzed_) {
      // UMFPACK's symbolic analysis reads the values too, so it waits for the first matrix.
      lu_.analyzePattern(a);
      if (lu_.info() != Eigen::Success)
        throw NumericalError(fmt::format("the {} analysis of the system failed", name()));
      analyzed_ = true;
    }
    bool solved = false;
    if (factorized_) {
      const double target = kRefinementTolerance * b.norm();
      Eigen::VectorXd y = x, dy(a.rows());
      for (int r = 0; r < kRefinementSteps && !solved; ++r) {
        const Eigen::VectorXd residual = b - a * y;
        if (!residual.allFinite()) break;
        if (residual.norm() <= target) {
          solved = true;
        } else {
          dy = lu_.solve(residual);
          if (lu_.info() != Eigen::Success) break;
          y += dy;
        }
      }
      if (solved) x = y;
    }
    if (!solved) {
      lu_.factorize(a);
      if (lu_.info() != Eigen::Success)
        throw NumericalError(fmt::format("{} could not factorize the system ({} unknowns): singular",
                                         name(), a.rows()));
      factorized_ = true;
      ++stats.factorizations;
      x = lu_.solve(b);
      if (lu_.info() != Eigen::Success) throw NumericalError(fmt::format("{} failed to solve the system", name()));
    }
    return stats;
  }
  std::string name() const override { return "umfpack"; }

 private:
  Eigen::UmfPackLU<SparseMatrix> lu_;
  bool analyzed_ = false, factorized_ = false;
};

}  // namespace

std::unique_ptr<LinearSolver> make_linear_solver(LinearSolverKind kind) {
  switch (kind) {
    case LinearSolverKind::umfpack:
      return std::make_unique<UmfpackSolver>();
  }
  return nullptr;
}

SparseMatrix extract_block(const SparseMatrix& a, const std::vector<int>& row_map,
                           const std::vector<int>& col_map, std::vector<int>* source) {
  const int rows = static_cast<int>(std::count_if(row_map.begin(), row_map.end(), [](int m) { return m >= 0; }));
  const int cols = static_cast<int>(std::count_if(col_map.begin(), col_map.end(), [](int m) { return m >= 0; }));
  std::vector<int> outer(cols + 1, 0), inner;
  std::vector<double> values;
  if (source) source->clear();
  for (Eigen::Index c = 0; c < a.outerSize(); ++c) {
    if (col_map[c] < 0) continue;
    for (int k = a.outerIndexPtr()[c]; k < a.outerIndexPtr()[c + 1]; ++k) {
      const int r = row_map[a.innerIndexPtr()[k]];
      if (r < 0) continue;
      inner.push_back(r), values.push_back(a.valuePtr()[k]);
      if (source) source->push_back(k);
    }
    outer[col_map[c] + 1] = static_cast<int>(inner.size());
  }
  SparseMatrix block(rows, cols);
  block.resizeNonZeros(static_cast<Eigen::Index>(inner.size()));
  std::copy(outer.begin(), outer.end(), block.outerIndexPtr());
  std::copy(inner.begin(), inner.end(), block.innerIndexPtr());
  std::copy(values.begin(), values.end(), block.valuePtr());
  return block;
}

}  // namespace gannet::fluid
