#include "fluid/particle_quality.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "fluid/volume_correction.hpp"

namespace gannet::fluid {

// Marks for removal each particle of a fluid-wall triangle that is closer than `clearance` to a
// wall segment next to that triangle's wall nodes, or behind it, or to one of those wall nodes
// (above a convex corner no segment is nearest). Returns how many.
int remove_at_wall(const Particles& P, const Mesh& mesh, const WallNodes& w, double clearance,
                   std::vector<char>& keep) {
  const std::size_t np = P.size();
  const WallAdjacency adjacency(w.size(), w.segments);
  int count = 0;
  for (const auto& t : mesh.triangles)
    for (int wn : t) {
      if (!mesh.is_wall(wn)) continue;
      const int j = wn - static_cast<int>(np);
      const Vec2 node{w.x[j], w.y[j]};
      for (int i : t)
        if (!mesh.is_wall(i) && keep[i] && norm(Vec2{P.x[i], P.y[i]} - node) < clearance) {
          keep[i] = 0;
          ++count;
        }
      for (int k = adjacency.start[j]; k < adjacency.start[j + 1]; ++k) {
        const auto [a, b] = w.segments[adjacency.segment[k]];
        const Vec2 A{w.x[a], w.y[a]}, B{w.x[b], w.y[b]};
        const Vec2 ab = B - A;
        const double len = norm(ab);
        if (len <= 0.0) continue;
        const Vec2 n{-ab.y / len, ab.x / len};  // towards the fluid
        for (int i : t) {
          if (mesh.is_wall(i) || !keep[i]) continue;
          const Vec2 p{P.x[i], P.y[i]};
          const double along = dot(p - A, ab) / (len * len);
          const double s = dot(p - A, n);
          if (along < 0.0 || along > 1.0 || s >= clearance || s < -len) continue;
          keep[i] = 0;
          ++count;
        }
      }
    }
  return count;
}

// Particle quality control (docs/design.md, "One time step"), on the mesh at t^n. Of two particles
// closer than gamma h one is removed (an interior one rather than a free-surface one; two
// free-surface particles merge at their midpoint, so the surface stays put). A particle is added at
// the centroid of each element larger than (1 + omega) h^2 / 2, and at the midpoint of each free
// boundary edge longer than (1 + omega) h, before stretching makes the alpha test drop it.
ParticleChanges improve_particles(Particles& P, const Mesh& mesh, const WallNodes& w,
                                  const FluidDef& def) {
  const std::size_t np = P.size();
  std::vector<char> keep(np, 1);
  const double min_distance = def.gamma * def.spacing;
  // A particle in contact that comes too near the wall has sliver triangles, and the wall layer
  // around it covers the same fluid. Nothing holds the fluid off a free-slip wall: a particle
  // riding along it a fraction of h above moves at the sheet's speed, and the wall triangles it
  // shares with the fluid above it invert within half a step; so free slip clears more.
  const double clearance =
      def.wall_condition == WallCondition::no_slip_nodal ? kWallClearance : kSlipWallClearance;
  int at_wall = remove_at_wall(P, mesh, w, clearance * def.spacing, keep);
  // Reference volumes move with the fluid they stand for: a particle removed at the wall leaves
  // its volume, and its mass with its momentum, to the particles it shared triangles with.
  if (at_wall > 0) {
    std::vector<double> weight(np, 0.0), mass(np, 0.0);  // m^2, kg/m
    std::vector<Vec2> momentum(np, Vec2{0.0, 0.0});      // N s/m
    std::vector<int> receivers(np, 0);
    for (const auto& t : mesh.triangles)
      for (int victim : t)
        if (!mesh.is_wall(victim) && !keep[victim])
          for (int n : t) receivers[victim] += !mesh.is_wall(n) && keep[n];
    for (const auto& t : mesh.triangles)
      for (int victim : t) {
        if (mesh.is_wall(victim) || keep[victim] || receivers[victim] == 0) continue;
        for (int n : t)
          if (!mesh.is_wall(n) && keep[n]) {
            const double share = 1.0 / receivers[victim];
            weight[n] += share * P.volume[victim], mass[n] += share * P.mass[victim];
            momentum[n] = momentum[n] + (share * P.mass[victim]) * Vec2{P.vx[victim], P.vy[victim]};
          }
      }
    // A particle all of whose triangles' particles go too leaves its share to the nearest
    // particles that stay in its fragment (equally, when several are as near); when none stays
    // (a film on the wall), it stays itself.
    for (std::size_t v = 0; v < np; ++v) {
      if (keep[v] || receivers[v] > 0) continue;
      double best = std::numeric_limits<double>::infinity();
      std::vector<std::size_t> nearest;
      for (std::size_t i = 0; i < np; ++i) {
        if (!keep[i] || mesh.fragment[i] != mesh.fragment[v]) continue;
        const double d = std::hypot(P.x[i] - P.x[v], P.y[i] - P.y[v]);
        if (d < best * (1.0 - 1e-12))
          best = d, nearest.assign(1, i);
        else if (d <= best * (1.0 + 1e-12))
          nearest.push_back(i);
      }
      if (nearest.empty()) {
        keep[v] = 1, --at_wall;
        continue;
      }
      const double share = 1.0 / static_cast<double>(nearest.size());
      for (std::size_t i : nearest) {
        weight[i] += share * P.volume[v], mass[i] += share * P.mass[v];
        momentum[i] = momentum[i] + (share * P.mass[v]) * Vec2{P.vx[v], P.vy[v]};
      }
    }
    for (std::size_t i = 0; i < np; ++i) {
      P.volume[i] += weight[i];
      if (!(mass[i] > 0.0)) continue;  // it received nothing: its velocity stays
      const double total = P.mass[i] + mass[i];
      P.vx[i] = (P.mass[i] * P.vx[i] + momentum[i].x) / total;
      P.vy[i] = (P.mass[i] * P.vy[i] + momentum[i].y) / total;
      P.mass[i] = total;
    }
  }
  int removed = at_wall;
  // Particles closer than gamma h, joined into clusters through the pairs (of a mesh edge)
  // they form. Each cluster becomes one particle that carries the cluster's volume and its
  // mass and momentum (its velocity the mass-weighted mean), at the
  // volume-weighted centroid of its free-surface particles if it has any, so that the surface stays
  // put, else of all of them. Geometry alone decides, never the particles' order, so a
  // mirror-symmetric fluid stays so.
  std::vector<int> cluster(np);
  for (std::size_t i = 0; i < np; ++i) cluster[i] = static_cast<int>(i);
  auto root = [&](int i) {
    while (cluster[i] != i) i = cluster[i] = cluster[cluster[i]];
    return i;
  };
  bool any_pair = false;
  std::vector<char> merged(np, 0);  // a member of a cluster: no particle is added next to it
  for (const auto& t : mesh.triangles)
    for (int e = 0; e < 3; ++e) {
      const int a = t[e], b = t[(e + 1) % 3];
      if (mesh.is_wall(a) || mesh.is_wall(b) || !keep[a] || !keep[b]) continue;
      if (std::hypot(P.x[a] - P.x[b], P.y[a] - P.y[b]) >= min_distance) continue;
      const int ra = root(a), rb = root(b);
      if (ra != rb) cluster[std::max(ra, rb)] = std::min(ra, rb), any_pair = true;
    }
  if (any_pair) {
    struct Sum {
      double volume = 0.0, weight = 0.0, surface_weight = 0.0, mass = 0.0;
      Vec2 at, surface_at, velocity, momentum;
      double p = 0.0;
      int members = 0;
    };
    std::vector<Sum> sums(np);
    for (std::size_t i = 0; i < np; ++i) {
      if (!keep[i]) continue;
      Sum& c = sums[static_cast<std::size_t>(root(static_cast<int>(i)))];
      const double v = std::max(P.volume[i], 0.0), wi = v > 0.0 ? v : 1e-300;
      const Vec2 x{P.x[i], P.y[i]};
      c.volume += P.volume[i], c.weight += wi, ++c.members;
      c.at = c.at + wi * x, c.velocity = c.velocity + wi * Vec2{P.vx[i], P.vy[i]};
      c.p += wi * P.p[i], c.mass += P.mass[i];
      c.momentum = c.momentum + P.mass[i] * Vec2{P.vx[i], P.vy[i]};
      if (mesh.free_surface[i]) c.surface_weight += wi, c.surface_at = c.surface_at + wi * x;
    }
    for (std::size_t i = 0; i < np; ++i) {
      if (!keep[i]) continue;
      const int r = root(static_cast<int>(i));
      const Sum& c = sums[static_cast<std::size_t>(r)];
      if (c.members < 2) continue;
      merged[i] = 1;
      if (r != static_cast<int>(i)) {
        keep[i] = 0;
        ++removed;
        continue;
      }
      const Vec2 at = c.surface_weight > 0.0 ? (1.0 / c.surface_weight) * c.surface_at
                                             : (1.0 / c.weight) * c.at;
      P.x[i] = at.x, P.y[i] = at.y;
      const Vec2 v = c.mass > 0.0 ? (1.0 / c.mass) * c.momentum : (1.0 / c.weight) * c.velocity;
      P.vx[i] = v.x, P.vy[i] = v.y, P.p[i] = c.p / c.weight;
      P.volume[i] = c.volume, P.mass[i] = c.mass;
    }
  }

  // A new particle takes the mean velocity and pressure of the particles around it. Wall nodes
  // give its position but not its velocity: the boundary layer is far thinner than h, so the
  // wall's velocity would only brake the fluid that slides along it.
  Particles added;
  auto position = [&](int n) {
    return mesh.is_wall(n) ? Vec2{w.x[n - np], w.y[n - np]} : Vec2{P.x[n], P.y[n]};
  };
  const std::vector<double> owned = owned_volumes(mesh, P.x, P.y, w.x, w.y);
  // The new particle takes from each particle of its triangle t what that particle's share of
  // t loses when t is split at the new node (at t's centroid, or on its edge `split`), scaled by
  // the particle's reference volume over its share. Every demand is made on the volumes as they
  // are before any particle is added, and a particle asked for more than it holds gives each
  // its part of what it holds: the result does not depend on the order of the additions.
  const std::vector<double> volume0 = P.volume;
  std::vector<double> demand(np, 0.0);
  struct Take {
    std::array<int, 3> from{-1, -1, -1};  // the particles it takes from
    std::array<double, 3> give{};         // what it asks of each, m^2
  };
  std::vector<Take> takes;  // one per added particle
  auto take_volume = [&](const std::array<int, 3>& t, Vec2 at, int split) {
    auto particle = [&](int n) { return mesh.is_wall(n) ? 0 : 1; };
    const double before = particle_share(mesh, t, position(t[0]), position(t[1]), position(t[2]));
    std::array<double, 3> after{};
    for (int e = 0; e < 3; ++e) {
      if (e == split) continue;
      const int n0 = t[e], n1 = t[(e + 1) % 3];
      const Vec2 p0 = position(n0), p1 = position(n1);
      const double sub =
          signed_area(p0.x, p0.y, p1.x, p1.y, at.x, at.y) / (particle(n0) + particle(n1) + 1);
      after[e] += sub, after[(e + 1) % 3] += sub;
    }
    Take take;
    for (int q = 0; q < 3; ++q) {
      const int n = t[q];
      if (mesh.is_wall(n) || owned[n] <= 0.0) continue;
      take.from[q] = n;
      take.give[q] = std::clamp((before - after[q]) * volume0[n] / owned[n], 0.0, volume0[n]);
      demand[n] += take.give[q];
    }
    takes.push_back(take);
  };
  auto add_mean = [&](const std::array<int, 3>& t, int split) {
    const int count = split < 0 ? 3 : 2;
    double x = 0, y = 0, vx = 0, vy = 0, p = 0;
    int particles = 0;
    for (int k = 0; k < count; ++k) {
      const int n = t[split < 0 ? k : (split + k) % 3];
      if (mesh.is_wall(n)) {
        x += w.x[n - np], y += w.y[n - np];
        continue;
      }
      if (!keep[n] || merged[n]) return;
      x += P.x[n], y += P.y[n], vx += P.vx[n], vy += P.vy[n], p += P.p[n];
      ++particles;
    }
    // An edge between two wall nodes that is not a wall segment (it cuts across a narrow part
    // of a solid, as near a leading edge's tail) has no fluid to take from: never fill it.
    if (particles == 0) return;
    for (int n : t)  // its volume comes from every particle of t: none may be leaving or merged
      if (!mesh.is_wall(n) && (!keep[n] || merged[n])) return;
    const Vec2 at{x / count, y / count};
    added.push_back(at.x, at.y, vx / particles, vy / particles, p / particles, 0.0);
    take_volume(t, at, split);
    for (int n : t)
      if (!mesh.is_wall(n)) added.dilatation.back() = P.dilatation[n];
  };
  const double h = def.spacing;
  const double max_area = (1.0 + def.omega) * 0.5 * h * h, max_edge = (1.0 + def.omega) * h;
  // The triangle on each free edge, and that edge's place in it.
  std::vector<std::pair<int, int>> edge_owner(mesh.free_edges.size(), {-1, -1});
  {
    std::vector<std::vector<int>> edges_at(mesh.node_count());
    for (std::size_t k = 0; k < mesh.free_edges.size(); ++k)
      edges_at[mesh.free_edges[k][0]].push_back(static_cast<int>(k));
    for (std::size_t e = 0; e < mesh.triangles.size(); ++e) {
      const auto& t = mesh.triangles[e];
      for (int q = 0; q < 3; ++q)
        for (int k : edges_at[t[q]]) {
          const int other = mesh.free_edges[k][1];
          if (other == t[(q + 1) % 3] || other == t[(q + 2) % 3])
            edge_owner[k] = {static_cast<int>(e), other == t[(q + 1) % 3] ? q : (q + 2) % 3};
        }
    }
  }
  for (const auto& t : mesh.triangles) {
    const Vec2 a = position(t[0]), b = position(t[1]), c = position(t[2]);
    if (signed_area(a.x, a.y, b.x, b.y, c.x, c.y) > max_area) add_mean(t, -1);
  }
  for (std::size_t k = 0; k < mesh.free_edges.size(); ++k) {
    const auto& e = mesh.free_edges[k];
    if (norm(position(e[1]) - position(e[0])) > max_edge && edge_owner[k].first >= 0)
      add_mean(mesh.triangles[edge_owner[k].first], edge_owner[k].second);
  }
  for (std::size_t k = 0; k < takes.size(); ++k)
    for (int q = 0; q < 3; ++q) {
      const int n = takes[k].from[q];
      if (n < 0) continue;
      const double share = demand[n] > volume0[n] ? volume0[n] / demand[n] : 1.0;
      added.volume[k] += share * takes[k].give[q];
    }
  for (std::size_t n = 0; n < np; ++n) P.volume[n] = volume0[n] - std::min(demand[n], volume0[n]);
  if (removed > 0) P.compact(keep);
  for (std::size_t i = 0; i < added.size(); ++i) {
    P.push_back(added.x[i], added.y[i], added.vx[i], added.vy[i], added.p[i], added.volume[i]);
    P.dilatation.back() = added.dilatation[i];
  }
  return {static_cast<int>(added.size()), removed, at_wall};
}

int remove_outside(Particles& P, const Box& box) {
  std::vector<char> keep(P.size());
  int removed = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    keep[i] = box.contains({P.x[i], P.y[i]});
    removed += !keep[i];
  }
  if (removed > 0) P.compact(keep);
  return removed;
}

// Remesh at t^n, with particle quality control (docs/design.md, "One time step"): removes particles
// that left the domain, reorders them now and then, meshes, improves, and meshes again if the
// particles changed.
Mesh remesh(Particles& P, const Mesh& last, const WallNodes& old_walls, const WallNodes& walls,
            long step, const FluidDef& def, ParticleChanges& changes) {
  const Domain previous = domain_of(last, P.x, P.y, old_walls.x, old_walls.y);
  changes.removed += remove_outside(P, def.domain);
  if (step % kReorderInterval == 0) P.permute(hilbert_order(P.x, P.y));
  const MeshParams mesh_params{def.spacing, def.alpha, def.contact_distance};
  Mesh mesh =
      build_mesh(P.x, P.y, old_walls.x, old_walls.y, walls.segments, mesh_params, &previous);
  const ParticleChanges improved = improve_particles(P, mesh, old_walls, def);
  changes.added += improved.added, changes.removed += improved.removed;
  changes.at_wall = improved.at_wall;
  if (improved.added > 0 || improved.removed > 0)
    mesh = build_mesh(P.x, P.y, old_walls.x, old_walls.y, walls.segments, mesh_params, &previous);
  return mesh;
}

}  // namespace gannet::fluid
