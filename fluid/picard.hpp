#pragma once
// The Picard iterations of one step on the monolithic PSPG system: the iterate and its
// configuration, the first guess, the solve and Aitken's relaxation of the updates. Nodes are
// indexed as in Mesh: particles first, then wall nodes.

#include <Eigen/Core>
#include <vector>

#include "fluid/fluid_def.hpp"
#include "fluid/linear_solver.hpp"
#include "fluid/mesh.hpp"
#include "fluid/particles.hpp"
#include "fluid/system.hpp"
#include "fluid/wall.hpp"

namespace gannet::fluid {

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

/// u^n (walls: t^{n+1}) as first iterate, m/s; sets fields' u^n and p_start (walls: wall_p), Pa.
PicardState start_picard(const Particles& P, const WallNodes& old_walls, const WallNodes& walls,
                         const std::vector<double>& wall_p, NodalFields& fields,
                         std::vector<double>& p_start);

/// Sets f.x, f.y to the midpoint x^n + (dt/2) u of the iterate, m (dt in s; walls: their mean).
void set_midpoint_configuration(NodalFields& f, const Particles& P, const PicardState& it,
                                const WallNodes& old_walls, const WallNodes& walls, double dt);

/// Sets the midpoint configuration of the iterate; true when no element of it is inverted.
bool midpoint_configuration_valid(NodalFields& f, const Mesh& mesh, const Particles& P,
                                  const PicardState& it, const WallNodes& old_walls,
                                  const WallNodes& walls, double dt);

/// Halves the last update, at most 4 times, while the iterate's midpoint inverts an element.
void pull_back_inverted(NodalFields& f, const Mesh& mesh, const Particles& P, PicardState& it,
                        const WallNodes& old_walls, const WallNodes& walls, double dt);

/// Scales the first guess's particle velocities towards 0 until no midpoint element inverts.
void make_first_guess_valid(NodalFields& f, const Mesh& mesh, const Particles& P, PicardState& it,
                            const WallNodes& old_walls, const WallNodes& walls, double dt);

/// Solves the system into sol (on entry, the guess); throws NumericalError where it is not finite.
SolveStats solve_system(LinearSolver& solver, const PspgSystem& system, const DofMap& dofs,
                        const NodalFields& f, Eigen::VectorXd& sol);

/// Relaxes the iterate to iteration k's sol (velocity_floor, m/s); throws if the last fails.
void update_picard(PicardState& it, const Mesh& mesh, const DofMap& dofs,
                   const Eigen::VectorXd& sol, const FluidDef& def, const Particles& P,
                   double velocity_floor, int k);

}  // namespace gannet::fluid
