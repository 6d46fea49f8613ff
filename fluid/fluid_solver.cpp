#include "fluid/fluid_solver.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "common/error.hpp"
#include "fluid/eos.hpp"
#include "fluid/free_slip.hpp"
#include "fluid/linear_solver.hpp"
#include "fluid/momentum.hpp"
#include "fluid/move.hpp"
#include "fluid/particle_quality.hpp"
#include "fluid/picard.hpp"
#include "fluid/system.hpp"
#include "fluid/volume_correction.hpp"
#include "fluid/wall_loads.hpp"

namespace gannet::fluid {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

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
  const double first_contact =
      def_.initial_contact_distance > 0.0 ? def_.initial_contact_distance : def_.contact_distance;
  state_.mesh = build_mesh(P.x, P.y, walls.x, walls.y, walls.segments,
                           {def_.spacing, def_.alpha, first_contact});
  const Mesh& mesh = state_.mesh;
  for (std::size_t i = 0; i < P.size(); ++i)
    P.flags[i] = (mesh.free_surface[i] ? kFreeSurface : 0) | (mesh.in_element[i] ? kInElement : 0);
  set_missing_volumes(P, mesh, walls, def_.spacing);
  std::vector<double> masses = nodal_areas(P, mesh, walls, def_.spacing);  // m^2
  for (double& m : masses) m *= def_.density;
  carry_masses(P, mesh, masses, def_.density, def_.spacing);
  state_.loads.fx.assign(walls.size(), 0.0), state_.loads.fy.assign(walls.size(), 0.0);
  state_.loads.p.assign(walls.size(), 0.0), state_.loads.wet.assign(walls.size(), 0);
  state_.wall_slip.assign(walls.size(), 0.0);
  state_.wall_wet_time.assign(walls.size(), 0.0);
}

FluidSolver::~FluidSolver() = default;
FluidSolver::FluidSolver(FluidSolver&&) noexcept = default;
FluidSolver& FluidSolver::operator=(FluidSolver&&) noexcept = default;

// One step is its parts in order: remesh with particle quality (volume_correction,
// particle_quality), the mass correction's rates, the unknowns, the first guess (picard,
// free_slip), the Picard iterations, the loads (wall_loads), the wall slip and the move.
StepStats FluidSolver::step(double dt, const WallNodes& walls) {
  if (!state_.has_walls) initialize(walls);
  StepStats stats;
  State next = state_;
  if (next.walls.size() != walls.size())
    throw std::logic_error("FluidSolver::step: the number of wall nodes changed");
  const WallNodes& old_walls = next.walls;  // t^n
  Particles& P = next.particles;

  auto clock = Clock::now();
  set_missing_volumes(P, next.mesh, old_walls, def_.spacing);
  const FragmentsById previous_fragments = fragments_by_id(P, next.mesh);
  ParticleChanges changes;
  Mesh mesh = remesh(P, next.mesh, old_walls, walls, next.steps, def_, changes);
  stats.added = changes.added, stats.removed = changes.removed;
  stats.wall_corrections = changes.at_wall;
  stats.seconds_remesh = seconds_since(clock);
  std::vector<double> density_ratio;  // the weakly compressible fluid's rho(p^n)/rho0
  if (def_.model == FluidModel::weakly_compressible) {
    const Tait eos = Tait::of(def_);
    density_ratio.resize(P.size());
    for (std::size_t i = 0; i < P.size(); ++i) density_ratio[i] = eos.density(P.p[i]) / eos.rho0;
  }
  const std::vector<double> volume_change = volume_corrections(
      P, mesh, old_walls, def_.mass_correction, previous_fragments, density_ratio);
  const std::vector<int> spray_to = surplus_destinations(P, mesh);  // momentum's, as volume's

  // The unknowns and the system's pattern, once per remesh.
  clock = Clock::now();
  const std::size_t np = P.size(), nw = walls.size(), nn = np + nw;
  // The wall nodes slide under free slip and under the modelled no slip, whose boundary layer's
  // shear then acts on the particles next to them.
  const bool slip = def_.wall_condition != WallCondition::no_slip_nodal;
  const std::vector<Vec2> tangents =
      slip ? wall_tangents(walls) : std::vector<Vec2>{};  // at t^{n+1}
  const DofMap dofs = number_dofs(mesh, np, walls, tangents);
  stats.dofs = static_cast<std::size_t>(dofs.count);
  const bool schur = solver_->needs_schur();
  PspgSystem system(mesh, dofs, schur, def_.pspg_surface);
  solver_->new_pattern(dofs.is_pressure);
  stats.seconds_assemble += seconds_since(clock);

  // Nodal state: velocities of the iterate and of t^n; the first guess is the state at t^n.
  NodalFields fields;
  std::vector<double> p_start;  // Pa
  PicardState it = start_picard(P, old_walls, walls, next.loads.p, fields, p_start);
  if (slip)
    add_departure_slip(fields, it.ux, it.uy, P, mesh, old_walls, next.loads, next.wall_slip,
                       tangents, dt);
  // A step shorter than the nominal one removes the remeshing's divergence, and applies the
  // mass correction, at the nominal rate.
  const double removed = def_.nominal_dt > 0.0 ? std::min(1.0, dt / def_.nominal_dt) : 1.0;
  const ElementParams element_params{
      def_.density, def_.viscosity, def_.gravity.x, def_.gravity.y, def_.scaling_velocity,
      dt,           def_.pspg_tau,  removed};
  make_first_guess_valid(fields, mesh, P, it, old_walls, walls, dt);
  const WallFriction friction =
      def_.wall_condition == WallCondition::no_slip
          ? boundary_layer_friction(mesh, P, walls, tangents, next.wall_wet_time, def_, dt)
          : WallFriction{};
  Eigen::VectorXd sol = dofs.to_vector(it.ux, it.uy, p_start);
  // The weakly compressible fluid: each node's density at t^n, from its pressure then.
  const bool compressible = def_.model == FluidModel::weakly_compressible;
  const Tait tait = Tait::of(def_);
  if (compressible) {
    // A sliding wall node is passed by the fluid: its state at t^n is that of the fluid that
    // reaches it, from upstream, as its velocity is (add_departure_slip).
    if (slip) {
      const std::vector<double> wall_p(p_start.begin() + static_cast<std::ptrdiff_t>(np),
                                       p_start.end());
      const std::vector<double> arriving = value_at_departure(
          old_walls, next.loads.wet, next.wall_slip, wall_p, wall_tangents(old_walls), dt);
      std::copy(arriving.begin(), arriving.end(),
                p_start.begin() + static_cast<std::ptrdiff_t>(np));
    }
    fields.rho.resize(nn), fields.beta.resize(nn), fields.compression_rhs.resize(nn);
    for (std::size_t n = 0; n < nn; ++n) fields.rho[n] = tait.density(p_start[n]);
    fields.continuity_un = fields.un, fields.continuity_vn = fields.vn;
    for (std::size_t j = 0; j < nw; ++j)
      fields.continuity_un[np + j] = old_walls.vx[j],
                                fields.continuity_vn[np + j] = old_walls.vy[j];
  }
  auto masses_now = [&]() {
    return compressible ? lumped_masses(mesh, fields.x, fields.y, fields.rho)
                        : lumped_masses(mesh, fields.x, fields.y, def_.density);
  };

  const double velocity_floor = 1e-6 * def_.scaling_velocity * std::sqrt(static_cast<double>(nn));
  for (int k = 0; k < def_.picard_max_iterations && !it.converged; ++k) {
    clock = Clock::now();
    if (k > 0) pull_back_inverted(fields, mesh, P, it, old_walls, walls, dt);
    set_midpoint_configuration(fields, P, it, old_walls, walls, dt);
    shift_to_carried_momentum(fields, mesh, P, masses_now(), spray_to);
    if (compressible) {
      // (1/(gamma dt)) (ln(1 + p/B) - ln(1 + p^n/B)), linearised about the iterate's p*.
      std::copy_n(fields.un.begin(), np, fields.continuity_un.begin());
      std::copy_n(fields.vn.begin(), np, fields.continuity_vn.begin());
      const std::vector<double>& p_iterate = k == 0 ? p_start : it.pr;
      for (std::size_t n = 0; n < nn; ++n) {
        const double ps = p_iterate[n];
        const double beta = tait.compressibility(ps) / dt;
        fields.beta[n] = beta;
        fields.compression_rhs[n] =
            beta * ps - (tait.log_density(ps) - tait.log_density(p_start[n])) / dt;
      }
    }
    system.assemble(mesh, dofs, fields, element_params, volume_change, k, schur && k == 0,
                    friction.on_particles.empty() ? nullptr : &friction);
    stats.seconds_assemble += seconds_since(clock);

    clock = Clock::now();
    const SolveStats solved = solve_system(*solver_, system, dofs, fields, sol);
    stats.factorizations += solved.factorizations;
    stats.linear_iterations += solved.iterations;
    stats.linear_fallbacks += solved.fallbacks;
    stats.seconds_solve += seconds_since(clock);

    update_picard(it, mesh, dofs, sol, def_, P, velocity_floor, k);
    stats.picard_iterations = k + 1, stats.picard_increment = it.increment;
  }

  clock = Clock::now();
  set_midpoint_configuration(fields, P, it, old_walls, walls, dt);
  const std::vector<double> masses = masses_now();
  shift_to_carried_momentum(fields, mesh, P, masses, spray_to);
  compute_loads(mesh, fields, element_params, it.ux, it.uy, it.pr, def_.picard_max_iterations,
                next.loads);
  for (std::size_t j = 0; j < friction.on_walls.size(); ++j)
    next.loads.fx[j] += friction.on_walls[j].x, next.loads.fy[j] += friction.on_walls[j].y;
  if (slip) next.wall_slip = end_slip(walls, tangents, next.loads.wet, it.ux, it.uy, np);
  for (std::size_t j = 0; j < nw; ++j)
    next.wall_wet_time[j] = next.loads.wet[j] ? next.wall_wet_time[j] + dt : 0.0;
  next.x_before = P.x, next.y_before = P.y;
  move_particles(P, mesh, it.ux, it.uy, it.pr, dt, def_.gravity);
  carry_masses(P, mesh, masses, def_.density, def_.spacing);
  next.mesh = std::move(mesh);
  next.walls = walls;
  ++next.steps;
  stats.seconds_move = seconds_since(clock);
  state_ = std::move(next);
  return stats;
}

double FluidSolver::area() const {
  return mesh_area(state_.mesh, state_.particles.x, state_.particles.y, state_.walls.x,
                   state_.walls.y);
}

double FluidSolver::mass() const {
  const Particles& P = state_.particles;
  const Mesh& mesh = state_.mesh;
  const WallNodes& w = state_.walls;
  const std::size_t np = P.size();
  if (def_.model == FluidModel::incompressible) return def_.density * area();
  const Tait tait = Tait::of(def_);
  double m = 0.0;
  for (const auto& t : mesh.triangles) {
    double rho = 0.0;
    std::array<Vec2, 3> v;
    for (int k = 0; k < 3; ++k) {
      const auto n = static_cast<std::size_t>(t[k]);
      const bool wall = n >= np;
      v[k] = wall ? Vec2{w.x[n - np], w.y[n - np]} : Vec2{P.x[n], P.y[n]};
      rho += tait.density(wall ? state_.loads.p[n - np] : P.p[n]) / 3.0;
    }
    m += rho * signed_area(v[0].x, v[0].y, v[1].x, v[1].y, v[2].x, v[2].y);
  }
  return m;
}

double FluidSolver::reference_volume() const {
  double v = 0.0;
  for (double vi : state_.particles.volume) v += std::max(vi, 0.0);
  return v;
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
  Vec2 m{0.0, 0.0};
  for (std::size_t i = 0; i < P.size(); ++i) m = m + P.mass[i] * Vec2{P.vx[i], P.vy[i]};
  return m;
}

}  // namespace gannet::fluid
