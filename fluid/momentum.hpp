#pragma once
// The mass the particles carry from one step to the next (Particles::mass), and with it the
// momentum.
//
// The step's solve keeps momentum exactly: with the lumped masses m_i of its configuration,
// sum m_i (u_i^{n+1} - u_i^n) is the impulse of the wall loads and of gravity. Between two steps
// the masses change (the remeshing adds, removes and merges particles, the alpha-shape and the
// contact test add and drop elements, the midpoint configuration moves), so sum m_i u_i^n on the
// new mesh is not the momentum the last step ended with: the hemispherical bird on the plate
// lost 2.5% of its momentum that way in its first 0.2 ms. So each particle carries the mass M_i
// of the last step's solve; the remeshing hands it on with the volume (merges add it up, a
// particle removed at the wall leaves it and its momentum to the particles that take its volume,
// a new particle starts with none); and the next step shifts u^n, by one velocity per fragment,
// so that each fragment's momentum on the new masses, sum m_i u_i^n, is its carried momentum,
// sum M_i u_i. A uniform shift is the smallest change that does it in the mass-weighted norm,
// and it has no divergence, so it does not disturb the pressure.
//
// Spray is left alone: the lumped masses of a fragment of a few particles (a film, a drop) are
// far from what its particles carried in the bulk (three particles alone make one triangle of
// a sixth of their share there), so its shift would fling it. Its momentum is then that of its
// own masses, and what the difference makes is a small term of the momentum balance.

#include <vector>

#include "fluid/mesh.hpp"
#include "fluid/particles.hpp"
#include "fluid/system.hpp"

namespace gannet::fluid {

/// The particles' lumped masses on the mesh over the nodal configuration (x, y) (particles,
/// then wall nodes, m), kg/m; 0 for a particle in no element. rho in kg/m^3.
std::vector<double> lumped_masses(const Mesh& mesh, const std::vector<double>& x,
                                  const std::vector<double>& y, double rho);

/// The same with each node's own density rho[n] (the weakly compressible fluid: rho(p)), kg/m^3;
/// a triangle's third at node n is rho[n] times a third of its area.
std::vector<double> lumped_masses(const Mesh& mesh, const std::vector<double>& x,
                                  const std::vector<double>& y, const std::vector<double>& rho);

/// Sets u^n of the particles (f.un, f.vn) to their velocity (P.vx, P.vy) plus their fragment's
/// shift, which makes sum m (u^n) over a fragment of kSprayParticles or more its carried momentum
/// sum P.mass (P.vx, P.vy), plus the surplus, carried less held, of the spray fragments whose
/// destination it is. @param m lumped_masses() on f's configuration. @param destinations
/// surplus_destinations() of the mesh, once per step.
void shift_to_carried_momentum(NodalFields& f, const Mesh& mesh, const Particles& P,
                               const std::vector<double>& m, const std::vector<int>& destinations);

/// The mass each particle carries out of the step (P.mass): m_i in an element (m on the
/// configuration of the step's loads); a particle off the mesh keeps its own, or takes rho V_i
/// (V_i its reference volume, or h^2 before it has one, h in m) when it has none.
void carry_masses(Particles& P, const Mesh& mesh, const std::vector<double>& m, double rho,
                  double h);

}  // namespace gannet::fluid
