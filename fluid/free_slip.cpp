#include "fluid/free_slip.hpp"

#include <numbers>

#include <algorithm>
#include <cmath>

namespace gannet::fluid {

std::vector<Vec2> wall_tangents(const WallNodes& w) {
  const std::size_t nw = w.size();
  std::vector<Vec2> sum(nw, Vec2{0.0, 0.0}), first(nw, Vec2{0.0, 0.0});
  std::vector<int> count(nw, 0);
  std::vector<char> corner(nw, 0);
  for (const auto& s : w.segments) {
    Vec2 d{w.x[s[1]] - w.x[s[0]], w.y[s[1]] - w.y[s[0]]};
    const double len = norm(d);
    if (len <= 0.0) continue;
    d = (1.0 / len) * d;
    for (int j : s) {
      if (count[j] == 0)
        first[j] = d;
      else if (dot(first[j], d) < kCornerCosine)
        corner[j] = 1;
      ++count[j];
      sum[j] = sum[j] + d;
    }
  }
  std::vector<Vec2> t(nw, Vec2{0.0, 0.0});
  for (std::size_t j = 0; j < nw; ++j)
    if (count[j] == 2 && !corner[j]) t[j] = (1.0 / norm(sum[j])) * sum[j];
  return t;
}

namespace {

/// The neighbour of wall node j that the fluid comes from, sliding at c (m/s) along the wall,
/// and the fraction f of the gap to it that the fluid covers in dt: the departure point
/// x_j - c dt lies at f between j and it. node < 0: none (an end, or c = 0).
struct Upstream {
  int node = -1;
  double f = 0.0;
};
Upstream upstream_of(const WallNodes& w, const WallAdjacency& adjacency,
                     const std::vector<Vec2>& tangents, std::size_t j, double c, double dt) {
  Upstream u;
  double best = 0.0, gap = 0.0;
  for (int k = adjacency.start[j]; k < adjacency.start[j + 1]; ++k) {
    const auto& seg =
        w.segments[static_cast<std::size_t>(adjacency.segment[static_cast<std::size_t>(k)])];
    const int other = seg[0] == static_cast<int>(j) ? seg[1] : seg[0];
    const Vec2 d{w.x[other] - w.x[j], w.y[other] - w.y[j]};
    const double along = -(c >= 0.0 ? 1.0 : -1.0) * dot(d, tangents[j]);
    if (along > best) best = along, u.node = other, gap = norm(d);
  }
  if (u.node >= 0) u.f = std::min(1.0, std::abs(c) * dt / gap);
  return u;
}

}  // namespace

// Free slip: the tangential velocity, relative to the wall, of the fluid that reaches each
// wall node during the step, at t^n, m/s. A wall node is fixed to the wall, not to the fluid,
// so its velocity at t^n is not its own last value but that of the fluid upstream of it: the
// departure point x_j - c dt, on the wall, with c the slip the node had at t^n. On the wall
// the t^n field is the wall nodes' own last slip, interpolated linearly between the node and
// its upstream neighbour (second order, as the convected field needs: through the PSPG term
// (tau/dt)(grad q, u - u^n) an O(h) error here would become an O(1) pressure error). A node
// that was dry at t^n takes the mean slip of the particles it shares triangles with.
// `tangents` are those of the walls at t^n, w; `wet` and `last_slip` are the wall nodes' at t^n.
std::vector<double> departure_slip(const Particles& P, const WallNodes& w,
                                   const std::vector<char>& wet,
                                   const std::vector<double>& last_slip, const Mesh& mesh,
                                   const std::vector<Vec2>& tangents, double dt) {
  const std::size_t np = P.size(), nw = w.size();
  std::vector<double> sum(nw, 0.0), count(nw, 0.0);
  for (const auto& t : mesh.triangles)
    for (int a : t) {
      if (!mesh.is_wall(a)) continue;
      const std::size_t j = a - np;
      for (int b : t)
        if (!mesh.is_wall(b)) {
          sum[j] += tangents[j].x * (P.vx[b] - w.vx[j]) + tangents[j].y * (P.vy[b] - w.vy[j]);
          count[j] += 1.0;
        }
    }
  const WallAdjacency adjacency(nw, w.segments);
  std::vector<double> slip(nw, 0.0);
  for (std::size_t j = 0; j < nw; ++j) {
    if (!wet[j]) {
      slip[j] = count[j] > 0.0 ? sum[j] / count[j] : 0.0;
      continue;
    }
    const double c = last_slip[j];
    const Upstream u = upstream_of(w, adjacency, tangents, j, c, dt);
    if (u.node < 0 || !wet[u.node]) {
      slip[j] = c;
      continue;
    }
    slip[j] = (1.0 - u.f) * c + u.f * last_slip[u.node];
  }
  return slip;
}

std::vector<double> value_at_departure(const WallNodes& w, const std::vector<char>& wet,
                                       const std::vector<double>& last_slip,
                                       const std::vector<double>& value,
                                       const std::vector<Vec2>& tangents, double dt) {
  const std::size_t nw = w.size();
  const WallAdjacency adjacency(nw, w.segments);
  std::vector<double> out(value);
  for (std::size_t j = 0; j < nw; ++j) {
    if (!wet[j]) continue;
    const Upstream u = upstream_of(w, adjacency, tangents, j, last_slip[j], dt);
    if (u.node >= 0 && wet[u.node]) out[j] = (1.0 - u.f) * value[j] + u.f * value[u.node];
  }
  return out;
}

void add_departure_slip(NodalFields& fields, std::vector<double>& ux, std::vector<double>& uy,
                        const Particles& P, const Mesh& mesh, const WallNodes& old_walls,
                        const WallLoads& old_loads, const std::vector<double>& last_slip,
                        const std::vector<Vec2>& tangents, double dt) {
  const std::size_t np = P.size(), nw = old_walls.size();
  const std::vector<Vec2> old_t = wall_tangents(old_walls);
  const std::vector<double> c =
      departure_slip(P, old_walls, old_loads.wet, last_slip, mesh, old_t, dt);
  for (std::size_t j = 0; j < nw; ++j) {
    fields.un[np + j] += c[j] * old_t[j].x, fields.vn[np + j] += c[j] * old_t[j].y;
    ux[np + j] += c[j] * tangents[j].x, uy[np + j] += c[j] * tangents[j].y;
  }
}

std::vector<double> end_slip(const WallNodes& walls, const std::vector<Vec2>& tangents,
                             const std::vector<char>& wet, const std::vector<double>& ux,
                             const std::vector<double>& uy, std::size_t np) {
  const std::vector<Vec2>& t = tangents;
  std::vector<double> slip(walls.size(), 0.0);
  for (std::size_t j = 0; j < walls.size(); ++j)
    if (wet[j]) slip[j] = t[j].x * (ux[np + j] - walls.vx[j]) + t[j].y * (uy[np + j] - walls.vy[j]);
  return slip;
}

WallFriction boundary_layer_friction(const Mesh& mesh, const Particles& P, const WallNodes& walls,
                                     const std::vector<Vec2>& tangents,
                                     const std::vector<double>& wet_time, const FluidDef& def,
                                     double dt) {
  const std::size_t nw = walls.size(), np = mesh.particle_count;
  WallFriction f;
  f.on_particles.assign(np, Vec2{0.0, 0.0});
  f.on_walls.assign(nw, Vec2{0.0, 0.0});
  std::vector<double> length(nw, 0.0);  // half the length of each node's segments, m
  for (const auto& s : walls.segments) {
    const double half =
        0.5 * std::hypot(walls.x[s[1]] - walls.x[s[0]], walls.y[s[1]] - walls.y[s[0]]);
    length[s[0]] += half, length[s[1]] += half;
  }
  // The outer flow of each node's layer: the mean tangential velocity, relative to the wall, of
  // the particles it shares triangles with (once per triangle), at t^n.
  std::vector<double> slip(nw, 0.0), count(nw, 0.0);
  auto relative = [&](std::size_t j, int p) {
    return tangents[j].x * (P.vx[p] - walls.vx[j]) + tangents[j].y * (P.vy[p] - walls.vy[j]);
  };
  for (const auto& t : mesh.triangles)
    for (int a : t) {
      if (!mesh.is_wall(a)) continue;
      const std::size_t j = a - np;
      for (int b : t)
        if (!mesh.is_wall(b)) slip[j] += relative(j, b), count[j] += 1.0;
    }
  const double nu = def.viscosity / def.density;
  std::vector<Vec2> force(nw, Vec2{0.0, 0.0});  // on the fluid, N/m
  for (std::size_t j = 0; j < nw; ++j) {
    if (count[j] == 0.0 || (tangents[j].x == 0.0 && tangents[j].y == 0.0)) continue;
    // Over the step from wet time t to t + dt, Stokes' shear mu u / sqrt(pi nu t) gives the
    // impulse 2 mu u (sqrt(t + dt) - sqrt(t)) / sqrt(pi nu): the step's mean shear is mu u over
    // this delta (sqrt(pi nu t) once t >> dt; the first step's, sqrt(pi nu dt) / 2).
    const double t = wet_time[j];
    const double delta = std::min(def.spacing, std::sqrt(std::numbers::pi * nu) * dt /
                                                   (2.0 * (std::sqrt(t + dt) - std::sqrt(t))));
    const double shear = def.viscosity * (slip[j] / count[j]) / delta;  // Pa
    force[j] = (-shear * length[j]) * tangents[j];
    f.on_walls[j] = -1.0 * force[j];
  }
  for (const auto& t : mesh.triangles)
    for (int a : t) {
      if (!mesh.is_wall(a)) continue;
      const std::size_t j = a - np;
      if (count[j] == 0.0) continue;
      for (int b : t)
        if (!mesh.is_wall(b)) f.on_particles[b] = f.on_particles[b] + (1.0 / count[j]) * force[j];
    }
  return f;
}

}  // namespace gannet::fluid
