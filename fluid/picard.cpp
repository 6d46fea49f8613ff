#include "fluid/picard.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "common/aitken.hpp"
#include "common/error.hpp"

namespace gannet::fluid {

PicardState start_picard(const Particles& P, const WallNodes& old_walls, const WallNodes& walls,
                         const std::vector<double>& wall_p, NodalFields& fields,
                         std::vector<double>& p_start) {
  const std::size_t np = P.size(), nw = walls.size(), nn = np + nw;
  PicardState it;
  it.ux.resize(nn), it.uy.resize(nn), it.pr.assign(nn, 0.0);
  it.rx.assign(nn, 0.0), it.ry.assign(nn, 0.0), it.rx_old.assign(nn, 0.0),
      it.ry_old.assign(nn, 0.0);
  fields = NodalFields{};
  fields.x.resize(nn), fields.y.resize(nn), fields.un.resize(nn), fields.vn.resize(nn);
  p_start.assign(nn, 0.0);
  for (std::size_t i = 0; i < np; ++i)
    it.ux[i] = fields.un[i] = P.vx[i], it.uy[i] = fields.vn[i] = P.vy[i], p_start[i] = P.p[i];
  for (std::size_t j = 0; j < nw; ++j) {
    it.ux[np + j] = walls.vx[j], it.uy[np + j] = walls.vy[j];
    fields.un[np + j] = old_walls.vx[j], fields.vn[np + j] = old_walls.vy[j];
    p_start[np + j] = wall_p[j];
  }
  return it;
}

// The operators are evaluated on the midpoint configuration x^n + (dt/2) u^{n+1}. The area of a
// linear triangle is quadratic in its vertices, so the midpoint rule is exact for it: a
// discretely divergence-free velocity then moves every element from x^n to x^{n+1} at constant
// area. On the end configuration x^{n+1}, as in plain implicit Euler, straining flow would gain
// area at each step by (dt |grad u|)^2.
void set_midpoint_configuration(NodalFields& f, const Particles& P, const PicardState& it,
                                const WallNodes& old_walls, const WallNodes& walls, double dt) {
  const std::size_t np = P.size(), nw = walls.size();
  for (std::size_t i = 0; i < np; ++i)
    f.x[i] = P.x[i] + 0.5 * dt * it.ux[i], f.y[i] = P.y[i] + 0.5 * dt * it.uy[i];
  for (std::size_t j = 0; j < nw; ++j)
    f.x[np + j] = 0.5 * (old_walls.x[j] + walls.x[j]),
             f.y[np + j] = 0.5 * (old_walls.y[j] + walls.y[j]);
}

bool midpoint_configuration_valid(NodalFields& f, const Mesh& mesh, const Particles& P,
                                  const PicardState& it, const WallNodes& old_walls,
                                  const WallNodes& walls, double dt) {
  set_midpoint_configuration(f, P, it, old_walls, walls, dt);
  for (const auto& t : mesh.triangles)
    if (signed_area(f.x[t[0]], f.y[t[0]], f.x[t[1]], f.y[t[1]], f.x[t[2]], f.y[t[2]]) <= 0.0)
      return false;
  return true;
}

// An iterate that inverts an element (an impact can overshoot) is pulled back towards the
// previous one, halving the last update, at most 4 times; the assembly reports what remains.
void pull_back_inverted(NodalFields& f, const Mesh& mesh, const Particles& P, PicardState& it,
                        const WallNodes& old_walls, const WallNodes& walls, double dt) {
  auto configuration_valid = [&] {
    return midpoint_configuration_valid(f, mesh, P, it, old_walls, walls, dt);
  };
  for (int back = 0; back < 4 && !configuration_valid(); ++back) {
    it.last_relax *= 0.5;
    for (std::size_t n = 0; n < it.ux.size(); ++n)
      it.ux[n] -= it.last_relax * it.rx_old[n], it.uy[n] -= it.last_relax * it.ry_old[n];
  }
}

// The first iterate is u^n. At an impact corner, where particles are flung sideways, its
// midpoint configuration can already invert an element although the solution would not. Such a
// guess is scaled towards no particle displacement (the mesh of x^n, which is valid) until no
// element inverts, so that a step fails only when its iterates do, not its first guess.
void make_first_guess_valid(NodalFields& f, const Mesh& mesh, const Particles& P, PicardState& it,
                            const WallNodes& old_walls, const WallNodes& walls, double dt) {
  double scale = 1.0;
  for (int back = 0; back < 6 && scale > 0.0 &&
                     !midpoint_configuration_valid(f, mesh, P, it, old_walls, walls, dt);
       ++back) {
    const double next = back == 5 ? 0.0 : 0.5 * scale;
    for (std::size_t i = 0; i < P.size(); ++i) it.ux[i] *= next / scale, it.uy[i] *= next / scale;
    scale = next;
  }
}

// Solves the assembled system into sol (on entry, the initial guess) and checks that the
// solution is finite, naming where it is not.
SolveStats solve_system(LinearSolver& solver, const PspgSystem& system, const DofMap& dofs,
                        const NodalFields& f, Eigen::VectorXd& sol) {
  const SolveStats s = solver.solve(system.matrix(), system.schur(), system.rhs(), sol);
  if (sol.allFinite()) return s;
  for (std::size_t n = 0; n < dofs.nodes.size(); ++n)
    for (int dof : {dofs.nodes[n].u[0], dofs.nodes[n].u[1], dofs.nodes[n].p})
      if (dof >= 0 && !std::isfinite(sol[dof]))
        throw NumericalError(
            fmt::format("a non-finite value in the solution near {}", where(f.x[n], f.y[n])));
  throw NumericalError(fmt::format("{} gave a non-finite solution", solver.name()));
}

// Picard with Aitken's dynamic relaxation: the geometry makes the fixed point converge only
// linearly; Aitken's factor omega extrapolates it.
// Updates the iterate from the solution of iteration k; throws NumericalError when the last
// iteration did not converge.
void update_picard(PicardState& it, const Mesh& mesh, const DofMap& dofs,
                   const Eigen::VectorXd& sol, const FluidDef& def, const Particles& P,
                   double velocity_floor, int k) {
  const std::size_t nn = dofs.nodes.size(), np = P.size();
  double change2 = 0.0, size2 = 0.0, worst = -1.0;
  std::size_t worst_node = 0;
  for (std::size_t n = 0; n < nn; ++n) {
    if (!mesh.in_element[n]) continue;
    const Vec2 v = dofs.velocity(n, sol);
    it.rx[n] = v.x - it.ux[n], it.ry[n] = v.y - it.uy[n];
    const double change = std::hypot(it.rx[n], it.ry[n]);
    change2 += change * change;
    size2 += v.x * v.x + v.y * v.y;
    if (change > worst) worst = change, worst_node = n;
    it.pr[n] = dofs.pressure(n, sol);
  }
  if (k > 0) {
    double num = 0.0, den = 0.0;
    for (std::size_t n = 0; n < nn; ++n) {
      const double dx = it.rx[n] - it.rx_old[n], dy = it.ry[n] - it.ry_old[n];
      num += it.rx_old[n] * dx + it.ry_old[n] * dy;
      den += dx * dx + dy * dy;
    }
    it.omega = aitken_factor(it.omega, num, den, AitkenRule{0.1, 1.0, 1.0});  // 1 with no secant
  }
  std::swap(it.rx, it.rx_old), std::swap(it.ry, it.ry_old);
  it.increment = std::sqrt(change2) / std::max(std::sqrt(size2), velocity_floor);
  it.converged = it.increment < def.picard_tolerance;
  const double relax = it.converged ? 1.0 : it.omega;  // a converged step keeps the solve's own u
  for (std::size_t n = 0; n < nn; ++n)
    it.ux[n] += relax * it.rx_old[n], it.uy[n] += relax * it.ry_old[n];
  it.last_relax = relax;
  if (!it.converged && k + 1 == def.picard_max_iterations)
    throw NumericalError(fmt::format(
        "Picard iterations did not converge in {} (relative velocity increment {:.3g} > {:.3g}; "
        "largest change {:.3g} m/s near {})",
        def.picard_max_iterations, it.increment, def.picard_tolerance, worst,
        where(P.x[std::min(worst_node, np - 1)], P.y[std::min(worst_node, np - 1)])));
}

}  // namespace gannet::fluid
