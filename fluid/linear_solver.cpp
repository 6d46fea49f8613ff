#include "fluid/linear_solver.hpp"

#include <dlfcn.h>
#include <fmt/format.h>
#include <malloc.h>

#include <Eigen/CholmodSupport>
#include <Eigen/Dense>
#include <Eigen/UmfPackSupport>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "common/error.hpp"

namespace gannet::fluid {

namespace {

/// Iterative refinement with a previous factorization: the relative residual it must reach, and
/// the most refinement steps before a fresh factorization is made.
constexpr double kRefinementTolerance = 1e-12;
constexpr int kRefinementSteps = 4;

/// FGMRES: the relative residual of the symmetrically scaled system that ends it, the Krylov
/// basis size before a restart, the most iterations before UMFPACK takes over, and the Jacobi
/// sweeps on the velocity block in the preconditioner.
constexpr double kKrylovTolerance = 1e-9;
constexpr int kRestart = 30;
constexpr int kMaxIterations = 300;
constexpr int kJacobiSweeps = 2;

/// OpenBLAS threads on 2 cores oversubscribe and spin (measured 10-15 times slower Krylov phases);
/// the PFEM systems are far too small to gain from them, so BLAS runs on one thread when OpenBLAS
/// is the BLAS in use.
void use_one_blas_thread() {
  using SetThreads = void (*)(int);
  if (auto set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads")))
    set(1);
}

/// The solvers allocate and free large workspaces at every factorization (UMFPACK) or step
/// (FGMRES's Krylov basis); glibc would map and unmap them from the kernel each time (a quarter
/// of the CPU time, bench/RESULTS.md). Keeping them in the heap makes a step 1.3 to 2.3 times
/// faster.
void keep_workspaces_in_heap() {
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
}

/// UMFPACK through Eigen. The symbolic analysis is made once per pattern; later solves reuse
/// the last factorization, with iterative refinement against the new matrix (Picard iterations
/// change it only through the geometry, by dt/2 times the change of velocity), and refactorize
/// when refinement stalls.
class UmfpackSolver final : public LinearSolver {
 public:
  UmfpackSolver() {
    use_one_blas_thread();
    keep_workspaces_in_heap();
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
        throw NumericalError(fmt::format(
            "{} could not factorize the system ({} unknowns): singular", name(), a.rows()));
      factorized_ = true;
      ++stats.factorizations;
      x = lu_.solve(b);
      if (lu_.info() != Eigen::Success)
        throw NumericalError(fmt::format("{} failed to solve the system", name()));
    }
    return stats;
  }
  std::string name() const override { return "umfpack"; }

 private:
  Eigen::UmfPackLU<SparseMatrix> lu_;
  bool analyzed_ = false, factorized_ = false;
};

using RowMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

/// Restarted flexible GMRES (right preconditioned, so that the preconditioner may vary) on the
/// symmetrically scaled system, with a block upper-triangular preconditioner
///   P = [K G; 0 S]: p = S^-1 r_p, then u = K^-1 (r_u - G p),
/// K^-1 by a few Jacobi sweeps, S the compact Schur Laplacian by CHOLMOD. The
/// preconditioner and the scaling are built at the first solve of a pattern and frozen for the
/// rest of it (the Picard iterations of a step). A solve that does not converge is handed to
/// UMFPACK, and so is the rest of that pattern.
class FgmresSolver final : public LinearSolver {
 public:
  FgmresSolver() {
    use_one_blas_thread();
    keep_workspaces_in_heap();
    // AMD alone: CHOLMOD would also try METIS on a Laplacian's fill-in, at several times the cost.
    cholmod_.cholmod().nmethods = 1;
    cholmod_.cholmod().method[0].ordering = CHOLMOD_AMD;
  }
  bool needs_schur() const override { return true; }
  void new_pattern(const std::vector<char>& is_pressure) override {
    is_pressure_ = is_pressure;
    u_map_.assign(is_pressure.size(), -1), p_map_.assign(is_pressure.size(), -1);
    u_dofs_.clear(), p_dofs_.clear();
    for (std::size_t k = 0; k < is_pressure.size(); ++k) {
      std::vector<int>& dofs = is_pressure[k] ? p_dofs_ : u_dofs_;
      (is_pressure[k] ? p_map_ : u_map_)[k] = static_cast<int>(dofs.size());
      dofs.push_back(static_cast<int>(k));
    }
    frozen_ = fallback_ = umfpack_has_pattern_ = false;
  }
  SolveStats solve(const SparseMatrix& a, const SparseMatrix& schur, const Eigen::VectorXd& b,
                   Eigen::VectorXd& x) override {
    SolveStats stats;
    if (!fallback_ && !frozen_) {
      if (freeze(a, schur))
        ++stats.factorizations;
      else
        fallback_ = true;
    }
    if (!fallback_) {
      Eigen::VectorXd y = x;
      set_scaled(a);
      if (fgmres(b, y, stats.iterations)) {
        x = y;
        return stats;
      }
      fallback_ = true;
    }
    ++stats.fallbacks;
    // Counted in SolveStats (StepStats::linear_fallbacks); the program reports them once, after
    // the run or its failure, rather than a line here in the middle of the progress.
    if (!umfpack_) umfpack_ = std::make_unique<UmfpackSolver>();
    if (!umfpack_has_pattern_) {
      umfpack_->new_pattern(is_pressure_);
      umfpack_has_pattern_ = true;
    }
    const SolveStats direct = umfpack_->solve(a, schur, b, x);
    stats.factorizations += direct.factorizations;
    return stats;
  }
  std::string name() const override { return "fgmres"; }

 private:
  /// Builds the frozen preconditioner and scaling from A and S. Returns false on failure.
  bool freeze(const SparseMatrix& a, const SparseMatrix& schur) {
    const auto nu = static_cast<Eigen::Index>(u_dofs_.size());
    // The pattern of A by rows, and where each of its values is in A by columns.
    const auto n = static_cast<int>(a.rows());
    std::vector<int> fill(n + 1, 0);
    for (Eigen::Index k = 0; k < a.nonZeros(); ++k) ++fill[a.innerIndexPtr()[k] + 1];
    std::partial_sum(fill.begin(), fill.end(), fill.begin());
    scaled_.resize(n, n);
    scaled_.resizeNonZeros(a.nonZeros());
    std::copy(fill.begin(), fill.end(), scaled_.outerIndexPtr());
    row_source_.resize(static_cast<std::size_t>(a.nonZeros()));
    for (int c = 0; c < n; ++c)
      for (int k = a.outerIndexPtr()[c]; k < a.outerIndexPtr()[c + 1]; ++k) {
        const int position = fill[a.innerIndexPtr()[k]]++;
        scaled_.innerIndexPtr()[position] = c;
        row_source_[position] = k;
      }
    k_ = velocity_rows(a, u_map_, nu);
    g_ = velocity_rows(a, p_map_, static_cast<Eigen::Index>(p_dofs_.size()));
    inverse_diagonal_ = k_.diagonal().cwiseInverse();
    scale_.resize(a.rows());
    for (Eigen::Index i = 0; i < nu; ++i)
      scale_[u_dofs_[i]] = std::sqrt(std::abs(inverse_diagonal_[i]));
    if (!p_dofs_.empty()) {
      if (schur.rows() != static_cast<Eigen::Index>(p_dofs_.size())) return false;
      cholmod_.analyzePattern(schur);
      if (cholmod_.info() != Eigen::Success) return false;
      cholmod_.factorize(schur);
      if (cholmod_.info() != Eigen::Success) return false;
      for (std::size_t i = 0; i < p_dofs_.size(); ++i)
        scale_[p_dofs_[i]] = 1.0 / std::sqrt(schur.coeff(static_cast<Eigen::Index>(i),
                                                         static_cast<Eigen::Index>(i)));
    }
    frozen_ = inverse_diagonal_.allFinite() && scale_.allFinite();
    return frozen_;
  }

  /// The block of A on the velocity rows and the columns that col_map maps (to `cols` columns),
  /// by rows. @pre scaled_ and row_source_ hold A's pattern by rows.
  RowMatrix velocity_rows(const SparseMatrix& a, const std::vector<int>& col_map,
                          Eigen::Index cols) const {
    std::vector<int> outer(u_dofs_.size() + 1, 0), inner;
    std::vector<double> values;
    for (std::size_t i = 0; i < u_dofs_.size(); ++i) {
      for (int k = scaled_.outerIndexPtr()[u_dofs_[i]]; k < scaled_.outerIndexPtr()[u_dofs_[i] + 1];
           ++k) {
        const int c = col_map[scaled_.innerIndexPtr()[k]];
        if (c < 0) continue;
        inner.push_back(c), values.push_back(a.valuePtr()[row_source_[k]]);
      }
      outer[i + 1] = static_cast<int>(inner.size());
    }
    return Eigen::Map<const RowMatrix>(static_cast<Eigen::Index>(u_dofs_.size()), cols,
                                       static_cast<Eigen::Index>(inner.size()), outer.data(),
                                       inner.data(), values.data());
  }

  /// scaled_ = D A D, by rows: a product by rows gathers where one by columns scatters.
  void set_scaled(const SparseMatrix& a) {
    const int* outer = scaled_.outerIndexPtr();
    const int* column = scaled_.innerIndexPtr();
    double* value = scaled_.valuePtr();
    for (Eigen::Index i = 0; i < scaled_.outerSize(); ++i)
      for (int k = outer[i]; k < outer[i + 1]; ++k)
        value[k] = scale_[i] * a.valuePtr()[row_source_[k]] * scale_[column[k]];
  }

  /// z = P^-1 r, both unscaled.
  void precondition(const Eigen::VectorXd& r, Eigen::VectorXd& z) {
    ru_.resize(static_cast<Eigen::Index>(u_dofs_.size())),
        rp_.resize(static_cast<Eigen::Index>(p_dofs_.size()));
    for (std::size_t i = 0; i < u_dofs_.size(); ++i)
      ru_[static_cast<Eigen::Index>(i)] = r[u_dofs_[i]];
    for (std::size_t i = 0; i < p_dofs_.size(); ++i)
      rp_[static_cast<Eigen::Index>(i)] = r[p_dofs_[i]];
    if (rp_.size() > 0) {
      zp_ = cholmod_.solve(rp_);
      ru_ -= g_ * zp_;
    }
    zu_ = inverse_diagonal_.cwiseProduct(ru_);
    for (int sweep = 1; sweep < kJacobiSweeps; ++sweep)
      zu_ += inverse_diagonal_.cwiseProduct(ru_ - k_ * zu_);
    for (std::size_t i = 0; i < u_dofs_.size(); ++i)
      z[u_dofs_[i]] = zu_[static_cast<Eigen::Index>(i)];
    for (std::size_t i = 0; i < p_dofs_.size(); ++i)
      z[p_dofs_[i]] = zp_[static_cast<Eigen::Index>(i)];
  }

  /// FGMRES(kRestart) on D A D (D^-1 x) = D b, D = diag(scale_), D A D in scaled_, from the
  /// initial guess x.
  /// Returns true when the scaled residual reached kKrylovTolerance ||D b||.
  bool fgmres(const Eigen::VectorXd& b, Eigen::VectorXd& x, int& iterations) {
    const Eigen::Index n = scaled_.rows();
    const Eigen::VectorXd bs = scale_.cwiseProduct(b);
    const double target = kKrylovTolerance * bs.norm();
    if (!(target > 0.0)) {  // b = 0: x = 0
      x.setZero();
      return bs.allFinite();
    }
    Eigen::VectorXd xs = x.cwiseQuotient(scale_);  // the scaled unknowns
    auto residual = [&] { return Eigen::VectorXd(bs - scaled_ * xs); };
    basis_.resize(n, kRestart + 1), directions_.resize(n, kRestart);
    Eigen::MatrixXd h = Eigen::MatrixXd::Zero(kRestart + 1, kRestart);
    Eigen::VectorXd cs(kRestart), sn(kRestart), g(kRestart + 1), r(n), z(n), w(n);
    r = residual();
    double beta = r.norm();
    while (std::isfinite(beta) && beta > target && iterations < kMaxIterations) {
      basis_.col(0) = r / beta;
      g.setZero(), g[0] = beta, h.setZero();
      int j = 0;
      while (j < kRestart && iterations < kMaxIterations) {
        // The preconditioner acts on the unscaled residual: D^-1 P^-1 D^-1.
        precondition(basis_.col(j).cwiseQuotient(scale_), z);
        directions_.col(j) = z.cwiseQuotient(scale_);
        w = scaled_ * directions_.col(j);
        for (int i = 0; i <= j; ++i) {  // modified Gram-Schmidt
          h(i, j) = w.dot(basis_.col(i));
          w -= h(i, j) * basis_.col(i);
        }
        h(j + 1, j) = w.norm();
        const bool breakdown = !(h(j + 1, j) > 0.0);  // the Krylov space is invariant: x is exact
        if (!breakdown) basis_.col(j + 1) = w / h(j + 1, j);
        for (int i = 0; i < j; ++i) {  // the earlier Givens rotations, then this column's own
          const double t = cs[i] * h(i, j) + sn[i] * h(i + 1, j);
          h(i + 1, j) = -sn[i] * h(i, j) + cs[i] * h(i + 1, j);
          h(i, j) = t;
        }
        const double rho = std::hypot(h(j, j), h(j + 1, j));
        if (!(rho > 0.0)) return false;
        cs[j] = h(j, j) / rho, sn[j] = h(j + 1, j) / rho;
        h(j, j) = rho, h(j + 1, j) = 0.0;
        g[j + 1] = -sn[j] * g[j], g[j] *= cs[j];
        ++j, ++iterations;
        if (std::abs(g[j]) <= target || breakdown) break;
      }
      const Eigen::VectorXd y =
          h.topLeftCorner(j, j).triangularView<Eigen::Upper>().solve(g.head(j));
      xs += directions_.leftCols(j) * y;
      r = residual();  // the true residual, not the recurrence's
      beta = r.norm();
    }
    if (!(std::isfinite(beta) && beta <= target)) return false;
    x = scale_.cwiseProduct(xs);
    return x.allFinite();
  }

  std::vector<char> is_pressure_;
  std::vector<int> u_map_, p_map_;    ///< per unknown: its index in the velocity or pressure block
  std::vector<int> u_dofs_, p_dofs_;  ///< the unknowns of each block
  RowMatrix scaled_;                  ///< D A D of the current solve
  std::vector<int> row_source_;       ///< per value of scaled_: its index in A's values
  RowMatrix k_, g_;  ///< the frozen velocity block of A and its velocity-pressure block
  Eigen::VectorXd inverse_diagonal_;  ///< of k_
  Eigen::VectorXd scale_;             ///< per unknown: 1/sqrt of the frozen K or S diagonal
  Eigen::CholmodSimplicialLLT<SparseMatrix, Eigen::Lower> cholmod_;
  Eigen::MatrixXd basis_, directions_;  ///< Krylov basis V and preconditioned directions Z
  Eigen::VectorXd ru_, rp_, zu_, zp_;   ///< block work vectors
  bool frozen_ = false, fallback_ = false;
  bool umfpack_has_pattern_ = false;
  std::unique_ptr<UmfpackSolver> umfpack_;
};

}  // namespace

std::unique_ptr<LinearSolver> make_linear_solver(LinearSolverKind kind) {
  switch (kind) {
    case LinearSolverKind::umfpack:
      return std::make_unique<UmfpackSolver>();
    case LinearSolverKind::fgmres:
      return std::make_unique<FgmresSolver>();
  }
  return nullptr;
}

SparseMatrix extract_block(const SparseMatrix& a, const std::vector<int>& row_map,
                           const std::vector<int>& col_map, std::vector<int>* source) {
  const int rows =
      static_cast<int>(std::count_if(row_map.begin(), row_map.end(), [](int m) { return m >= 0; }));
  const int cols =
      static_cast<int>(std::count_if(col_map.begin(), col_map.end(), [](int m) { return m >= 0; }));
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
  return Eigen::Map<const SparseMatrix>(rows, cols, static_cast<Eigen::Index>(inner.size()),
                                        outer.data(), inner.data(), values.data());
}

}  // namespace gannet::fluid
