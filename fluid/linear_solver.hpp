#pragma once
// The solvers of the monolithic system, behind a small interface so that an iterative or a
// distributed backend can replace one another (docs/design.md). SuiteSparse stays in the .cpp.
//
// One system pattern lives from new_pattern() to the next (once per remesh); solve() is called
// once per Picard iteration with the same pattern and new values.

#include <Eigen/SparseCore>
#include <memory>
#include <string>
#include <vector>

#include "fluid/fluid_def.hpp"

namespace gannet::fluid {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

/// What one solve cost.
struct SolveStats {
  int factorizations =
      0;               ///< numerical factorizations: of A, or of the preconditioner's Schur block
  int iterations = 0;  ///< Krylov iterations (0 for a direct solve)
  int fallbacks = 0;   ///< solves that an iterative solver handed to UMFPACK
};

class LinearSolver {
 public:
  virtual ~LinearSolver() = default;
  /// True when solve() needs the Schur approximation of the pressure block.
  virtual bool needs_schur() const = 0;
  /// Starts a new system pattern; `is_pressure` marks, per unknown, a pressure (1) or a
  /// velocity (0). The next solve() analyses the pattern and builds what it keeps.
  virtual void new_pattern(const std::vector<char>& is_pressure) = 0;
  /// Solves A x = b. x is the initial guess on entry and the solution on exit. `schur` is the
  /// pressure Schur approximation on the pressure unknowns in increasing order, read by the first
  /// solve after new_pattern() (empty when needs_schur() is false). Throws NumericalError when it
  /// finds no solution. @pre new_pattern() was called with A's unknowns; A keeps its pattern.
  virtual SolveStats solve(const SparseMatrix& a, const SparseMatrix& schur,
                           const Eigen::VectorXd& b, Eigen::VectorXd& x) = 0;
  /// The backend's name, for logs.
  virtual std::string name() const = 0;
};

/// Makes the solver of the given kind.
std::unique_ptr<LinearSolver> make_linear_solver(LinearSolverKind kind);

/// The block of `a` on the rows and columns whose map entry is >= 0, renumbered by the maps
/// (each increasing where >= 0). With `source`, also the index in a's values of each value.
SparseMatrix extract_block(const SparseMatrix& a, const std::vector<int>& row_map,
                           const std::vector<int>& col_map, std::vector<int>* source = nullptr);

}  // namespace gannet::fluid
