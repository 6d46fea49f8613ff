#include "fluid/fluid_solver.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

#include "common/error.hpp"
#include "fluid/linear_solver.hpp"
#include "fluid/pspg.hpp"
#include "fluid/system.hpp"

namespace gannet::fluid {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Steps between two Hilbert reorderings of the particle arrays.
constexpr long kReorderInterval = 10;

/// The unit tangent of the wall at each wall node: the mean of its segments' directions.
std::vector<Vec2> wall_tangents(const WallNodes& w) {
  std::vector<Vec2> t(w.size(), Vec2{0.0, 0.0});
  for (const auto& s : w.segments) {
    Vec2 d{w.x[s[1]] - w.x[s[0]], w.y[s[1]] - w.y[s[0]]};
    const double len = norm(d);
    if (len <= 0.0) continue;
    d = (1.0 / len) * d;
    t[s[0]] = t[s[0]] + d;
    t[s[1]] = t[s[1]] + d;
  }
  for (auto& v : t) {
    const double len = norm(v);
    v = len > 0.0 ? (1.0 / len) * v : Vec2{1.0, 0.0};
  }
  return t;
}

/// Marks for removal each particle of a fluid-wall triangle that is closer than `clearance` to a
/// wall segment next to that triangle's wall nodes, or behind it. Returns how many.
int remove_at_wall(const Particles& P, const Mesh& mesh, const WallNodes& w, double clearance,
                   std::vector<char>& keep) {
  const std::size_t np = P.size();
  const WallAdjacency adjacency(w.size(), w.segments);
  int count = 0;
  for (const auto& t : mesh.triangles)
    for (int wn : t) {
      if (!mesh.is_wall(wn)) continue;
      const int j = wn - static_cast<int>(np);
      for (int k = adjacency.start[j]; k < adjacency.start[j + 1]; ++k) {
        const auto [a, b] = w.segments[adjacency.segment[k]];
        const Vec2 A{w.x[a], w.y[a]}, B{w.x[b], w.y[b]};
        const Vec2 ab = B - A;
        const double len = norm(ab);
        if (len <= 0.0) continue;
        const Vec2 n{-ab.y / len, ab.x / len};  // towards the fluid
        for (int i : t) {
          if (mesh.is_wall(i) || !keep[i]) continue;
          const Vec2 p{P.x[i], P.y[i]};
          const double along = dot(p - A, ab) / (len * len);
          const double s = dot(p - A, n);
          if (along < 0.0 || along > 1.0 || s >= clearance || s < -len) continue;
          keep[i] = 0;
          ++count;
        }
      }
    }
  return count;
}

/// Particle quality control (DESIGN.md step 6), on the mesh at t^n. Of two particles closer than
/// gamma h one is removed (an interior one rather than a free-surface one; two free-surface
/// particles merge at their midpoint, so the surface stays put). A particle is added at the
/// centroid of each element larger than (1 + omega) h^2 / 2, and at the midpoint of each free
/// boundary edge longer than (1 + omega) h, before stretching makes the alpha test drop it.
/// Returns {added, removed}.
std::pair<int, int> improve_particles(Particles& P, const Mesh& mesh, const WallNodes& w,
                                      const FluidDef& def, int& at_wall) {
  const std::size_t np = P.size();
  std::vector<char> keep(np, 1);
  const double min_distance = def.gamma * def.spacing;
  at_wall = remove_at_wall(P, mesh, w, kWallClearance * def.spacing, keep);
  int removed = at_wall;
  for (const auto& t : mesh.triangles)
    for (int e = 0; e < 3; ++e) {
      const int a = t[e], b = t[(e + 1) % 3];
      if (mesh.is_wall(a) || mesh.is_wall(b) || !keep[a] || !keep[b]) continue;
      if (std::hypot(P.x[a] - P.x[b], P.y[a] - P.y[b]) >= min_distance) continue;
      int victim = std::max(a, b);
      if (mesh.free_surface[a] != mesh.free_surface[b]) {
        victim = mesh.free_surface[a] ? b : a;
      } else if (mesh.free_surface[a]) {
        const int kept = a + b - victim;
        P.x[kept] = 0.5 * (P.x[a] + P.x[b]), P.y[kept] = 0.5 * (P.y[a] + P.y[b]);
        P.vx[kept] = 0.5 * (P.vx[a] + P.vx[b]), P.vy[kept] = 0.5 * (P.vy[a] + P.vy[b]);
      }
      keep[victim] = 0;
      ++removed;
    }

  // A new particle takes the mean velocity and pressure of the particles around it. Wall nodes
  // give its position but not its velocity: the boundary layer is far thinner than h, so the
  // wall's velocity would only brake the fluid that slides along it.
  Particles added;
  auto add_mean = [&](const int* nodes, int count) {
    double x = 0, y = 0, vx = 0, vy = 0, p = 0;
    int particles = 0;
    for (int k = 0; k < count; ++k) {
      const int n = nodes[k];
      if (mesh.is_wall(n)) {
        x += w.x[n - np], y += w.y[n - np];
        continue;
      }
      if (!keep[n]) return;
      x += P.x[n], y += P.y[n], vx += P.vx[n], vy += P.vy[n], p += P.p[n];
      ++particles;
    }
    // An edge between two wall nodes that is not a wall segment (it cuts across a narrow part
    // of a solid, as near a leading edge's tail) has no fluid to take from: never fill it.
    if (particles == 0) return;
    added.push_back(x / count, y / count, vx / particles, vy / particles, p / particles);
  };
  auto position = [&](int n) { return mesh.is_wall(n) ? Vec2{w.x[n - np], w.y[n - np]} : Vec2{P.x[n], P.y[n]}; };
  const double h = def.spacing;
  const double max_area = (1.0 + def.omega) * 0.5 * h * h, max_edge = (1.0 + def.omega) * h;
  for (const auto& t : mesh.triangles) {
    const Vec2 a = position(t[0]), b = position(t[1]), c = position(t[2]);
    if (signed_area(a.x, a.y, b.x, b.y, c.x, c.y) > max_area) add_mean(t.data(), 3);
  }
  for (const auto& e : mesh.free_edges)
    if (norm(position(e[1]) - position(e[0])) > max_edge) add_mean(e.data(), 2);
  if (removed > 0) P.compact(keep);
  for (std::size_t i = 0; i < added.size(); ++i)
    P.push_back(added.x[i], added.y[i], added.vx[i], added.vy[i], added.p[i]);
  return {static_cast<int>(added.size()), removed};
}

/// Removes the particles outside the domain box; returns how many.
int remove_outside(Particles& P, const Box& box) {
  std::vector<char> keep(P.size());
  int removed = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    keep[i] = box.contains({P.x[i], P.y[i]});
    removed += !keep[i];
  }
  if (removed > 0) P.compact(keep);
  return removed;
}

/// Area of the mesh's triangles with particles at (px, py) and walls at (wx, wy), m^2.
double mesh_area(const Mesh& mesh, const std::vector<double>& px, const std::vector<double>& py,
                 const std::vector<double>& wx, const std::vector<double>& wy) {
  const std::size_t np = px.size();
  auto X = [&](int n) { return mesh.is_wall(n) ? Vec2{wx[n - np], wy[n - np]} : Vec2{px[n], py[n]}; };
  double total = 0.0;
  for (const auto& t : mesh.triangles) {
    const Vec2 a = X(t[0]), b = X(t[1]), c = X(t[2]);
    total += signed_area(a.x, a.y, b.x, b.y, c.x, c.y);
  }
  return total;
}

std::string where(double x, double y) { return fmt::format("({:.6g}, {:.6g}) m", x, y); }

}  // namespace

FluidSolver::FluidSolver(const FluidDef& def, Particles particles)
    : def_(def), solver_(make_linear_solver(def.linear_solver)) {
  GANNET_ASSERT(check(def).empty());
  state_.particles = std::move(particles);
  Particles& P = state_.particles;
  P.flags.resize(P.size(), 0);
  if (P.id.size() != P.size()) {
    P.id.resize(P.size());
    std::iota(P.id.begin(), P.id.end(), std::uint64_t{0});
    P.next_id = P.size();
  }
  state_.mesh.particle_count = state_.particles.size();
}

void FluidSolver::initialize(const WallNodes& walls) {
  state_.walls = walls;
  state_.has_walls = true;
  Particles& P = state_.particles;
  state_.mesh = build_mesh(P.x, P.y, walls.x, walls.y, walls.segments,
                           {def_.spacing, def_.alpha, def_.contact_distance});
  const Mesh& mesh = state_.mesh;
  for (std::size_t i = 0; i < P.size(); ++i)
    P.flags[i] = (mesh.free_surface[i] ? kFreeSurface : 0) | (mesh.in_element[i] ? kInElement : 0);
  state_.loads.fx.assign(walls.size(), 0.0), state_.loads.fy.assign(walls.size(), 0.0);
  state_.loads.p.assign(walls.size(), 0.0), state_.loads.wet.assign(walls.size(), 0);
}

FluidSolver::~FluidSolver() = default;
FluidSolver::FluidSolver(FluidSolver&&) noexcept = default;
FluidSolver& FluidSolver::operator=(FluidSolver&&) noexcept = default;

namespace {

/// The velocity and pressure iterates of one step's Picard iterations, per node (particles,
/// then wall nodes), with the last two velocity updates for Aitken's relaxation.
struct PicardState {
  std::vector<double> ux, uy;                  ///< velocity iterate u^{n+1}, m/s
  std::vector<double> pr;                      ///< pressure iterate, Pa
  std::vector<double> rx, ry, rx_old, ry_old;  ///< this and the last velocity update, m/s
  double omega = 1.0;                          ///< Aitken's relaxation factor
  double last_relax = 0.0;                     ///< the relaxation of the last update
  double increment = 1.0;                      ///< relative velocity increment of the last update
  bool converged = false;
};

/// Remesh at t^n, with particle quality control (DESIGN.md steps 2 and 6): removes particles
/// that left the domain, reorders them now and then, meshes, improves, and meshes again if the
/// particles changed.
Mesh remesh(FluidSolver::State& next, const WallNodes& walls, const FluidDef& def, StepStats& stats) {
  const WallNodes& old_walls = next.walls;  // t^n
  Particles& P = next.particles;
  const Domain previous = domain_of(next.mesh, P.x, P.y, old_walls.x, old_walls.y);
  stats.removed += remove_outside(P, def.domain);
  if (next.steps % kReorderInterval == 0) P.permute(hilbert_order(P.x, P.y));
  const MeshParams mesh_params{def.spacing, def.alpha, def.contact_distance};
  Mesh mesh = build_mesh(P.x, P.y, old_walls.x, old_walls.y, walls.segments, mesh_params, &previous);
  const auto [added, removed] = improve_particles(P, mesh, old_walls, def, stats.wall_corrections);
  stats.added += added, stats.removed += removed;
  if (added > 0 || removed > 0)
    mesh = build_mesh(P.x, P.y, old_walls.x, old_walls.y, walls.segments, mesh_params, &previous);
  return mesh;
}

/// The operators are evaluated on the midpoint configuration x^n + (dt/2) u^{n+1}. The area of a
/// linear triangle is quadratic in its vertices, so the midpoint rule is exact for it: a
/// discretely divergence-free velocity then moves every element from x^n to x^{n+1} at constant
/// area. On the end configuration x^{n+1}, as in plain implicit Euler, straining flow would gain
/// area at each step by (dt |grad u|)^2.
void set_midpoint_configuration(NodalFields& f, const Particles& P, const PicardState& it,
                                const WallNodes& old_walls, const WallNodes& walls, double dt) {
  const std::size_t np = P.size(), nw = walls.size();
  for (std::size_t i = 0; i < np; ++i) f.x[i] = P.x[i] + 0.5 * dt * it.ux[i], f.y[i] = P.y[i] + 0.5 * dt * it.uy[i];
  for (std::size_t j = 0; j < nw; ++j)
    f.x[np + j] = 0.5 * (old_walls.x[j] + walls.x[j]), f.y[np + j] = 0.5 * (old_walls.y[j] + walls.y[j]);
}

/// An iterate that inverts an element (an impact can overshoot) is pulled back towards the
/// previous one, halving the last update, at most 4 times; the assembly reports what remains.
void pull_back_inverted(NodalFields& f, const Mesh& mesh, const Particles& P, PicardState& it,
                        const WallNodes& old_walls, const WallNodes& walls, double dt) {
  auto configuration_valid = [&] {
    set_midpoint_configuration(f, P, it, old_walls, walls, dt);
    for (const auto& t : mesh.triangles)
      if (signed_area(f.x[t[0]], f.y[t[0]], f.x[t[1]], f.y[t[1]], f.x[t[2]], f.y[t[2]]) <= 0.0) return false;
    return true;
  };
  for (int back = 0; back < 4 && !configuration_valid(); ++back) {
    it.last_relax *= 0.5;
    for (std::size_t n = 0; n < it.ux.size(); ++n)
      it.ux[n] -= it.last_relax * it.rx_old[n], it.uy[n] -= it.last_relax * it.ry_old[n];
  }
}

/// Solves the assembled system into sol (on entry, the initial guess) and checks that the
/// solution is finite, naming where it is not.
void solve_system(LinearSolver& solver, const PspgSystem& system, const DofMap& dofs,
                  const NodalFields& f, Eigen::VectorXd& sol, StepStats& stats) {
  const SolveStats s = solver.solve(system.matrix(), system.schur(), system.rhs(), sol);
  stats.factorizations += s.factorizations;
  stats.linear_iterations += s.iterations;
  stats.linear_fallbacks += s.fallbacks;
  if (sol.allFinite()) return;
  for (std::size_t n = 0; n < dofs.nodes.size(); ++n)
    for (int dof : {dofs.nodes[n].u[0], dofs.nodes[n].u[1], dofs.nodes[n].p})
      if (dof >= 0 && !std::isfinite(sol[dof]))
        throw NumericalError(fmt::format("a non-finite value in the solution near {}", where(f.x[n], f.y[n])));
  throw NumericalError(fmt::format("{} gave a non-finite solution", solver.name()));
}

/// Picard with Aitken's dynamic relaxation: the geometry makes the fixed point converge only
/// linearly (a factor 0.3 per iteration at an impact); Aitken's factor omega extrapolates it.
/// Updates the iterate from the solution of iteration k; throws NumericalError when the last
/// iteration did not converge.
void update_picard(PicardState& it, const Mesh& mesh, const DofMap& dofs, const Eigen::VectorXd& sol,
                   const FluidDef& def, const Particles& P, double velocity_floor, int k, StepStats& stats) {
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
    it.omega = den > 0.0 ? std::clamp(-it.omega * num / den, 0.1, 1.0) : 1.0;
  }
  std::swap(it.rx, it.rx_old), std::swap(it.ry, it.ry_old);
  it.increment = std::sqrt(change2) / std::max(std::sqrt(size2), velocity_floor);
  stats.picard_iterations = k + 1;
  stats.picard_increment = it.increment;
  it.converged = it.increment < def.picard_tolerance;
  const double relax = it.converged ? 1.0 : it.omega;  // a converged step keeps the solve's own u
  for (std::size_t n = 0; n < nn; ++n) it.ux[n] += relax * it.rx_old[n], it.uy[n] += relax * it.ry_old[n];
  it.last_relax = relax;
  if (!it.converged && k + 1 == def.picard_max_iterations)
    throw NumericalError(fmt::format(
        "Picard iterations did not converge in {} (relative velocity increment {:.3g} > {:.3g}; "
        "largest change {:.3g} m/s near {})",
        def.picard_max_iterations, it.increment, def.picard_tolerance, worst,
        where(P.x[std::min(worst_node, np - 1)], P.y[std::min(worst_node, np - 1)])));
}

/// Loads: the reaction at each wall node is the residual of its momentum rows (DESIGN step 4),
/// on the configuration of the fields; `iteration` is for the message of an inverted element.
void compute_loads(const Mesh& mesh, const NodalFields& f, const ElementParams& q,
                   const PicardState& it, int iteration, WallLoads& loads) {
  const std::size_t np = mesh.particle_count, nw = loads.fx.size();
  loads.fx.assign(nw, 0.0), loads.fy.assign(nw, 0.0), loads.p.assign(nw, 0.0), loads.wet.assign(nw, 0);
  for (const auto& t : mesh.triangles) {
    if (!mesh.is_wall(t[0]) && !mesh.is_wall(t[1]) && !mesh.is_wall(t[2])) continue;
    const ElementSystem es = element_system(t, f, q, iteration);
    std::array<double, 9> state;
    for (int a = 0; a < 3; ++a)
      state[3 * a] = it.ux[t[a]], state[3 * a + 1] = it.uy[t[a]], state[3 * a + 2] = it.pr[t[a]];
    const auto r = momentum_residual(es, state);
    for (int a = 0; a < 3; ++a)
      if (mesh.is_wall(t[a])) {
        const std::size_t j = t[a] - np;
        loads.fx[j] -= r[2 * a], loads.fy[j] -= r[2 * a + 1];
      }
  }
  for (std::size_t j = 0; j < nw; ++j)
    if (mesh.in_element[np + j]) loads.wet[j] = 1, loads.p[j] = it.pr[np + j];
}

/// Move (DESIGN step 6): x^{n+1} = x^n + dt v^{n+1}; free particles fly under gravity. Sets the
/// particle flags from the mesh.
void move_particles(FluidSolver::State& next, const Mesh& mesh, const PicardState& it, double dt,
                    Vec2 gravity) {
  Particles& P = next.particles;
  next.x_before = P.x, next.y_before = P.y;
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (mesh.in_element[i]) {
      P.vx[i] = it.ux[i], P.vy[i] = it.uy[i], P.p[i] = it.pr[i];
    } else {
      P.vx[i] += dt * gravity.x, P.vy[i] += dt * gravity.y, P.p[i] = 0.0;
    }
    const double x_before = P.x[i], y_before = P.y[i];
    P.x[i] += dt * P.vx[i], P.y[i] += dt * P.vy[i];
    if (!std::isfinite(P.x[i]) || !std::isfinite(P.y[i]) || !std::isfinite(P.vx[i]) || !std::isfinite(P.vy[i]))
      throw NumericalError(fmt::format("particle {} has a non-finite {} after the move, from {}",
                                       P.id[i], std::isfinite(P.vx[i]) && std::isfinite(P.vy[i]) ? "position" : "velocity",
                                       where(x_before, y_before)));
    std::uint8_t flag = 0;
    if (mesh.free_surface[i]) flag |= kFreeSurface;
    if (mesh.in_element[i]) flag |= kInElement;
    P.flags[i] = flag;
  }
  for (const auto& t : mesh.triangles)
    if (mesh.is_wall(t[0]) || mesh.is_wall(t[1]) || mesh.is_wall(t[2]))
      for (int n : t)
        if (!mesh.is_wall(n)) P.flags[n] |= kContact;
}

}  // namespace

StepStats FluidSolver::step(double dt, const WallNodes& walls) {
  if (!state_.has_walls) initialize(walls);
  StepStats stats;
  State next = state_;
  if (next.walls.size() != walls.size())
    throw std::logic_error("FluidSolver::step: the number of wall nodes changed");
  const WallNodes& old_walls = next.walls;  // t^n
  Particles& P = next.particles;

  auto clock = Clock::now();
  Mesh mesh = remesh(next, walls, def_, stats);
  stats.seconds_remesh = seconds_since(clock);

  // The unknowns and the system's pattern, once per remesh.
  clock = Clock::now();
  const std::size_t np = P.size(), nw = walls.size(), nn = np + nw;
  const bool slip = def_.wall_condition == WallCondition::free_slip;
  const DofMap dofs = number_dofs(mesh, np, walls, slip ? wall_tangents(walls) : std::vector<Vec2>{});
  stats.dofs = static_cast<std::size_t>(dofs.count);
  const bool schur = solver_->needs_schur();
  PspgSystem system(mesh, dofs, schur);
  solver_->new_pattern(dofs.is_pressure);
  stats.seconds_assemble += seconds_since(clock);

  // Nodal state: velocities of the iterate and of t^n; the first guess is the state at t^n.
  PicardState it;
  it.ux.resize(nn), it.uy.resize(nn), it.pr.assign(nn, 0.0);
  it.rx.assign(nn, 0.0), it.ry.assign(nn, 0.0), it.rx_old.assign(nn, 0.0), it.ry_old.assign(nn, 0.0);
  NodalFields fields{std::vector<double>(nn), std::vector<double>(nn), std::vector<double>(nn),
                     std::vector<double>(nn)};
  std::vector<double> p_start(nn);  // Pa
  for (std::size_t i = 0; i < np; ++i)
    it.ux[i] = fields.un[i] = P.vx[i], it.uy[i] = fields.vn[i] = P.vy[i], p_start[i] = P.p[i];
  for (std::size_t j = 0; j < nw; ++j) {
    it.ux[np + j] = walls.vx[j], it.uy[np + j] = walls.vy[j];
    fields.un[np + j] = old_walls.vx[j], fields.vn[np + j] = old_walls.vy[j];
    p_start[np + j] = next.loads.p[j];
  }
  Eigen::VectorXd sol = dofs.to_vector(it.ux, it.uy, p_start);

  const ElementParams element_params{def_.density, def_.viscosity, def_.gravity.x,
                                     def_.gravity.y, def_.scaling_velocity, dt};
  const double velocity_floor = 1e-6 * def_.scaling_velocity * std::sqrt(static_cast<double>(nn));
  for (int k = 0; k < def_.picard_max_iterations && !it.converged; ++k) {
    clock = Clock::now();
    if (k > 0) pull_back_inverted(fields, mesh, P, it, old_walls, walls, dt);
    set_midpoint_configuration(fields, P, it, old_walls, walls, dt);
    system.assemble(mesh, dofs, fields, element_params, k, schur && k == 0);
    stats.seconds_assemble += seconds_since(clock);

    clock = Clock::now();
    solve_system(*solver_, system, dofs, fields, sol, stats);
    stats.seconds_solve += seconds_since(clock);

    update_picard(it, mesh, dofs, sol, def_, P, velocity_floor, k, stats);
  }

  clock = Clock::now();
  set_midpoint_configuration(fields, P, it, old_walls, walls, dt);
  compute_loads(mesh, fields, element_params, it, def_.picard_max_iterations, next.loads);
  move_particles(next, mesh, it, dt, def_.gravity);
  next.mesh = std::move(mesh);
  next.walls = walls;
  ++next.steps;
  stats.seconds_move = seconds_since(clock);
  state_ = std::move(next);
  return stats;
}

namespace {
/// Lumped nodal areas of the particles, m^2; a particle outside every element gets h^2.
std::vector<double> nodal_areas(const Particles& P, const Mesh& mesh, const WallNodes& w, double h) {
  const std::size_t np = P.size();
  std::vector<double> a(np, 0.0);
  auto X = [&](int n) { return mesh.is_wall(n) ? Vec2{w.x[n - np], w.y[n - np]} : Vec2{P.x[n], P.y[n]}; };
  for (const auto& t : mesh.triangles) {
    const Vec2 p0 = X(t[0]), p1 = X(t[1]), p2 = X(t[2]);
    const double third = signed_area(p0.x, p0.y, p1.x, p1.y, p2.x, p2.y) / 3.0;
    for (int n : t)
      if (!mesh.is_wall(n)) a[n] += third;
  }
  for (std::size_t i = 0; i < np; ++i)
    if (i >= mesh.in_element.size() || !mesh.in_element[i]) a[i] = h * h;
  return a;
}
}  // namespace

double FluidSolver::area() const {
  return mesh_area(state_.mesh, state_.particles.x, state_.particles.y, state_.walls.x, state_.walls.y);
}

double FluidSolver::kinetic_energy() const {
  const Particles& P = state_.particles;
  const auto a = nodal_areas(P, state_.mesh, state_.walls, def_.spacing);
  double e = 0.0;
  for (std::size_t i = 0; i < P.size(); ++i) e += a[i] * (P.vx[i] * P.vx[i] + P.vy[i] * P.vy[i]);
  return 0.5 * def_.density * e;
}

Vec2 FluidSolver::momentum() const {
  const Particles& P = state_.particles;
  const auto a = nodal_areas(P, state_.mesh, state_.walls, def_.spacing);
  Vec2 m{0.0, 0.0};
  for (std::size_t i = 0; i < P.size(); ++i) m = m + (def_.density * a[i]) * Vec2{P.vx[i], P.vy[i]};
  return m;
}

}  // namespace gannet::fluid
