#pragma once
// The fluid's volume bookkeeping and mass correction (FluidDef::mass_correction): each particle
// carries a reference volume (Particles::volume), the fluid it stands for, and each fragment's
// area is steered towards the sum of its particles' reference volumes. Nodes are indexed as in
// Mesh: particles first, then wall nodes.

#include <array>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "common/vec2.hpp"
#include "fluid/mesh.hpp"
#include "fluid/particles.hpp"
#include "fluid/wall.hpp"

namespace gannet::fluid {

/// A fragment of fewer particles than this is spray: it holds its own area and no more.
inline constexpr int kSprayParticles = 30;
/// The most a fragment's area is corrected by in one step, as a fraction of that area.
inline constexpr double kMaxVolumeCorrection = 3e-3;
/// The fraction by which a fragment's correction moves towards its target in one step.
inline constexpr double kCorrectionSmoothing = 0.2;

/// Particle id (Particles::id) -> its fragment in a mesh; particles in no fragment are left out.
using FragmentsById = std::unordered_map<std::uint64_t, int>;

/// Triangle t's area (corners a, b, c, m) over its particle nodes' number, m^2; walls own none.
double particle_share(const Mesh& mesh, const std::array<int, 3>& t, Vec2 a, Vec2 b, Vec2 c);

/// Each particle's sum of particle_share(), m^2 (particles at px, py, walls at wx, wy, m).
std::vector<double> owned_volumes(const Mesh& mesh, const std::vector<double>& px,
                                  const std::vector<double>& py, const std::vector<double>& wx,
                                  const std::vector<double>& wy);

/// Area of the mesh's triangles, m^2, with particles at (px, py) and walls at (wx, wy), m.
double mesh_area(const Mesh& mesh, const std::vector<double>& px, const std::vector<double>& py,
                 const std::vector<double>& wx, const std::vector<double>& wy);

/// Lumped nodal areas of the particles, m^2; a particle outside every element gets h^2 (h, m).
std::vector<double> nodal_areas(const Particles& P, const Mesh& mesh, const WallNodes& w, double h);

/// Sets unset reference volumes (< 0) to the particle's share, m^2, or h^2 outside the mesh (h, m).
void set_missing_volumes(Particles& P, const Mesh& mesh, const WallNodes& w, double h);

/// Per fragment of the mesh, the body its surplus goes to (spray's volume, settle_spray_volumes,
/// and momentum, shift_to_carried_momentum): the fragment of the body particle nearest to the
/// fragment's first particle, which is itself for a body. Bodies are the fragments of
/// kSprayParticles particles or more, or the largest ones when none is that large; -1 for
/// every fragment of a mesh without any.
std::vector<int> surplus_destinations(const Particles& P, const Mesh& mesh);

/// Hands spray's reference volume beyond its area (`owned`, m^2) to the nearest body; total kept.
void settle_spray_volumes(Particles& P, const Mesh& mesh, const std::vector<double>& owned);

/// Each particle's fragment in `mesh`, by id: the ids survive the next remesh.
FragmentsById fragments_by_id(const Particles& P, const Mesh& mesh);

/// The bodies split from one `previous` fragment share its volume by area (`owned`, m^2).
void share_volume_at_splits(Particles& P, const Mesh& mesh, const std::vector<double>& owned,
                            const FragmentsById& previous);

/// Each element's imposed area change over the step, m^2, for beta (0 to 1); 0 for beta <= 0.
/// `density_ratio`, per particle, rho(p)/rho0 of the weakly compressible fluid (empty: 1): a
/// fragment's area then counts at rest, as its mass over rho0, against its reference volume.
std::vector<double> volume_corrections(Particles& P, const Mesh& mesh, const WallNodes& w,
                                       double beta, const FragmentsById& previous,
                                       const std::vector<double>& density_ratio = {});

}  // namespace gannet::fluid
