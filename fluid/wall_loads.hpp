#pragma once
// The fluid's loads on the walls: the reaction at each wall node is the residual of its momentum
// rows, the force that the fluid puts on the target, N/m.

#include <vector>

#include "fluid/mesh.hpp"
#include "fluid/pspg.hpp"
#include "fluid/system.hpp"
#include "fluid/wall.hpp"

namespace gannet::fluid {

/// Sets loads (N/m, Pa) from nodal ux, uy (m/s), pr (Pa) on f; @pre loads.fx has nw entries.
void compute_loads(const Mesh& mesh, const NodalFields& f, const ElementParams& q,
                   const std::vector<double>& ux, const std::vector<double>& uy,
                   const std::vector<double>& pr, int iteration, WallLoads& loads);

}  // namespace gannet::fluid
