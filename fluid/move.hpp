#pragma once
// The move, the last part of a step: the particles take the step's solution and move with it.

#include <vector>

#include "common/vec2.hpp"
#include "fluid/mesh.hpp"
#include "fluid/particles.hpp"

namespace gannet::fluid {

/// x += dt v, v the solution ux, uy (m/s) or, off the mesh, gravity's (m/s^2); sets the flags.
void move_particles(Particles& P, const Mesh& mesh, const std::vector<double>& ux,
                    const std::vector<double>& uy, const std::vector<double>& pr, double dt,
                    Vec2 gravity);

}  // namespace gannet::fluid
