// The only translation unit that includes CGAL (its headers compile slowly, STACK.md).
#include "fluid/mesh.hpp"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Spatial_sort_traits_adapter_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/hilbert_sort.h>
#include <CGAL/property_map.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "common/vec2.hpp"
#include "fluid/wall.hpp"

namespace gannet::fluid {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_2;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<int, Kernel>;
using FaceBase = CGAL::Triangulation_face_base_with_info_2<int, Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
using Delaunay = CGAL::Delaunay_triangulation_2<Kernel, Tds>;

/// Disjoint sets over node indices, for fragments.
class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  int find(int a) {
    while (parent_[a] != a) a = parent_[a] = parent_[parent_[a]];
    return a;
  }
  void unite(int a, int b) {
    a = find(a), b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<int> parent_;
};

}  // namespace

Mesh build_mesh(const std::vector<double>& px, const std::vector<double>& py,
                const std::vector<double>& wx, const std::vector<double>& wy,
                const std::vector<std::array<int, 2>>& segments, const MeshParams& params,
                const std::vector<char>& was_wet) {
  Mesh mesh;
  const std::size_t np = px.size();
  const std::size_t nw = wx.size();
  mesh.particle_count = np;
  mesh.wall_count = nw;
  const std::size_t nn = np + nw;
  auto X = [&](int n) { return n < static_cast<int>(np) ? Vec2{px[n], py[n]} : Vec2{wx[n - np], wy[n - np]}; };

  std::vector<std::pair<Point, int>> points;
  points.reserve(nn);
  for (std::size_t i = 0; i < np; ++i) points.emplace_back(Point(px[i], py[i]), static_cast<int>(i));
  for (std::size_t i = 0; i < nw; ++i) points.emplace_back(Point(wx[i], wy[i]), static_cast<int>(np + i));
  Delaunay dt;
  dt.insert(points.begin(), points.end());  // range insertion: spatial sort, then hinted inserts

  const WallAdjacency adjacency(nw, segments);
  const double max_radius = params.alpha * params.h;
  const double contact_gap = params.contact_distance * params.h;
  const double release_gap = params.release_distance * params.h;

  // Contact (DESIGN.md step 2): a dry wall node gets wet when a particle that shares a candidate
  // triangle with it lies within the contact distance of the wall surface next to it, and a wet
  // one stays wet until no such particle is within the release distance (hysteresis: the
  // stagnation layer's particles come and go without the wall drying under it). A
  // fluid-wall triangle is kept only when all its wall nodes are wet, so a body approaching a
  // wall is not joined to it across the gap, while a body in contact stays meshed down to it.
  auto wall_distance = [&](int f, int w) {
    const int iw = w - static_cast<int>(np);
    if (adjacency.start[iw] == adjacency.start[iw + 1]) return norm(X(f) - X(w));
    double g = std::numeric_limits<double>::infinity();
    for (int k = adjacency.start[iw]; k < adjacency.start[iw + 1]; ++k) {
      const auto& s = segments[adjacency.segment[k]];
      g = std::min(g, distance_to_segment(X(f), X(s[0] + static_cast<int>(np)), X(s[1] + static_cast<int>(np))));
    }
    return g;
  };

  std::vector<Delaunay::Face_handle> candidates;  // alpha-valid, not wall-only
  std::vector<double> wall_gap(nw, std::numeric_limits<double>::infinity());
  for (auto f = dt.all_faces_begin(); f != dt.all_faces_end(); ++f) f->info() = -1;
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f) {
    const std::array<int, 3> v{f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()};
    const int walls = mesh.is_wall(v[0]) + mesh.is_wall(v[1]) + mesh.is_wall(v[2]);
    if (walls == 3) continue;
    const Vec2 a = X(v[0]), b = X(v[1]), c = X(v[2]);
    const double area = signed_area(a.x, a.y, b.x, b.y, c.x, c.y);
    if (area <= 0.0) continue;
    const double radius = norm(b - a) * norm(c - b) * norm(a - c) / (4.0 * area);
    if (!(radius < max_radius)) continue;
    candidates.push_back(f);
    if (walls == 0) continue;
    for (int w : v)
      if (mesh.is_wall(w))
        for (int p : v)
          if (!mesh.is_wall(p)) wall_gap[w - np] = std::min(wall_gap[w - np], wall_distance(p, w));
  }
  for (const auto& f : candidates) {
    const std::array<int, 3> v{f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()};
    bool wet = true;
    for (int w : v)
      if (mesh.is_wall(w)) {
        const std::size_t j = w - np;
        wet = wet && wall_gap[j] < (j < was_wet.size() && was_wet[j] ? release_gap : contact_gap);
      }
    if (!wet) continue;
    f->info() = static_cast<int>(mesh.triangles.size());
    mesh.triangles.push_back(v);
  }

  // A wall segment is a boundary of the domain but not a free surface.
  auto is_wall_segment = [&](int a, int b) {
    if (!mesh.is_wall(a) || !mesh.is_wall(b)) return false;
    const int ia = a - static_cast<int>(np), ib = b - static_cast<int>(np);
    for (int k = adjacency.start[ia]; k < adjacency.start[ia + 1]; ++k) {
      const auto& s = segments[adjacency.segment[k]];
      if ((s[0] == ia && s[1] == ib) || (s[0] == ib && s[1] == ia)) return true;
    }
    return false;
  };

  mesh.free_surface.assign(nn, 0);
  mesh.in_element.assign(nn, 0);
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f) {
    if (f->info() < 0) continue;
    for (int i = 0; i < 3; ++i) {
      mesh.in_element[f->vertex(i)->info()] = 1;
      if (f->neighbor(i)->info() >= 0) continue;  // interior edge
      const int a = f->vertex(Delaunay::cw(i))->info(), b = f->vertex(Delaunay::ccw(i))->info();
      if (is_wall_segment(a, b)) continue;
      mesh.free_edges.push_back({a, b});
      if (!mesh.is_wall(a)) mesh.free_surface[a] = 1;
      if (!mesh.is_wall(b)) mesh.free_surface[b] = 1;
    }
  }

  // Fragments: triangles joined through shared particles (never through wall nodes).
  UnionFind sets(np);
  for (const auto& t : mesh.triangles) {
    int first = -1;
    for (int n : t) {
      if (mesh.is_wall(n)) continue;
      if (first < 0) first = n; else sets.unite(first, n);
    }
  }
  mesh.fragment.assign(np, -1);
  std::vector<int> id_of_root(np, -1);
  for (std::size_t i = 0; i < np; ++i) {
    if (!mesh.in_element[i]) continue;
    const int root = sets.find(static_cast<int>(i));
    if (id_of_root[root] < 0) id_of_root[root] = mesh.fragment_count++;
    mesh.fragment[i] = id_of_root[root];
  }
  return mesh;
}

std::vector<std::size_t> hilbert_order(const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<Point> points(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) points[i] = Point(x[i], y[i]);
  std::vector<std::size_t> order(x.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  using Traits = CGAL::Spatial_sort_traits_adapter_2<Kernel, CGAL::Pointer_property_map<Point>::type>;
  CGAL::hilbert_sort(order.begin(), order.end(), Traits(CGAL::make_property_map(points)),
                     CGAL::Hilbert_sort_median_policy());
  return order;
}

}  // namespace gannet::fluid
