#pragma once
// Fluid particles as a struct of arrays (docs/design.md, "Data layout and numbers"): nothing is
// allocated per particle, and the arrays are kept in spatial (Hilbert) order by the remesher.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace gannet::fluid {

/// Per-particle flags.
enum ParticleFlag : std::uint8_t {
  kFreeSurface = 1u << 0,  ///< on a free boundary edge of the fluid domain (p = 0)
  kInElement = 1u << 1,    ///< belongs to at least one kept triangle (else it flies freely)
  kContact = 1u << 2,      ///< belongs to a kept triangle that touches a wall
};

/// The fluid particles: positions, velocities and pressures, one entry per particle.
struct Particles {
  std::vector<double> x, y;    ///< positions, m
  std::vector<double> vx, vy;  ///< velocities, m/s
  std::vector<double> p;       ///< pressure, Pa
  /// Reference volume: the particle's share of the fluid's mass, over rho, m^2 (per metre of
  /// depth). The mesh's share of each particle relaxes towards it (FluidDef::mass_correction).
  /// Negative until the first mesh that holds the particle sets it.
  std::vector<double> volume;
  /// The relative area change per step that the mass correction last applied to the particle's
  /// fragment (its smoothed state, FluidDef::mass_correction), 1 per step.
  std::vector<double> dilatation;
  /// The mass the particle carries from the last step into the next, kg/m (fluid/momentum.hpp):
  /// its lumped mass in that step's solve, kept while it flies free. Its momentum is this mass
  /// times its velocity. The remeshing hands it on with the volume; a new particle has none.
  std::vector<double> mass;
  std::vector<std::uint8_t> flags;  ///< ParticleFlag bits
  std::vector<std::uint64_t> id;    ///< persistent identity: never reused, kept through reordering
  std::uint64_t next_id = 0;        ///< the id the next appended particle gets

  std::size_t size() const { return x.size(); }
  /// Appends one particle at (px, py), m, with velocity (pvx, pvy), m/s, and pressure pp, Pa.
  /// A negative reference volume `pv`, m^2, is set by the first mesh that holds the particle.
  void push_back(double px, double py, double pvx, double pvy, double pp = 0.0, double pv = -1.0) {
    x.push_back(px), y.push_back(py), vx.push_back(pvx), vy.push_back(pvy), p.push_back(pp);
    volume.push_back(pv), dilatation.push_back(0.0), mass.push_back(0.0);
    flags.push_back(0);
    id.push_back(next_id++);
  }
  /// Keeps the particles for which keep[i] is true, in order.
  void compact(const std::vector<char>& keep);
  /// Reorders the particles so that new index k holds old index order[k].
  void permute(const std::vector<std::size_t>& order);
};

/// A position (x, y), m, as messages give it: "(x, y) m", to 6 significant digits.
std::string where(double x, double y);

}  // namespace gannet::fluid
