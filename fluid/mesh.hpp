#pragma once
// The fluid domain, rebuilt from scratch every step (docs/design.md, "One time step"): a Delaunay
// triangulation of the particles and the wall nodes (CGAL, behind this plain interface), the
// alpha-shape test, the contact test, the free surface and the fragments.

#include <array>
#include <cstddef>
#include <vector>

#include "common/vec2.hpp"

namespace gannet::fluid {

/// Controls of the mesh, all multiples of the particle spacing h.
struct MeshParams {
  double h = 0.0;                 ///< particle spacing, m
  double alpha = 1.2;             ///< keep a triangle whose circumradius < alpha h
  double contact_distance = 0.4;  ///< a new triangle may bridge a gap only under this times h
};

/// A fluid domain as triangles in coordinates, m.
using Domain = std::vector<std::array<Vec2, 3>>;

/// The kept triangles over nodes [0, particle_count) (particles) then wall nodes.
struct Mesh {
  std::size_t particle_count = 0;  ///< nodes [0, particle_count) are particles
  std::size_t wall_count = 0;  ///< nodes [particle_count, particle_count + wall_count) are walls
  std::vector<std::array<int, 3>> triangles;  ///< kept triangles, counter-clockwise
  std::vector<char> free_surface;  ///< per node: a particle on a free boundary edge (p = 0)
  std::vector<std::array<int, 2>> free_edges;  ///< boundary edges that are not wall segments
  std::vector<char> in_element;                ///< per node: belongs to a kept triangle
  std::vector<int> fragment;  ///< per particle: its fragment (connected component), or -1
  int fragment_count = 0;     ///< number of fragments

  std::size_t node_count() const { return particle_count + wall_count; }
  bool is_wall(int node) const { return static_cast<std::size_t>(node) >= particle_count; }
};

/// Builds the mesh. Particles at (px, py), wall nodes at (wx, wy), m, and the wall's surface
/// segments as pairs of wall-node indices. Triangles made only of wall nodes are dropped.
/// `previous` is the fluid domain the last step ended with (nullptr for the first mesh).
Mesh build_mesh(const std::vector<double>& px, const std::vector<double>& py,
                const std::vector<double>& wx, const std::vector<double>& wy,
                const std::vector<std::array<int, 2>>& segments, const MeshParams& params,
                const Domain* previous = nullptr);

/// The triangles of `mesh` in coordinates, with particles at (px, py) and walls at (wx, wy), m.
Domain domain_of(const Mesh& mesh, const std::vector<double>& px, const std::vector<double>& py,
                 const std::vector<double>& wx, const std::vector<double>& wy);

/// A permutation that puts the points (x, y) in Hilbert order: new index k holds old order[k].
std::vector<std::size_t> hilbert_order(const std::vector<double>& x, const std::vector<double>& y);

/// Area of the triangle (a, b, c), positive when counter-clockwise, m^2.
inline double signed_area(double ax, double ay, double bx, double by, double cx, double cy) {
  return 0.5 * ((bx - ax) * (cy - ay) - (cx - ax) * (by - ay));
}

}  // namespace gannet::fluid
