#pragma once
// The scenario builder: a resolved CaseDef becomes particles, targets and a coupled simulation.

#include <memory>

#include "cases/case_def.hpp"
#include "coupling/simulation.hpp"
#include "fluid/particles.hpp"

namespace gannet::cases {

/// Seeds a body's particles on a lattice of spacing close to h, m, corners included, so that the
/// lattice's triangles cover exactly the body's area.
fluid::Particles seed_body(const BodyDef& body, double h);

/// Builds the simulation of a resolved case. @pre def was resolved by resolve_case().
std::unique_ptr<coupling::Simulation> build_simulation(const CaseDef& def);

}  // namespace gannet::cases
