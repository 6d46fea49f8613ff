#pragma once
// Particle quality control, on the mesh of t^n: particles that leave the domain box, come too
// close to a wall or to each other are removed, and particles are added where elements grow too
// large. Reference volumes (Particles::volume) move with the fluid they stand for, so every rule
// here keeps their total.

#include <vector>

#include "common/vec2.hpp"
#include "fluid/fluid_def.hpp"
#include "fluid/mesh.hpp"
#include "fluid/particles.hpp"
#include "fluid/wall.hpp"

namespace gannet::fluid {

/// A particle in contact closer to a no-slip wall than this times h, or behind it, is removed.
inline constexpr double kWallClearance = 0.1;
/// The same under free slip, times h: nothing holds the fluid off a free-slip wall.
inline constexpr double kSlipWallClearance = 0.4;
/// Steps between two Hilbert reorderings of the particle arrays.
inline constexpr long kReorderInterval = 10;

/// What particle quality control changed.
struct ParticleChanges {
  int added = 0;    ///< particles added in too-large elements and on too-long free edges
  int removed = 0;  ///< particles removed: out of the domain box, too close, or at a wall
  int at_wall = 0;  ///< of `removed`, those removed at a wall (k*WallClearance)
};

/// Removes the particles outside the box (m); returns how many.
int remove_outside(Particles& P, const Box& box);

/// Clears keep[i] of each particle within `clearance` (m) of a wall or behind it; returns how many.
int remove_at_wall(const Particles& P, const Mesh& mesh, const WallNodes& w, double clearance,
                   std::vector<char>& keep);

/// Removes, merges and adds particles on `mesh` by def's gamma, omega and h; keeps total volume.
ParticleChanges improve_particles(Particles& P, const Mesh& mesh, const WallNodes& w,
                                  const FluidDef& def);

/// The mesh of t^n after remove_outside, a reordering every kReorderInterval steps and improving.
Mesh remesh(Particles& P, const Mesh& last, const WallNodes& old_walls, const WallNodes& walls,
            long step, const FluidDef& def, ParticleChanges& changes);

}  // namespace gannet::fluid
