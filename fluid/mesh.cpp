// The only translation unit that includes CGAL (its headers take about 10 s a file to compile).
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

/// Point location in a set of triangles, on a uniform grid of buckets.
class DomainLocator {
 public:
  DomainLocator(const Domain* domain, double cell)
      : domain_(domain), cell_(cell), tol_(1e-9 * cell) {
    if (!exists()) return;
    lo_ = hi_ = (*domain)[0][0];
    for (const auto& t : *domain)
      for (const Vec2& p : t)
        lo_ = {std::min(lo_.x, p.x), std::min(lo_.y, p.y)},
        hi_ = {std::max(hi_.x, p.x), std::max(hi_.y, p.y)};
    nx_ = static_cast<long>((hi_.x - lo_.x) / cell_) + 1,
    ny_ = static_cast<long>((hi_.y - lo_.y) / cell_) + 1;
    std::vector<std::vector<int>> cells(static_cast<std::size_t>(nx_ * ny_));
    for (std::size_t k = 0; k < domain->size(); ++k) {
      const auto& t = (*domain)[k];
      const long i0 = index_x(std::min({t[0].x, t[1].x, t[2].x})),
                 i1 = index_x(std::max({t[0].x, t[1].x, t[2].x}));
      const long j0 = index_y(std::min({t[0].y, t[1].y, t[2].y})),
                 j1 = index_y(std::max({t[0].y, t[1].y, t[2].y}));
      for (long j = j0; j <= j1; ++j)
        for (long i = i0; i <= i1; ++i) cells[j * nx_ + i].push_back(static_cast<int>(k));
    }
    start_.assign(cells.size() + 1, 0);
    for (std::size_t c = 0; c < cells.size(); ++c)
      start_[c + 1] = start_[c] + static_cast<int>(cells[c].size());
    for (const auto& c : cells) items_.insert(items_.end(), c.begin(), c.end());
  }
  bool exists() const { return domain_ != nullptr && !domain_->empty(); }
  bool contains(Vec2 p) const {
    if (!exists() || p.x < lo_.x - tol_ || p.y < lo_.y - tol_ || p.x > hi_.x + tol_ ||
        p.y > hi_.y + tol_)
      return false;
    const long c = index_y(p.y) * nx_ + index_x(p.x);
    for (int k = start_[c]; k < start_[c + 1]; ++k) {
      const auto& t = (*domain_)[items_[k]];
      // Signed distances to the three edges; points on an edge (within tol) count as inside.
      const double d0 = cross(t[1] - t[0], p - t[0]) / norm(t[1] - t[0]);
      const double d1 = cross(t[2] - t[1], p - t[1]) / norm(t[2] - t[1]);
      const double d2 = cross(t[0] - t[2], p - t[2]) / norm(t[0] - t[2]);
      if ((d0 >= -tol_ && d1 >= -tol_ && d2 >= -tol_) || (d0 <= tol_ && d1 <= tol_ && d2 <= tol_))
        return true;
    }
    return false;
  }

 private:
  long index_x(double x) const {
    return std::clamp(static_cast<long>((x - lo_.x) / cell_), 0L, nx_ - 1);
  }
  long index_y(double y) const {
    return std::clamp(static_cast<long>((y - lo_.y) / cell_), 0L, ny_ - 1);
  }
  const Domain* domain_;
  double cell_;
  double tol_;  ///< m: a point this close to a triangle counts as in it
  Vec2 lo_, hi_;
  long nx_ = 0, ny_ = 0;
  std::vector<int> start_, items_;
};

/// Four co-circular points (a lattice's cell) have two Delaunay triangulations, and CGAL picks
/// one by the points' order: the same diagonal in every cell, so a mirror-symmetric set of
/// particles gets a mesh that leans one way. Each edge whose quadrilateral is co-circular to
/// round-off is set to the diagonal that mirrors about the points' mean x: rising to the right
/// of it, falling to the left. A mirror-symmetric set then has a mirror-symmetric mesh; any
/// other set gets one of its equally valid Delaunay meshes.
void break_ties_by_mirror(Delaunay& dt, const std::vector<std::pair<Point, int>>& points) {
  if (points.size() < 4) return;
  double mean = 0.0;
  for (const auto& p : points) mean += p.first.x();
  mean /= static_cast<double>(points.size());
  struct Tie {
    Delaunay::Vertex_handle b, c;  // the edge's ends
  };
  std::vector<Tie> ties;
  for (auto e = dt.finite_edges_begin(); e != dt.finite_edges_end(); ++e) {
    const Delaunay::Face_handle f = e->first, g = f->neighbor(e->second);
    if (dt.is_infinite(f) || dt.is_infinite(g)) continue;
    const Point a = f->vertex(e->second)->point();
    const Point b = f->vertex(Delaunay::cw(e->second))->point();
    const Point c = f->vertex(Delaunay::ccw(e->second))->point();
    const Point d = g->vertex(g->index(f))->point();
    // The in-circle determinant of d against (a, b, c), relative to its scale.
    const double adx = a.x() - d.x(), ady = a.y() - d.y(), bdx = b.x() - d.x(), bdy = b.y() - d.y(),
                 cdx = c.x() - d.x(), cdy = c.y() - d.y();
    const double ad = adx * adx + ady * ady, bd = bdx * bdx + bdy * bdy, cd = cdx * cdx + cdy * cdy;
    const double det =
        adx * (bdy * cd - bd * cdy) - ady * (bdx * cd - bd * cdx) + ad * (bdx * cdy - bdy * cdx);
    const double scale = std::max({ad, bd, cd}) * std::max({ad, bd, cd});
    if (!(std::abs(det) <= 1e-10 * scale)) continue;
    const double side = 0.25 * (a.x() + b.x() + c.x() + d.x()) - mean;
    if (side == 0.0) continue;  // a cell on the axis has no mirror image: keep CGAL's choice
    const double slope = (c.x() - b.x()) * (c.y() - b.y());  // > 0: the edge rises to the right
    const double other = (d.x() - a.x()) * (d.y() - a.y());
    const bool wanted = side > 0.0 ? slope > 0.0 : slope < 0.0;
    const bool other_wanted = side > 0.0 ? other > 0.0 : other < 0.0;
    if (!wanted && other_wanted)
      ties.push_back({f->vertex(Delaunay::cw(e->second)), f->vertex(Delaunay::ccw(e->second))});
  }
  for (const Tie& t : ties) {
    Delaunay::Face_handle f;
    int i = 0;
    if (!dt.is_edge(t.b, t.c, f, i)) continue;
    const Delaunay::Face_handle g = f->neighbor(i);
    if (dt.is_infinite(f) || dt.is_infinite(g)) continue;
    // Flip only a convex quadrilateral: its other two corners on opposite sides of the edge.
    const Point a = f->vertex(i)->point(), d = g->vertex(g->index(f))->point();
    if (CGAL::orientation(a, d, t.b->point()) == CGAL::orientation(a, d, t.c->point())) continue;
    dt.flip(f, i);
  }
}

}  // namespace

Domain domain_of(const Mesh& mesh, const std::vector<double>& px, const std::vector<double>& py,
                 const std::vector<double>& wx, const std::vector<double>& wy) {
  Domain d;
  d.reserve(mesh.triangles.size());
  const std::size_t np = mesh.particle_count;
  for (const auto& t : mesh.triangles) {
    std::array<Vec2, 3> tri;
    for (int k = 0; k < 3; ++k)
      tri[k] = mesh.is_wall(t[k]) ? Vec2{wx[t[k] - np], wy[t[k] - np]} : Vec2{px[t[k]], py[t[k]]};
    d.push_back(tri);
  }
  return d;
}

Mesh build_mesh(const std::vector<double>& px, const std::vector<double>& py,
                const std::vector<double>& wx, const std::vector<double>& wy,
                const std::vector<std::array<int, 2>>& segments, const MeshParams& params,
                const Domain* previous) {
  Mesh mesh;
  const std::size_t np = px.size();
  const std::size_t nw = wx.size();
  mesh.particle_count = np;
  mesh.wall_count = nw;
  const std::size_t nn = np + nw;
  auto X = [&](int n) {
    return n < static_cast<int>(np) ? Vec2{px[n], py[n]} : Vec2{wx[n - np], wy[n - np]};
  };

  std::vector<std::pair<Point, int>> points;
  points.reserve(nn);
  for (std::size_t i = 0; i < np; ++i)
    points.emplace_back(Point(px[i], py[i]), static_cast<int>(i));
  for (std::size_t i = 0; i < nw; ++i)
    points.emplace_back(Point(wx[i], wy[i]), static_cast<int>(np + i));
  Delaunay dt;
  dt.insert(points.begin(), points.end());  // range insertion: spatial sort, then hinted inserts
  break_ties_by_mirror(dt, points);

  const WallAdjacency adjacency(nw, segments);
  const double max_radius = params.alpha * params.h;
  const double contact_gap = params.contact_distance * params.h;
  const DomainLocator old_domain(previous, params.h);
  // Walls that meet with a gap under the contact distance are one wall to the fluid (two targets
  // never share a wall node: the gate of the dam break is clamped 0.2 h under the wall above it).
  // So the wall next to an open end of a polyline includes the walls at the other nodes within
  // that gap, and the wall next to those nodes includes the end's: a particle 0.6 h off the gate
  // just below the junction is 0.71 h from the upper wall's first segment, and without this the
  // triangle it makes with that wall's first node was a hole whose particles took p = 0.
  std::vector<std::vector<int>> joined(nw);  // wall node -> wall nodes across a junction
  for (std::size_t e = 0; e < nw; ++e) {
    if (adjacency.start[e + 1] - adjacency.start[e] != 1) continue;  // not an open end
    const auto& own = segments[adjacency.segment[adjacency.start[e]]];
    for (std::size_t j = 0; j < nw; ++j) {
      if (j == e || static_cast<int>(j) == own[0] || static_cast<int>(j) == own[1]) continue;
      if (norm(Vec2{wx[j] - wx[e], wy[j] - wy[e]}) >= contact_gap) continue;
      joined[e].push_back(static_cast<int>(j));
      joined[j].push_back(static_cast<int>(e));
    }
  }
  // Distance from particle f to the wall surface next to wall node w, m.
  auto wall_distance = [&](int f, int w) {
    const int iw = w - static_cast<int>(np);
    if (adjacency.start[iw] == adjacency.start[iw + 1] && joined[iw].empty())
      return norm(X(f) - X(w));
    double g = std::numeric_limits<double>::infinity();
    auto near_segments_of = [&](int node) {
      for (int k = adjacency.start[node]; k < adjacency.start[node + 1]; ++k) {
        const auto& s = segments[adjacency.segment[k]];
        g = std::min(g, distance_to_segment(X(f), X(s[0] + static_cast<int>(np)),
                                            X(s[1] + static_cast<int>(np))));
      }
    };
    near_segments_of(iw);
    for (int j : joined[iw]) near_segments_of(j);
    return g;
  };

  // Which triangles are fluid (docs/design.md, "One time step"). A triangle of the fluid that the
  // last step ended with (its centroid inside that domain) stays, unless stretched past twice the
  // alpha radius: so no hole opens inside the fluid or along a wall it touches. A new triangle,
  // outside that domain, bridges a gap: it must pass the alpha test, and span a gap (its height
  // over its longest edge) under the contact distance. That is contact: a body approaching a wall,
  // or another body, joins it only when it arrives. Without a previous domain (the first mesh) the
  // alpha test alone decides, and fluid-wall triangles must still span less than the contact
  // distance. Triangles made only of wall nodes are never fluid.
  for (auto f = dt.all_faces_begin(); f != dt.all_faces_end(); ++f) f->info() = -1;
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f) {
    const std::array<int, 3> v{f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()};
    const int walls = mesh.is_wall(v[0]) + mesh.is_wall(v[1]) + mesh.is_wall(v[2]);
    if (walls == 3) continue;
    const Vec2 a = X(v[0]), b = X(v[1]), c = X(v[2]);
    const double area = signed_area(a.x, a.y, b.x, b.y, c.x, c.y);
    if (area <= 0.0) continue;
    const double ab = norm(b - a), bc = norm(c - b), ca = norm(a - c);
    const double radius = ab * bc * ca / (4.0 * area);
    // The gap a new triangle bridges: between fluid surfaces, its height over its longest edge;
    // at a wall, the largest distance from one of its particles to the wall next to its wall
    // nodes. So every particle of a new wall triangle has arrived at the wall: a triangle from
    // a spreading front's upper particles to the dry wall node ahead of it would fill the
    // wedge of air under the front's nose, and that area would be created from nothing.
    double gap = 2.0 * area / std::max({ab, bc, ca});
    if (walls > 0) {  // every particle of it must be near the wall: no wedge ahead of a front
      gap = 0.0;
      for (int p : v) {
        if (mesh.is_wall(p)) continue;
        double near = std::numeric_limits<double>::infinity();
        for (int w : v)
          if (mesh.is_wall(w)) near = std::min(near, wall_distance(p, w));
        gap = std::max(gap, near);
      }
    }
    bool keep;
    if (old_domain.contains((1.0 / 3.0) * (a + b + c)))
      keep = radius < 2.0 * max_radius;
    else
      keep = radius < max_radius && ((walls == 0 && !old_domain.exists()) || gap < contact_gap);
    if (!keep) continue;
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

  // Fragments: the fluid's triangles joined through shared particles, never through wall nodes.
  // A triangle that touches a wall joins nothing by itself: a film one particle thick, left on
  // a wall (the nose of a leading edge the bird has parted on), is not a bridge of fluid
  // between two bodies. Its particles go to the nearest body along the film, so a film between
  // two bodies is shared out between them, one layer of triangles at a time from each end.
  UnionFind sets(np);
  std::vector<char> core(np, 0);  // in a triangle without wall nodes
  for (const auto& t : mesh.triangles) {
    if (mesh.is_wall(t[0]) || mesh.is_wall(t[1]) || mesh.is_wall(t[2])) continue;
    sets.unite(t[0], t[1]), sets.unite(t[1], t[2]);
    core[t[0]] = core[t[1]] = core[t[2]] = 1;
  }
  std::vector<int> label(np, -1);
  for (std::size_t i = 0; i < np; ++i)
    if (core[i]) label[i] = sets.find(static_cast<int>(i));
  for (bool changed = true; changed;) {  // one layer per sweep, from every body at once
    changed = false;
    std::vector<int> next = label;
    for (const auto& t : mesh.triangles) {
      int known = -1;
      for (int n : t)
        if (!mesh.is_wall(n) && label[n] >= 0) known = label[n];
      if (known < 0) continue;
      for (int n : t)
        if (!mesh.is_wall(n) && label[n] < 0 && next[n] < 0) next[n] = known, changed = true;
    }
    label.swap(next);
  }
  for (std::size_t i = 0; i < np; ++i)
    if (label[i] >= 0 && !core[i]) sets.unite(static_cast<int>(i), label[i]);
  for (const auto& t : mesh.triangles) {  // a body that is only a film: its own fragment
    int first = -1;
    for (int n : t) {
      if (mesh.is_wall(n) || label[n] >= 0) continue;
      if (first < 0)
        first = n;
      else
        sets.unite(first, n);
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
  using Traits =
      CGAL::Spatial_sort_traits_adapter_2<Kernel, CGAL::Pointer_property_map<Point>::type>;
  CGAL::hilbert_sort(order.begin(), order.end(), Traits(CGAL::make_property_map(points)),
                     CGAL::Hilbert_sort_median_policy());
  return order;
}

}  // namespace gannet::fluid
