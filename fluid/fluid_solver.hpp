#pragma once
// The PFEM fluid: one time step is remesh, solve (Picard on the monolithic PSPG system), loads
// and move (docs/design.md, "One time step"), each part in its own file: volume_correction,
// particle_quality, picard, free_slip, wall_loads and move. It knows the targets only as
// WallNodes.

#include <memory>
#include <string>

#include "fluid/fluid_def.hpp"
#include "fluid/mesh.hpp"
#include "fluid/particle_quality.hpp"  // kWallClearance, which the coupling reads
#include "fluid/particles.hpp"
#include "fluid/wall.hpp"

namespace gannet::fluid {

class LinearSolver;

/// What one step did and what it cost.
struct StepStats {
  int picard_iterations = 0;      ///< iterations of the accepted solve
  double picard_increment = 0.0;  ///< last relative velocity increment
  int added = 0;                  ///< particles added in too-large elements
  int removed = 0;                ///< particles removed: too close or out of the domain box
  int wall_corrections = 0;       ///< particles removed at the wall (k*WallClearance), of `removed`
  int factorizations = 0;         ///< numerical factorizations (the others reuse one, refined)
  int linear_iterations = 0;      ///< Krylov iterations of the linear solves (0 when direct)
  int linear_fallbacks = 0;       ///< linear solves that FGMRES handed to UMFPACK
  std::size_t dofs = 0;           ///< unknowns of the monolithic system
  double seconds_remesh = 0.0;    ///< wall time of remeshing and particle quality, s
  double seconds_assemble = 0.0;  ///< wall time of assembly, s
  double seconds_solve = 0.0;     ///< wall time of factorizations and solves, s
  double seconds_move = 0.0;      ///< wall time of loads and particle motion, s
};

class FluidSolver {
 public:
  /// @pre check(def) is empty and particles lie inside def.domain.
  FluidSolver(const FluidDef& def, Particles particles);
  ~FluidSolver();
  FluidSolver(FluidSolver&&) noexcept;
  FluidSolver& operator=(FluidSolver&&) noexcept;

  /// Builds the initial mesh with the walls at t = 0; step() calls it if it was not called.
  void initialize(const WallNodes& walls);

  /// Advances t^n -> t^n + dt with the walls at t^{n+1}. On failure (Picard not converged, a
  /// non-finite value, an inverted element) throws NumericalError and leaves the state unchanged.
  StepStats step(double dt, const WallNodes& walls);

  const FluidDef& def() const { return def_; }
  /// The particles at the end of the last step.
  const Particles& particles() const { return state_.particles; }
  /// The mesh of the last step, over the particles' current positions and the last walls.
  const Mesh& mesh() const { return state_.mesh; }
  /// The wall positions that the last step ended with, m.
  const WallNodes& walls() const { return state_.walls; }
  /// The fluid's loads on the wall nodes in the last step.
  const WallLoads& wall_loads() const { return state_.loads; }
  /// Area of the fluid domain (the kept triangles), m^2 (per metre of depth: m^3/m).
  double area() const;
  /// The sum of the particles' reference volumes, m^2: the initial area less the fluid that
  /// left the domain box, whatever the mesh does (Particles::volume).
  double reference_volume() const;
  /// The fluid's mass, kg/m: the sum over the mesh of each triangle's area times the mean of its
  /// vertices' densities (rho for the incompressible fluid; rho(p) for the weakly compressible).
  double mass() const;
  /// Kinetic energy of the particles, with lumped nodal masses, J/m.
  double kinetic_energy() const;
  /// Momentum of the particles, kg m/s per metre: their velocities times the masses they carry
  /// out of the last step (fluid/momentum.hpp), the lumped masses of its solve.
  Vec2 momentum() const;

  /// Penetration recovery (coupling/ asks the targets, docs/design.md, "One time step"): f(x0, y0,
  /// x, y) gets every particle's position before (x0, y0) and after (x, y) the last move, m, in
  /// particles() order, may correct x and y in place, and returns how many it moved. The mesh
  /// is not rebuilt: the next step remeshes anyway. Returns f's count.
  template <class F>
  std::size_t recover_last_move(F&& f) {
    Particles& P = state_.particles;
    if (state_.x_before.size() != P.size()) return 0;  // no move yet
    return f(state_.x_before, state_.y_before, P.x, P.y);
  }

  /// Everything a step changes, for checkpoints of implicit coupling and for retries.
  struct State {
    Particles particles;
    std::vector<double> x_before, y_before;  ///< positions before the last move, m
    Mesh mesh;
    WallNodes walls;  ///< walls as last seen (t^n for the next step)
    WallLoads loads;
    /// Free slip: the fluid's tangential velocity relative to the wall at each wall node at the
    /// end of the last step, m/s (0 where the node was dry).
    std::vector<double> wall_slip;
    /// How long each wall node has been wet without a break, s (the age of its boundary layer).
    std::vector<double> wall_wet_time;
    bool has_walls = false;
    long steps = 0;
  };
  const State& save_state() const { return state_; }
  void restore_state(const State& s) { state_ = s; }

 private:
  FluidDef def_;
  State state_;
  std::unique_ptr<LinearSolver> solver_;
};

}  // namespace gannet::fluid
