#include "fluid/system.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <numeric>

#include "common/error.hpp"

namespace gannet::fluid {

namespace {

/// Pins the pressure at one node of each connected part of the domain that has no p = 0 node,
/// and closes the gaps in the numbering. Returns how many were pinned.
int pin_pressures(const Mesh& mesh, std::vector<NodeDofs>& dofs, int& ndof) {
  const std::size_t nn = dofs.size();
  std::vector<int> parent(nn);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  for (const auto& t : mesh.triangles)
    parent[find(t[1])] = find(t[0]), parent[find(t[2])] = find(t[0]);
  std::vector<char> anchored(nn, 0);
  for (std::size_t n = 0; n < nn; ++n)
    if (mesh.in_element[n] && dofs[n].p < 0) anchored[find(static_cast<int>(n))] = 1;
  std::vector<int> renumber(ndof, 0);
  int pinned = 0;
  for (std::size_t n = 0; n < nn; ++n) {
    const int root = find(static_cast<int>(n));
    if (!mesh.in_element[n] || anchored[root]) continue;
    anchored[root] = 1;
    renumber[dofs[n].p] = -1;
    dofs[n].p = -1;
    ++pinned;
  }
  if (pinned > 0) {  // close the gaps in the numbering
    int next_dof = 0;
    for (int k = 0; k < ndof; ++k) renumber[k] = renumber[k] < 0 ? -1 : next_dof++;
    for (auto& d : dofs) {
      for (int& u : d.u)
        if (u >= 0) u = renumber[u];
      if (d.p >= 0) d.p = renumber[d.p];
    }
    ndof = next_dof;
  }
  return pinned;
}

/// Rotates the velocity dofs of free-slip wall nodes of element t into their (t, n) frame.
void rotate_to_wall_frame(const std::array<int, 3>& t, const DofMap& dofs, ElementSystem& es) {
  for (int a = 0; a < 3; ++a) {
    const NodeDofs& d = dofs.nodes[t[a]];
    if (!d.rotated) continue;
    const int i0 = 3 * a, i1 = i0 + 1;
    for (int c = 0; c < 9; ++c) {  // rows: T^T A
      const double r0 = es.a[9 * i0 + c], r1 = es.a[9 * i1 + c];
      es.a[9 * i0 + c] = d.tx * r0 + d.ty * r1;
      es.a[9 * i1 + c] = -d.ty * r0 + d.tx * r1;
    }
    for (int r = 0; r < 9; ++r) {  // columns: A T
      const double c0 = es.a[9 * r + i0], c1 = es.a[9 * r + i1];
      es.a[9 * r + i0] = d.tx * c0 + d.ty * c1;
      es.a[9 * r + i1] = -d.ty * c0 + d.tx * c1;
    }
    const double b0 = es.b[i0], b1 = es.b[i1];
    es.b[i0] = d.tx * b0 + d.ty * b1;
    es.b[i1] = -d.ty * b0 + d.tx * b1;
  }
}

}  // namespace

std::array<int, 9> DofMap::element_dofs(const std::array<int, 3>& t) const {
  std::array<int, 9> g;
  for (int k = 0; k < 3; ++k) {
    const NodeDofs& d = nodes[t[k]];
    g[3 * k] = d.u[0], g[3 * k + 1] = d.u[1], g[3 * k + 2] = d.p;
  }
  return g;
}

Vec2 DofMap::velocity(std::size_t n, const Eigen::VectorXd& x) const {
  const NodeDofs& d = nodes[n];
  const double s = d.u[0] >= 0 ? x[d.u[0]] : d.u_imposed[0];
  const double c = d.u[1] >= 0 ? x[d.u[1]] : d.u_imposed[1];
  if (!d.rotated) return {s, c};
  return {d.tx * s - d.ty * c, d.ty * s + d.tx * c};
}

double DofMap::pressure(std::size_t n, const Eigen::VectorXd& x) const {
  return nodes[n].p >= 0 ? x[nodes[n].p] : 0.0;
}

Eigen::VectorXd DofMap::to_vector(const std::vector<double>& vx, const std::vector<double>& vy,
                                  const std::vector<double>& p) const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(count);
  for (std::size_t n = 0; n < nodes.size(); ++n) {
    const NodeDofs& d = nodes[n];
    const double s = d.rotated ? d.tx * vx[n] + d.ty * vy[n] : vx[n];
    const double c = d.rotated ? -d.ty * vx[n] + d.tx * vy[n] : vy[n];
    if (d.u[0] >= 0) x[d.u[0]] = s;
    if (d.u[1] >= 0) x[d.u[1]] = c;
    if (d.p >= 0) x[d.p] = p[n];
  }
  return x;
}

DofMap number_dofs(const Mesh& mesh, std::size_t particles, const WallNodes& walls,
                   const std::vector<Vec2>& tangents) {
  const std::size_t np = particles, nn = np + walls.size();
  DofMap map;
  std::vector<NodeDofs>& dofs = map.nodes;
  dofs.resize(nn);
  const bool slip = !tangents.empty();
  int ndof = 0;
  for (std::size_t n = 0; n < nn; ++n) {
    if (!mesh.in_element[n]) continue;
    NodeDofs& d = dofs[n];
    if (n < np) {
      d.u = {ndof, ndof + 1};
      ndof += 2;
      if (!mesh.free_surface[n]) d.p = ndof++;
      continue;
    }
    const std::size_t j = n - np;
    if (slip && (tangents[j].x != 0.0 || tangents[j].y != 0.0)) {
      d.rotated = true, d.tx = tangents[j].x, d.ty = tangents[j].y;
      d.u = {ndof++, -1};
      d.u_imposed = {0.0, -d.ty * walls.vx[j] + d.tx * walls.vy[j]};
    } else {
      d.u_imposed = {walls.vx[j], walls.vy[j]};
    }
    d.p = ndof++;
  }
  map.pinned = pin_pressures(mesh, dofs, ndof);
  map.count = ndof;
  map.is_pressure.assign(ndof, 0);
  for (const NodeDofs& d : dofs)
    if (d.p >= 0) map.is_pressure[d.p] = 1;
  return map;
}

ElementSystem element_system(const std::array<int, 3>& t, const NodalFields& f,
                             const ElementParams& q, int iteration) {
  const std::array<double, 3> ex{f.x[t[0]], f.x[t[1]], f.x[t[2]]},
      ey{f.y[t[0]], f.y[t[1]], f.y[t[2]]};
  if (signed_area(ex[0], ey[0], ex[1], ey[1], ex[2], ey[2]) <= 0.0)
    throw NumericalError(
        fmt::format("an element inverted near ({:.6g}, {:.6g}) m at Picard iteration {}",
                    (ex[0] + ex[1] + ex[2]) / 3, (ey[0] + ey[1] + ey[2]) / 3, iteration + 1));
  if (f.rho.empty())
    return pspg_element(ex, ey, {f.un[t[0]], f.un[t[1]], f.un[t[2]]},
                        {f.vn[t[0]], f.vn[t[1]], f.vn[t[2]]}, q);
  const ElementCompression c{
      {f.rho[t[0]], f.rho[t[1]], f.rho[t[2]]},
      {f.beta[t[0]], f.beta[t[1]], f.beta[t[2]]},
      {f.compression_rhs[t[0]], f.compression_rhs[t[1]], f.compression_rhs[t[2]]},
      {f.continuity_un[t[0]], f.continuity_un[t[1]], f.continuity_un[t[2]]},
      {f.continuity_vn[t[0]], f.continuity_vn[t[1]], f.continuity_vn[t[2]]}};
  return pspg_element(ex, ey, {f.un[t[0]], f.un[t[1]], f.un[t[2]]},
                      {f.vn[t[0]], f.vn[t[1]], f.vn[t[2]]}, q, &c);
}

// Why no PSPG term at a free surface (PspgSurface::conservative): its term in an element is
// tau (grad N_i, R) for each vertex i, with R the element's momentum residual, and sums to zero
// over the three vertices. A free-surface vertex has no continuity row, so in an element that has
// one the terms of the rows that remain do not cancel; and there R is not small, since p = 0 is
// imposed at a vertex of a linear pressure. On the hemispherical bird their sum takes 1.2% of
// the area out in the impact (docs/validation.md); the mass correction wins it back, but late.
std::vector<char> stabilised_elements(const Mesh& mesh, const DofMap& dofs, PspgSurface surface) {
  const std::size_t ne = mesh.triangles.size();
  std::vector<char> on(ne, 1);
  if (surface == PspgSurface::paper) return on;
  auto imposed = [&](int n) { return dofs.nodes[n].p < 0; };
  std::vector<int> kept(dofs.nodes.size(), 0);  // per node, its elements with the term
  for (std::size_t e = 0; e < ne; ++e) {
    const auto& t = mesh.triangles[e];
    on[e] = !(imposed(t[0]) || imposed(t[1]) || imposed(t[2]));
    if (on[e])
      for (int n : t) ++kept[n];
  }
  for (std::size_t e = 0; e < ne; ++e) {
    const auto& t = mesh.triangles[e];
    for (int n : t)
      if (!on[e] && !imposed(n) && kept[n] == 0) on[e] = 1;
  }
  return on;
}

PspgSystem::PspgSystem(const Mesh& mesh, const DofMap& dofs, bool with_schur, PspgSurface surface)
    : a_(dofs.count, dofs.count),
      b_(dofs.count),
      stabilised_(stabilised_elements(mesh, dofs, surface)) {
  // The pattern straight from the nodes' neighbours, without triplets (triplets cost
  // 0.5-1.6 s at 100k). Dofs are numbered node by node in increasing order, so a column's rows
  // come sorted when its node's neighbours are.
  const std::size_t ne = mesh.triangles.size(), nn = dofs.nodes.size();
  std::vector<int> start(nn + 1, 0), neighbours;
  for (const auto& t : mesh.triangles)
    for (int n : t) start[n + 1] += 3;
  std::partial_sum(start.begin(), start.end(), start.begin());
  neighbours.resize(start[nn]);
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (const auto& t : mesh.triangles)
      for (int n : t)
        for (int m : t) neighbours[fill[n]++] = m;
  }
  auto node_dofs = [&](int n, auto&& visit) {
    const NodeDofs& d = dofs.nodes[n];
    for (int k : {d.u[0], d.u[1], d.p})
      if (k >= 0) visit(k);
  };
  // Each node's distinct neighbours, and where the rows of each one start in its columns.
  std::vector<int> offset(neighbours.size(), 0);
  std::vector<int> outer(dofs.count + 1, 0), inner;
  inner.reserve(static_cast<std::size_t>(start[nn]) * 3);
  for (std::size_t n = 0; n < nn; ++n) {
    int* first = neighbours.data() + start[n];
    int* end = neighbours.data() + start[n + 1];
    std::sort(first, end);
    const int last = static_cast<int>(std::unique(first, end) - neighbours.data());
    int rows = 0;
    for (int q = start[n]; q < last; ++q) {
      offset[q] = rows;
      node_dofs(neighbours[q], [&](int) { ++rows; });
    }
    node_dofs(static_cast<int>(n), [&](int column) {
      for (int q = start[n]; q < last; ++q)
        node_dofs(neighbours[q], [&](int row) { inner.push_back(row); });
      outer[column + 1] = static_cast<int>(inner.size());
    });
  }
  a_.resizeNonZeros(static_cast<Eigen::Index>(inner.size()));
  std::copy(outer.begin(), outer.end(), a_.outerIndexPtr());
  std::copy(inner.begin(), inner.end(), a_.innerIndexPtr());

  // Where each element entry goes: the rows of node t[a] in a column of node t[b] are
  // contiguous, in the order u, v, p.
  slot_.assign(81 * ne, -1);
  for (std::size_t e = 0; e < ne; ++e) {
    const auto& t = mesh.triangles[e];
    const auto g = dofs.element_dofs(t);
    for (int b = 0; b < 3; ++b)
      for (int a = 0; a < 3; ++a) {
        int q = start[t[b]];
        while (neighbours[q] != t[a]) ++q;
        for (int c = 3 * b; c < 3 * b + 3; ++c) {
          if (g[c] < 0) continue;
          int row = outer[g[c]] + offset[q];
          for (int r = 3 * a; r < 3 * a + 3; ++r)
            if (g[r] >= 0) slot_[81 * e + 9 * r + c] = row++;
        }
      }
  }
  if (!with_schur) return;

  // The Schur pattern is A's pressure-pressure block, the pressures renumbered in order.
  std::vector<int> pressure_index(dofs.count, -1);
  int npressure = 0;
  for (int k = 0; k < dofs.count; ++k)
    if (dofs.is_pressure[k]) pressure_index[k] = npressure++;
  std::vector<int> source;
  s_ = extract_block(a_, pressure_index, pressure_index, &source);
  s_slot_.assign(a_.nonZeros(), -1);
  for (std::size_t k = 0; k < source.size(); ++k) s_slot_[source[k]] = static_cast<int>(k);
}

void PspgSystem::assemble(const Mesh& mesh, const DofMap& dofs, const NodalFields& f,
                          const ElementParams& q, const std::vector<double>& area_change,
                          int iteration, bool schur, const WallFriction* friction) {
  schur = schur && s_.rows() > 0;
  std::fill(a_.valuePtr(), a_.valuePtr() + a_.nonZeros(), 0.0);
  if (schur) std::fill(s_.valuePtr(), s_.valuePtr() + s_.nonZeros(), 0.0);
  b_.setZero();
  ElementParams qe = q;
  for (std::size_t e = 0; e < mesh.triangles.size(); ++e) {
    const auto& t = mesh.triangles[e];
    qe.stabilised = stabilised_[e] != 0;
    ElementSystem es = element_system(t, f, qe, iteration);
    rotate_to_wall_frame(t, dofs, es);
    // The weakly compressible fluid's continuity is Lagrangian: a sliding wall node is fixed
    // to its wall while the fluid slides past, so its slip moves no element's corner, and in
    // the continuity rows it would compress or expand the wall layer by the slip's gradient
    // along the wall without the area changing (mass made or lost: 0.63% in 40 us on the
    // piston, and its shock 20% low). Those rows see the wall's own velocity.
    if (!f.rho.empty())
      for (int a = 0; a < 3; ++a)
        if (dofs.nodes[t[a]].rotated)
          for (int b = 0; b < 3; ++b) es.a[9 * (3 * b + 2) + 3 * a] = 0.0;
    if (!area_change.empty())
      for (int a = 0; a < 3; ++a)
        es.b[3 * a + 2] += q.divergence_removed * area_change[e] / (3.0 * q.dt);
    const auto g = dofs.element_dofs(t);
    std::array<double, 9> imposed{};
    for (int a = 0; a < 3; ++a)
      imposed[3 * a] = dofs.nodes[t[a]].u_imposed[0],
                  imposed[3 * a + 1] = dofs.nodes[t[a]].u_imposed[1];
    // The element's pressure block is (tau/rho) L_e; the Schur approximation takes max(dt,
    // tau)/rho. An element without the PSPG term adds dt/rho L_e to its block (zero, or the
    // weakly compressible fluid's compressibility).
    const double schur_factor = std::max(q.dt, es.tau) / es.tau;
    std::array<double, 9> unstabilised_schur{};
    if (schur && !qe.stabilised) {
      unstabilised_schur =
          pressure_laplacian({f.x[t[0]], f.x[t[1]], f.x[t[2]]}, {f.y[t[0]], f.y[t[1]], f.y[t[2]]});
      for (double& s : unstabilised_schur) s *= q.dt / q.density;
    }
    for (int r = 0; r < 9; ++r) {
      if (g[r] < 0) continue;
      double b = es.b[r];
      for (int c = 0; c < 9; ++c) {
        if (g[c] >= 0) {
          const int k = slot_[81 * e + 9 * r + c];
          a_.valuePtr()[k] += es.a[9 * r + c];
          if (schur && s_slot_[k] >= 0)
            s_.valuePtr()[s_slot_[k]] +=
                qe.stabilised ? schur_factor * es.a[9 * r + c]
                              : unstabilised_schur[3 * (r / 3) + c / 3] + es.a[9 * r + c];
        } else {
          b -= es.a[9 * r + c] * imposed[c];
        }
      }
      b_[g[r]] += b;
    }
  }
  if (friction == nullptr) return;
  for (std::size_t n = 0; n < friction->on_particles.size(); ++n) {
    const NodeDofs& d = dofs.nodes[n];
    if (d.u[0] >= 0) b_[d.u[0]] += friction->on_particles[n].x;
    if (d.u[1] >= 0) b_[d.u[1]] += friction->on_particles[n].y;
  }
}

}  // namespace gannet::fluid
