#pragma once
// The sparse direct solver behind the monolithic system, behind a small interface so that an
// iterative or a distributed backend can replace it (DESIGN.md). SuiteSparse stays in the .cpp.

#include <Eigen/SparseCore>
#include <memory>
#include <string>

#include "fluid/fluid_def.hpp"

namespace gannet::fluid {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

class LinearSolver {
 public:
  virtual ~LinearSolver() = default;
  /// Symbolic analysis of A's sparsity pattern; once per remesh. Returns false on failure.
  virtual bool analyze(const SparseMatrix& a) = 0;
  /// Numerical factorization of A. @pre analyze() was called with A's pattern.
  virtual bool factorize(const SparseMatrix& a) = 0;
  /// Solves A x = b with the last factorization. Returns false on failure.
  virtual bool solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) = 0;
  /// The backend's name, for logs.
  virtual std::string name() const = 0;
};

/// Makes the solver of the given kind.
std::unique_ptr<LinearSolver> make_linear_solver(LinearSolverKind kind);

}  // namespace gannet::fluid
