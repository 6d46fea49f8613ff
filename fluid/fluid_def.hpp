#pragma once
// FluidDef: every parameter of the PFEM fluid, with its default. Validated
// once, where the case file is read (cases/), and asserted again by the solver.

#include <string>

#include "common/vec2.hpp"

namespace gannet::fluid {

/// The wall boundary condition on the fluid velocity.
enum class WallCondition {
  /// The wall does not slip, and its boundary layer, far thinner than h at the Reynolds numbers
  /// of an impact, is modelled below the mesh (Stokes' first problem): the wall nodes slide with
  /// the fluid, and the layer's shear mu u / sqrt(pi nu t) (u the near-wall particles' slip, t
  /// the time the node has been wet) brakes those particles and loads the wall.
  no_slip,
  /// The paper's no slip: the wall nodes take the wall's velocity, which puts the boundary layer
  /// into the first layer of elements.
  no_slip_nodal,
  free_slip,  ///< the wall nodes take only the wall's normal velocity, with no shear
};

/// The linear solver behind the monolithic system: UMFPACK's direct LU, or FGMRES with a block
/// preconditioner (a CHOLMOD Schur Laplacian), which falls back to UMFPACK when it stalls.
enum class LinearSolverKind { umfpack, fgmres };

/// The PSPG parameter tau of an element of size h_e (the diameter of its area's circle).
enum class PspgTau {
  paper,     ///< tau = h_e / (2 U), Cerquaglia et al. 2017: it does not shrink with dt
  tezduyar,  ///< tau = ((2/dt)^2 + (2 U/h_e)^2 + (4 nu/h_e^2)^2)^(-1/2), Tezduyar and Shakib
};

/// Where the PSPG term acts. A free-surface node's pressure is imposed (p = 0), so its continuity
/// row is absent, and the PSPG terms of the elements around it no longer sum to zero over the
/// rows that remain: they carry area out of the fluid through its surface, in proportion to tau
/// and to the pressure gradient there (docs/validation.md, "What the failures are").
enum class PspgSurface {
  paper,         ///< the term in every element, Cerquaglia et al. 2017
  conservative,  ///< none in an element with a free-surface node (stabilised_elements)
};

/// The fluid's constitutive model.
enum class FluidModel {
  incompressible,       ///< div u = 0 (Cerquaglia et al. 2017)
  weakly_compressible,  ///< Tait's equation of state (fluid/eos.hpp): the shock of an impact
};

struct FluidDef {
  FluidModel model = FluidModel::incompressible;
  double density = 1000.0;    ///< rho, kg/m^3 (> 0); weakly compressible: rho0, at p = 0
  double viscosity = 1.0e-3;  ///< mu, Pa s (> 0)
  Vec2 gravity{0.0, 0.0};     ///< body force per unit mass, m/s^2
  double spacing = 0.0;       ///< h, the particle spacing, m (> 0, required)
  double alpha = 1.2;         ///< alpha-shape: keep a triangle whose circumradius < alpha h
  double omega = 0.5;         ///< add a particle in a triangle of area > (1 + omega) h^2/2
  double gamma = 0.5;         ///< remove one of two fluid particles closer than gamma h
  double contact_distance =
      0.4;  ///< a new triangle bridges a gap only under this times h (> u0 dt / h)
  /// The same for the first mesh only, multiple of h: a body seeded at rest against its walls
  /// (half a spacing off them or more) touches them from the start, while the gaps that open
  /// and close later are bridged only under contact_distance. 0: contact_distance.
  double initial_contact_distance = 0.0;
  double scaling_velocity = 0.0;  ///< U of the PSPG tau = h_e/(2U), m/s (> 0)
  /// Mass correction: the fraction of each fragment's area error (its area against the sum of
  /// its particles' reference volumes, Particles::volume) that the continuity equation sets out
  /// to restore per step, 0 to 1. Remeshing creates and destroys area at free surfaces and
  /// contacts, and the reference volumes keep the count. 0 turns it off.
  double mass_correction = 0.2;
  WallCondition wall_condition = WallCondition::no_slip;
  double picard_tolerance = 1.0e-6;  ///< relative velocity increment that ends Picard
  int picard_max_iterations = 10;    ///< Picard iterations before the step is declared failed
  LinearSolverKind linear_solver = LinearSolverKind::fgmres;
  PspgTau pspg_tau = PspgTau::paper;              ///< the form of the PSPG parameter
  PspgSurface pspg_surface = PspgSurface::paper;  ///< where the PSPG term acts
  /// The nominal time step, s (> 0; 0: each step's own). A shorter step (a retry, the last
  /// one) removes the divergence that remeshing leaves in u^n, and applies the mass correction,
  /// at the nominal step's rate, so that its pressure does not grow as 1/dt.
  double nominal_dt = 0.0;
  Box domain{{-1.0, -1.0}, {1.0, 1.0}};  ///< particles leaving this box are removed, m
  double sound_speed = 1483.0;  ///< weakly compressible: c0 at p = 0, m/s (> 0); water at 20 C
  double tait_exponent = 7.15;  ///< weakly compressible: Tait's gamma (>= 1); water
};

/// Returns an empty string when def is physically meaningful, otherwise what is wrong with it.
std::string check(const FluidDef& def);

}  // namespace gannet::fluid
