#pragma once
// Free slip (FluidDef::wall_condition): the wall nodes take only the wall's normal velocity, and
// the fluid slides along the wall. The slip a wall node carries from one step to the next is
// the fluid's tangential velocity relative to the wall there, m/s. Nodes are indexed as in Mesh.

#include <cstddef>
#include <vector>

#include "common/vec2.hpp"
#include "fluid/fluid_def.hpp"
#include "fluid/mesh.hpp"
#include "fluid/particles.hpp"
#include "fluid/system.hpp"
#include "fluid/wall.hpp"

namespace gannet::fluid {

/// A wall node whose two segments turn by more than 45 degrees is a corner.
constexpr double kCornerCosine = 0.70710678118654752;

/// The unit tangent of the wall at each wall node: the mean of its two segments' directions.
/// Zero where the wall has no one direction: at a corner (kCornerCosine), at the end of an open
/// polyline (which may meet another target's wall, as a piston meets the side walls of its
/// channel), and at a node of one or three segments or more. Such a node takes the wall's
/// velocity (number_dofs): sliding along a mean direction there would let the fluid through.
std::vector<Vec2> wall_tangents(const WallNodes& w);

/// Each wall node's slip at t^n, m/s: last_slip at its departure point c dt upstream (dt in s).
std::vector<double> departure_slip(const Particles& P, const WallNodes& w,
                                   const std::vector<char>& wet,
                                   const std::vector<double>& last_slip, const Mesh& mesh,
                                   const std::vector<Vec2>& tangents, double dt);

/// A wall nodes' field at t^n (`value`, one per node) at each wet node's departure point, as
/// departure_slip() takes the slip: the fluid that reaches a sliding wall node during the step
/// is that of the point c dt upstream (the weakly compressible fluid's pressure there).
std::vector<double> value_at_departure(const WallNodes& w, const std::vector<char>& wet,
                                       const std::vector<double>& last_slip,
                                       const std::vector<double>& value,
                                       const std::vector<Vec2>& tangents, double dt);

/// Adds departure_slip() along the t^n and t^{n+1} tangents to fields' u^n and to (ux, uy), m/s.
void add_departure_slip(NodalFields& fields, std::vector<double>& ux, std::vector<double>& uy,
                        const Particles& P, const Mesh& mesh, const WallNodes& old_walls,
                        const WallLoads& old_loads, const std::vector<double>& last_slip,
                        const std::vector<Vec2>& tangents, double dt);

/// The modelled no slip's boundary layer (Stokes' first problem). At each wet sliding wall
/// node, the shear mu u / delta over half its segments' length at t^{n+1}, u the tangential
/// velocity relative to the wall of the particles it shares triangles with at t^n (the flow
/// outside the layer), and delta such that the step's impulse is that of Stokes' shear
/// mu u / sqrt(pi nu t) from the node's wet time t (s, wet_time) to t + dt: about
/// sqrt(pi nu t), capped at the spacing h. The shear brakes those particles (in equal parts per
/// triangle) and pulls the wall along: the layer, far thinner than h, is the particles' fluid.
/// Explicit in u: k dt / m under 1e-2 for water at h = 1 mm and dt = 1 ms.
WallFriction boundary_layer_friction(const Mesh& mesh, const Particles& P, const WallNodes& walls,
                                     const std::vector<Vec2>& tangents,
                                     const std::vector<double>& wet_time, const FluidDef& def,
                                     double dt);

/// The slip at the end of the step, m/s: (ux, uy) at wall node np + j less the wall's velocity.
std::vector<double> end_slip(const WallNodes& walls, const std::vector<Vec2>& tangents,
                             const std::vector<char>& wet, const std::vector<double>& ux,
                             const std::vector<double>& uy, std::size_t np);

}  // namespace gannet::fluid
