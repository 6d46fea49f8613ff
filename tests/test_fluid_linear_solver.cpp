// The solvers of the monolithic PSPG system: FGMRES with its block preconditioner against
// UMFPACK's direct solution of the same assembled system.
#include <gtest/gtest.h>

#include <cmath>

#include "common/error.hpp"
#include "fluid/linear_solver.hpp"
#include "fluid/system.hpp"

using namespace gannet::fluid;

namespace {

/// A water block at impact in the bird regime: 16 x 10 particles, h = 1 mm, falling at
/// U = 100 m/s onto a no-slip plate h/3 below it, dt = h/(3U), so tau/dt is about 1.2. The
/// lattice is jittered by up to 0.1 h so that the triangulation is not degenerate.
struct ImpactSystem {
  static constexpr double h = 1e-3, U = 100.0;  // m, m/s
  Mesh mesh;
  DofMap dofs;
  NodalFields fields;
  ElementParams params;

  ImpactSystem() {
    std::vector<double> px, py, wx, wy;
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 16; ++i) {
        px.push_back((i + 0.1 * std::sin(3.0 * i + 7.0 * j)) * h);
        py.push_back((j + 1.0 / 3.0 + 0.1 * std::cos(5.0 * i + 2.0 * j) * (j > 0)) * h);
      }
    WallNodes walls;
    for (int k = -4; k <= 20; ++k) {
      walls.x.push_back(k * h), walls.y.push_back(0.0), walls.vx.push_back(0.0),
          walls.vy.push_back(0.0);
      walls.owner.push_back(0);
      if (k > -4) walls.segments.push_back({k + 3, k + 4});
    }
    mesh = build_mesh(px, py, walls.x, walls.y, walls.segments, {h, 1.2, 0.4});
    dofs = number_dofs(mesh, px.size(), walls, {});  // no slip
    const std::size_t nn = px.size() + walls.size();
    fields.x = px, fields.y = py;
    fields.x.insert(fields.x.end(), walls.x.begin(), walls.x.end());
    fields.y.insert(fields.y.end(), walls.y.begin(), walls.y.end());
    fields.un.assign(nn, 0.0), fields.vn.assign(nn, 0.0);
    for (std::size_t i = 0; i < px.size(); ++i) fields.vn[i] = -U;
    params.density = 1000.0, params.viscosity = 1e-3, params.gy = -9.81;
    params.scaling_velocity = U, params.dt = h / (3.0 * U);
  }
};

/// Solves the assembled system with a fresh solver of `kind`, from a zero initial guess.
Eigen::VectorXd solve(LinearSolverKind kind, const PspgSystem& system, const DofMap& dofs,
                      SolveStats& stats) {
  auto solver = make_linear_solver(kind);
  solver->new_pattern(dofs.is_pressure);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(dofs.count);
  stats = solver->solve(system.matrix(), solver->needs_schur() ? system.schur() : SparseMatrix(),
                        system.rhs(), x);
  return x;
}

/// ||a - b|| / ||b|| over the unknowns of one kind (velocities or pressures: their units differ).
double relative_difference(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const DofMap& dofs,
                           bool pressure) {
  double diff = 0.0, size = 0.0;
  for (int k = 0; k < dofs.count; ++k)
    if (static_cast<bool>(dofs.is_pressure[k]) == pressure)
      diff += (a[k] - b[k]) * (a[k] - b[k]), size += b[k] * b[k];
  return std::sqrt(diff / size);
}

}  // namespace

// FGMRES agrees with UMFPACK to a relative difference under 1e-8 in the velocities (m/s) and in
// the pressures (Pa), each measured in the 2-norm, without falling back to UMFPACK.
TEST(FluidLinearSolver, FgmresMatchesUmfpackOnAnImpactSystem) {
  const ImpactSystem s;
  PspgSystem system(s.mesh, s.dofs, true);
  system.assemble(s.mesh, s.dofs, s.fields, s.params, {}, 0, true);
  ASSERT_GT(s.dofs.count, 400);
  SolveStats direct, iterative;
  const Eigen::VectorXd reference = solve(LinearSolverKind::umfpack, system, s.dofs, direct);
  const Eigen::VectorXd x = solve(LinearSolverKind::fgmres, system, s.dofs, iterative);
  EXPECT_EQ(iterative.fallbacks, 0);
  EXPECT_GT(iterative.iterations, 0);
  EXPECT_GT(reference.cwiseAbs().maxCoeff(), 1e5);  // the impact gives pressures of ~rho U c
  EXPECT_LT(relative_difference(x, reference, s.dofs, false), 1e-8);
  EXPECT_LT(relative_difference(x, reference, s.dofs, true), 1e-8);
}

// A later Picard iteration (a new matrix, same pattern, frozen preconditioner) warm-started from
// the last solution still agrees with UMFPACK to 1e-8.
TEST(FluidLinearSolver, FgmresFrozenPreconditionerSolvesTheNextIteration) {
  ImpactSystem s;
  PspgSystem system(s.mesh, s.dofs, true);
  system.assemble(s.mesh, s.dofs, s.fields, s.params, {}, 0, true);
  auto fgmres = make_linear_solver(LinearSolverKind::fgmres);
  fgmres->new_pattern(s.dofs.is_pressure);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(s.dofs.count);
  fgmres->solve(system.matrix(), system.schur(), system.rhs(), x);
  // The next iterate's midpoint configuration: every particle moved by dt/2 times its velocity.
  for (std::size_t n = 0; n < s.mesh.particle_count; ++n) {
    const gannet::Vec2 v = s.dofs.velocity(n, x);
    s.fields.x[n] += 0.5 * s.params.dt * v.x, s.fields.y[n] += 0.5 * s.params.dt * v.y;
  }
  system.assemble(s.mesh, s.dofs, s.fields, s.params, {}, 1, false);
  const SolveStats second = fgmres->solve(system.matrix(), system.schur(), system.rhs(), x);
  EXPECT_EQ(second.fallbacks, 0);
  EXPECT_EQ(second.factorizations, 0);  // frozen: no new Schur factorization
  SolveStats direct;
  const Eigen::VectorXd reference = solve(LinearSolverKind::umfpack, system, s.dofs, direct);
  EXPECT_LT(relative_difference(x, reference, s.dofs, false), 1e-8);
  EXPECT_LT(relative_difference(x, reference, s.dofs, true), 1e-8);
}

// When the preconditioner cannot be built (here a Schur matrix of the wrong size), FGMRES hands
// the system to UMFPACK, whose answer it returns: bit for bit the direct solution.
TEST(FluidLinearSolver, FgmresFallsBackToUmfpack) {
  const ImpactSystem s;
  PspgSystem system(s.mesh, s.dofs, true);
  system.assemble(s.mesh, s.dofs, s.fields, s.params, {}, 0, true);
  auto fgmres = make_linear_solver(LinearSolverKind::fgmres);
  fgmres->new_pattern(s.dofs.is_pressure);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(s.dofs.count);
  const SolveStats stats = fgmres->solve(system.matrix(), SparseMatrix(3, 3), system.rhs(), x);
  EXPECT_EQ(stats.fallbacks, 1);
  SolveStats direct;
  const Eigen::VectorXd reference = solve(LinearSolverKind::umfpack, system, s.dofs, direct);
  EXPECT_EQ((x - reference).cwiseAbs().maxCoeff(), 0.0);
}

// The Schur approximation is symmetric with a positive diagonal on the pressure unknowns: what
// CHOLMOD needs.
TEST(FluidLinearSolver, SchurApproximationIsSymmetricOnThePressures) {
  const ImpactSystem s;
  PspgSystem system(s.mesh, s.dofs, true);
  system.assemble(s.mesh, s.dofs, s.fields, s.params, {}, 0, true);
  const SparseMatrix& schur = system.schur();
  int pressures = 0;
  for (char p : s.dofs.is_pressure) pressures += p;
  ASSERT_EQ(schur.rows(), pressures);
  const SparseMatrix difference = schur - SparseMatrix(schur.transpose());
  EXPECT_LT(difference.norm(), 1e-12 * schur.norm());
  EXPECT_GT(schur.diagonal().minCoeff(), 0.0);
}
