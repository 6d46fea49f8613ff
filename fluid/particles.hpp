#pragma once
// Fluid particles as a struct of arrays (DESIGN.md "Data layout"): nothing is allocated per
// particle, and the arrays are kept in spatial (Hilbert) order by the remesher.

#include <cstddef>
#include <cstdint>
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
  std::vector<std::uint8_t> flags;  ///< ParticleFlag bits
  std::vector<std::uint64_t> id;    ///< persistent identity: never reused, kept through reordering
  std::uint64_t next_id = 0;        ///< the id the next appended particle gets

  std::size_t size() const { return x.size(); }
  /// Appends one particle at (px, py), m, with velocity (pvx, pvy), m/s, and pressure pp, Pa.
  void push_back(double px, double py, double pvx, double pvy, double pp = 0.0) {
    x.push_back(px), y.push_back(py), vx.push_back(pvx), vy.push_back(pvy), p.push_back(pp);
    flags.push_back(0);
    id.push_back(next_id++);
  }
  /// Keeps the particles for which keep[i] is true, in order.
  void compact(const std::vector<char>& keep);
  /// Reorders the particles so that new index k holds old index order[k].
  void permute(const std::vector<std::size_t>& order);
};

}  // namespace gannet::fluid
