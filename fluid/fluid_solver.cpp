#include "fluid/fluid_solver.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

#include "common/error.hpp"
#include "fluid/linear_solver.hpp"
#include "fluid/pspg.hpp"

namespace gannet::fluid {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Steps between two Hilbert reorderings of the particle arrays.
constexpr long kReorderInterval = 10;

/// Iterative refinement with a previous factorization: the relative residual it must reach, and
/// the most refinement steps before a fresh factorization is made.
constexpr double kRefinementTolerance = 1e-12;
constexpr int kRefinementSteps = 4;

/// The unknowns of one node. Velocity dofs live in the node's frame: (x, y), or (t, n) on a
/// free-slip wall. A dof index of -1 means the value is imposed.
struct NodeDofs {
  std::array<int, 2> u{-1, -1};
  std::array<double, 2> u_imposed{0.0, 0.0};  ///< m/s, in the node's frame
  bool rotated = false;
  double tx = 1.0, ty = 0.0;  ///< frame: dof 0 along (tx, ty), dof 1 along (-ty, tx)
  int p = -1;                 ///< -1: p = 0 imposed
};

/// The unit tangent of the wall at each wall node: the mean of its segments' directions.
std::vector<Vec2> wall_tangents(const WallNodes& w) {
  std::vector<Vec2> t(w.size(), Vec2{0.0, 0.0});
  for (const auto& s : w.segments) {
    Vec2 d{w.x[s[1]] - w.x[s[0]], w.y[s[1]] - w.y[s[0]]};
    const double len = norm(d);
    if (len <= 0.0) continue;
    d = (1.0 / len) * d;
    t[s[0]] = t[s[0]] + d;
    t[s[1]] = t[s[1]] + d;
  }
  for (auto& v : t) {
    const double len = norm(v);
    v = len > 0.0 ? (1.0 / len) * v : Vec2{1.0, 0.0};
  }
  return t;
}

/// The share of triangle t (vertices a, b, c) that each of its particle nodes owns: its area
/// over their number, m^2. Wall nodes own none.
double particle_share(const Mesh& mesh, const std::array<int, 3>& t, Vec2 a, Vec2 b, Vec2 c) {
  const int k = 3 - mesh.is_wall(t[0]) - mesh.is_wall(t[1]) - mesh.is_wall(t[2]);
  return signed_area(a.x, a.y, b.x, b.y, c.x, c.y) / k;
}

/// Each particle's share of the fluid domain, m^2: the sum of its particle_share()s, so the
/// shares add up to the domain's area.
std::vector<double> owned_volumes(const Mesh& mesh, const std::vector<double>& px,
                                  const std::vector<double>& py, const std::vector<double>& wx,
                                  const std::vector<double>& wy) {
  const std::size_t np = px.size();
  auto X = [&](int n) { return mesh.is_wall(n) ? Vec2{wx[n - np], wy[n - np]} : Vec2{px[n], py[n]}; };
  std::vector<double> v(np, 0.0);
  for (const auto& t : mesh.triangles) {
    const double share = particle_share(mesh, t, X(t[0]), X(t[1]), X(t[2]));
    for (int n : t)
      if (!mesh.is_wall(n)) v[n] += share;
  }
  return v;
}

/// Gives reference volumes to the particles that have none yet (Particles::volume < 0): their
/// share of `mesh`, or h^2 for a particle outside every element.
void set_missing_volumes(Particles& P, const Mesh& mesh, const WallNodes& w, double h) {
  P.volume.resize(P.size(), -1.0);
  P.dilatation.resize(P.size(), 0.0);
  if (std::none_of(P.volume.begin(), P.volume.end(), [](double v) { return v < 0.0; })) return;
  const std::vector<double> owned = owned_volumes(mesh, P.x, P.y, w.x, w.y);
  for (std::size_t i = 0; i < P.size(); ++i)
    if (P.volume[i] < 0.0) P.volume[i] = i < mesh.in_element.size() && mesh.in_element[i] ? owned[i] : h * h;
}

/// A fragment of fewer particles than this is spray: it holds its own area and no more.
constexpr int kSprayParticles = 30;

/// PFEM carries mass on the mesh, and a lone particle has none; nor can a few particles hold
/// more area than their triangles give them. So a particle that the fluid domain no longer holds
/// (it flies off alone, as spray; told apart by its kInElement flag, still the last step's)
/// leaves its reference volume to the nearest body (a fragment of at least kSprayParticles
/// particles), and a spray fragment passes the difference between its reference volume and its
/// area to the nearest body. A body takes what it is given in proportion to its particles'
/// reference volumes. The total is unchanged.
void settle_spray_volumes(Particles& P, const Mesh& mesh, const std::vector<double>& owned) {
  const std::size_t np = P.size();
  const int nf = mesh.fragment_count;
  std::vector<int> count(nf, 0);
  for (std::size_t i = 0; i < np; ++i)
    if (mesh.fragment[i] >= 0) ++count[mesh.fragment[i]];
  const int largest = count.empty() ? 0 : *std::max_element(count.begin(), count.end());
  const int body_size = std::min(kSprayParticles, largest);
  std::vector<std::size_t> body;
  for (std::size_t i = 0; i < np; ++i)
    if (mesh.fragment[i] >= 0 && count[mesh.fragment[i]] >= body_size) body.push_back(i);
  if (body.empty()) return;
  auto nearest_body = [&](std::size_t i) {  // the fragment of the body particle nearest to i
    std::size_t best = body[0];
    double d2 = std::numeric_limits<double>::infinity();
    for (std::size_t j : body) {
      const double dx = P.x[j] - P.x[i], dy = P.y[j] - P.y[i];
      if (dx * dx + dy * dy < d2) d2 = dx * dx + dy * dy, best = j;
    }
    return mesh.fragment[best];
  };
  std::vector<double> area(nf, 0.0), reference(nf, 0.0), gain(nf, 0.0);
  std::vector<std::size_t> first(nf, np);
  for (std::size_t i = 0; i < np; ++i) {
    const int f = mesh.fragment[i];
    if (f >= 0) {
      area[f] += owned[i], reference[f] += P.volume[i];
      if (first[f] == np) first[f] = i;
    } else if ((P.flags[i] & kInElement) && P.volume[i] > 0.0) {
      gain[nearest_body(i)] += P.volume[i];
      P.volume[i] = 0.0;
    }
  }
  std::vector<double> scale(nf, 1.0);
  for (int f = 0; f < nf; ++f) {
    if (count[f] >= body_size || area[f] <= 0.0) continue;
    gain[nearest_body(first[f])] += reference[f] - area[f];
    if (reference[f] > 0.0) {
      scale[f] = area[f] / reference[f];
    } else {  // made only of returning spray: its particles take their shares of it
      for (std::size_t i = 0; i < np; ++i)
        if (mesh.fragment[i] == f) P.volume[i] = owned[i];
    }
  }
  for (int f = 0; f < nf; ++f)
    if (count[f] >= body_size && reference[f] > 0.0) scale[f] = std::max(0.0, 1.0 + gain[f] / reference[f]);
  for (std::size_t i = 0; i < np; ++i)
    if (mesh.fragment[i] >= 0) P.volume[i] *= scale[mesh.fragment[i]];
}

/// The most a fragment's area is corrected by in one step, as a fraction of that area.
constexpr double kMaxVolumeCorrection = 3e-3;
/// The fraction by which a fragment's correction moves towards its target in one step.
constexpr double kCorrectionSmoothing = 0.2;

/// The area change that the continuity equation imposes on each element over the step, m^2
/// (FluidDef::mass_correction). Each fragment's area error, its area minus the reference volumes
/// of its particles, sets a target: a uniform dilatation that restores the fraction beta of it.
/// A particle's share of the mesh is not a measure of its mass (an edge flip moves area between
/// particles), but a fragment's area is; and spray takes no volume away (settle_spray_volumes).
/// The dilatation applied moves towards the target by kCorrectionSmoothing per step, its state
/// carried by the particles (Particles::dilatation) through merges and splits of fragments: the
/// pressure that drives a dilatation answers its change from one step to the next, about
/// rho (R/dt)^2 times the change for a body of size R, and remeshing makes the area error jitter
/// from step to step, so an unsmoothed correction would be pressure noise.
std::vector<double> volume_corrections(Particles& P, const Mesh& mesh, const WallNodes& w,
                                       double beta) {
  std::vector<double> change(mesh.triangles.size(), 0.0);
  if (beta <= 0.0 || mesh.fragment_count == 0) return change;
  const std::size_t np = P.size();
  const std::vector<double> owned = owned_volumes(mesh, P.x, P.y, w.x, w.y);
  settle_spray_volumes(P, mesh, owned);
  const int nf = mesh.fragment_count;
  std::vector<double> area(nf, 0.0), reference(nf, 0.0), applied(nf, 0.0);
  for (std::size_t i = 0; i < np; ++i) {
    const int f = mesh.fragment[i];
    if (f < 0) continue;
    area[f] += owned[i], reference[f] += P.volume[i], applied[f] += owned[i] * P.dilatation[i];
  }
  std::vector<double> rate(nf, 0.0);  // relative area change of the fragment in this step
  for (int f = 0; f < nf; ++f) {
    if (area[f] <= 0.0) continue;
    const double target = std::clamp(-beta * (area[f] - reference[f]) / area[f], -kMaxVolumeCorrection, kMaxVolumeCorrection);
    const double last = applied[f] / area[f];
    rate[f] = last + kCorrectionSmoothing * (target - last);
  }
  for (std::size_t i = 0; i < np; ++i) P.dilatation[i] = mesh.fragment[i] >= 0 ? rate[mesh.fragment[i]] : 0.0;
  auto X = [&](int n) { return mesh.is_wall(n) ? Vec2{w.x[n - np], w.y[n - np]} : Vec2{P.x[n], P.y[n]}; };
  for (std::size_t e = 0; e < mesh.triangles.size(); ++e) {
    const auto& t = mesh.triangles[e];
    const double share = particle_share(mesh, t, X(t[0]), X(t[1]), X(t[2]));
    for (int n : t)
      if (!mesh.is_wall(n) && mesh.fragment[n] >= 0) change[e] += rate[mesh.fragment[n]] * share;
  }
  return change;
}

/// Marks for removal each particle of a fluid-wall triangle that is closer than `clearance` to a
/// wall segment next to that triangle's wall nodes, or behind it. Returns how many.
int remove_at_wall(const Particles& P, const Mesh& mesh, const WallNodes& w, double clearance,
                   std::vector<char>& keep) {
  const std::size_t np = P.size();
  const WallAdjacency adjacency(w.size(), w.segments);
  int count = 0;
  for (const auto& t : mesh.triangles)
    for (int wn : t) {
      if (!mesh.is_wall(wn)) continue;
      const int j = wn - static_cast<int>(np);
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

/// Particle quality control (DESIGN.md step 6), on the mesh at t^n. Of two particles closer than
/// gamma h one is removed (an interior one rather than a free-surface one; two free-surface
/// particles merge at their midpoint, so the surface stays put). A particle is added at the
/// centroid of each element larger than (1 + omega) h^2 / 2, and at the midpoint of each free
/// boundary edge longer than (1 + omega) h, before stretching makes the alpha test drop it.
/// Returns {added, removed}.
std::pair<int, int> improve_particles(Particles& P, const Mesh& mesh, const WallNodes& w,
                                      const FluidDef& def, int& at_wall) {
  const std::size_t np = P.size();
  std::vector<char> keep(np, 1);
  const double min_distance = def.gamma * def.spacing;
  at_wall = remove_at_wall(P, mesh, w, kWallClearance * def.spacing, keep);
  int removed = at_wall;
  // Reference volumes move with the fluid they stand for: a particle removed at the wall leaves
  // its volume to the particles it shared triangles with.
  if (at_wall > 0) {
    std::vector<double> weight(np, 0.0);
    std::vector<int> receivers(np, 0);
    for (const auto& t : mesh.triangles)
      for (int victim : t)
        if (!mesh.is_wall(victim) && !keep[victim])
          for (int n : t) receivers[victim] += !mesh.is_wall(n) && keep[n];
    for (const auto& t : mesh.triangles)
      for (int victim : t) {
        if (mesh.is_wall(victim) || keep[victim] || receivers[victim] == 0) continue;
        for (int n : t)
          if (!mesh.is_wall(n) && keep[n]) weight[n] += P.volume[victim] / receivers[victim];
      }
    for (std::size_t i = 0; i < np; ++i) P.volume[i] += weight[i];
  }
  for (const auto& t : mesh.triangles)
    for (int e = 0; e < 3; ++e) {
      const int a = t[e], b = t[(e + 1) % 3];
      if (mesh.is_wall(a) || mesh.is_wall(b) || !keep[a] || !keep[b]) continue;
      if (std::hypot(P.x[a] - P.x[b], P.y[a] - P.y[b]) >= min_distance) continue;
      int victim = std::max(a, b);
      if (mesh.free_surface[a] != mesh.free_surface[b]) {
        victim = mesh.free_surface[a] ? b : a;
      } else if (mesh.free_surface[a]) {
        const int kept = a + b - victim;
        P.x[kept] = 0.5 * (P.x[a] + P.x[b]), P.y[kept] = 0.5 * (P.y[a] + P.y[b]);
        P.vx[kept] = 0.5 * (P.vx[a] + P.vx[b]), P.vy[kept] = 0.5 * (P.vy[a] + P.vy[b]);
      }
      keep[victim] = 0;
      P.volume[a + b - victim] += P.volume[victim];
      ++removed;
    }

  // A new particle takes the mean velocity and pressure of the particles around it. Wall nodes
  // give its position but not its velocity: the boundary layer is far thinner than h, so the
  // wall's velocity would only brake the fluid that slides along it.
  Particles added;
  auto position = [&](int n) { return mesh.is_wall(n) ? Vec2{w.x[n - np], w.y[n - np]} : Vec2{P.x[n], P.y[n]}; };
  const std::vector<double> owned = owned_volumes(mesh, P.x, P.y, w.x, w.y);
  // The new particle takes from each particle of its triangle t what that particle's share of
  // t loses when t is split at the new node (at t's centroid, or on its edge `split`), scaled by
  // the particle's reference volume over its share.
  auto take_volume = [&](const std::array<int, 3>& t, Vec2 at, int split) {
    auto particle = [&](int n) { return mesh.is_wall(n) ? 0 : 1; };
    const double before = particle_share(mesh, t, position(t[0]), position(t[1]), position(t[2]));
    std::array<double, 3> after{};
    for (int e = 0; e < 3; ++e) {
      if (e == split) continue;
      const int n0 = t[e], n1 = t[(e + 1) % 3];
      const Vec2 p0 = position(n0), p1 = position(n1);
      const double sub = signed_area(p0.x, p0.y, p1.x, p1.y, at.x, at.y) / (particle(n0) + particle(n1) + 1);
      after[e] += sub, after[(e + 1) % 3] += sub;
    }
    double taken = 0.0;
    for (int q = 0; q < 3; ++q) {
      const int n = t[q];
      if (mesh.is_wall(n) || owned[n] <= 0.0) continue;
      const double give = std::clamp((before - after[q]) * P.volume[n] / owned[n], 0.0, P.volume[n]);
      P.volume[n] -= give;
      taken += give;
    }
    return taken;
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
      if (!keep[n]) return;
      x += P.x[n], y += P.y[n], vx += P.vx[n], vy += P.vy[n], p += P.p[n];
      ++particles;
    }
    // An edge between two wall nodes that is not a wall segment (it cuts across a narrow part
    // of a solid, as near a leading edge's tail) has no fluid to take from: never fill it.
    if (particles == 0) return;
    for (int n : t)  // its volume comes from every particle of t: none may be leaving
      if (!mesh.is_wall(n) && !keep[n]) return;
    const Vec2 at{x / count, y / count};
    added.push_back(at.x, at.y, vx / particles, vy / particles, p / particles, take_volume(t, at, split));
    for (int n : t)
      if (!mesh.is_wall(n)) added.dilatation.back() = P.dilatation[n];
  };
  const double h = def.spacing;
  const double max_area = (1.0 + def.omega) * 0.5 * h * h, max_edge = (1.0 + def.omega) * h;
  // The triangle on each free edge, and that edge's place in it.
  std::vector<std::pair<int, int>> edge_owner(mesh.free_edges.size(), {-1, -1});
  {
    std::vector<std::vector<int>> edges_at(mesh.node_count());
    for (std::size_t k = 0; k < mesh.free_edges.size(); ++k) edges_at[mesh.free_edges[k][0]].push_back(static_cast<int>(k));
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
  if (removed > 0) P.compact(keep);
  for (std::size_t i = 0; i < added.size(); ++i) {
    P.push_back(added.x[i], added.y[i], added.vx[i], added.vy[i], added.p[i], added.volume[i]);
    P.dilatation.back() = added.dilatation[i];
  }
  return {static_cast<int>(added.size()), removed};
}

/// Removes the particles outside the domain box; returns how many.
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

/// Area of the mesh's triangles with particles at (px, py) and walls at (wx, wy), m^2.
double mesh_area(const Mesh& mesh, const std::vector<double>& px, const std::vector<double>& py,
                 const std::vector<double>& wx, const std::vector<double>& wy) {
  const std::size_t np = px.size();
  auto X = [&](int n) { return mesh.is_wall(n) ? Vec2{wx[n - np], wy[n - np]} : Vec2{px[n], py[n]}; };
  double total = 0.0;
  for (const auto& t : mesh.triangles) {
    const Vec2 a = X(t[0]), b = X(t[1]), c = X(t[2]);
    total += signed_area(a.x, a.y, b.x, b.y, c.x, c.y);
  }
  return total;
}

std::string where(double x, double y) { return fmt::format("({:.6g}, {:.6g}) m", x, y); }

}  // namespace

FluidSolver::FluidSolver(const FluidDef& def, Particles particles)
    : def_(def), solver_(make_linear_solver(def.linear_solver)) {
  GANNET_ASSERT(check(def).empty());
  state_.particles = std::move(particles);
  Particles& P = state_.particles;
  P.flags.resize(P.size(), 0);
  if (P.id.size() != P.size()) {
    P.id.resize(P.size());
    std::iota(P.id.begin(), P.id.end(), std::uint64_t{0});
    P.next_id = P.size();
  }
  state_.mesh.particle_count = state_.particles.size();
}

void FluidSolver::initialize(const WallNodes& walls) {
  state_.walls = walls;
  state_.has_walls = true;
  Particles& P = state_.particles;
  state_.mesh = build_mesh(P.x, P.y, walls.x, walls.y, walls.segments,
                           {def_.spacing, def_.alpha, def_.contact_distance});
  const Mesh& mesh = state_.mesh;
  for (std::size_t i = 0; i < P.size(); ++i)
    P.flags[i] = (mesh.free_surface[i] ? kFreeSurface : 0) | (mesh.in_element[i] ? kInElement : 0);
  set_missing_volumes(P, mesh, walls, def_.spacing);
  state_.loads.fx.assign(walls.size(), 0.0), state_.loads.fy.assign(walls.size(), 0.0);
  state_.loads.p.assign(walls.size(), 0.0), state_.loads.wet.assign(walls.size(), 0);
}

FluidSolver::~FluidSolver() = default;
FluidSolver::FluidSolver(FluidSolver&&) noexcept = default;
FluidSolver& FluidSolver::operator=(FluidSolver&&) noexcept = default;

StepStats FluidSolver::step(double dt, const WallNodes& walls) {
  if (!state_.has_walls) initialize(walls);
  StepStats stats;
  State next = state_;
  if (next.walls.size() != walls.size())
    throw std::logic_error("FluidSolver::step: the number of wall nodes changed");
  const WallNodes& old_walls = next.walls;  // t^n
  Particles& P = next.particles;

  // Remesh at t^n, with particle quality control (DESIGN.md steps 2 and 6).
  auto clock = Clock::now();
  set_missing_volumes(P, next.mesh, old_walls, def_.spacing);
  const Domain previous = domain_of(next.mesh, P.x, P.y, old_walls.x, old_walls.y);
  stats.removed += remove_outside(P, def_.domain);
  if (next.steps % kReorderInterval == 0) P.permute(hilbert_order(P.x, P.y));
  const MeshParams mesh_params{def_.spacing, def_.alpha, def_.contact_distance};
  Mesh mesh = build_mesh(P.x, P.y, old_walls.x, old_walls.y, walls.segments, mesh_params, &previous);
  const auto [added, removed] = improve_particles(P, mesh, old_walls, def_, stats.wall_corrections);
  stats.added += added, stats.removed += removed;
  if (added > 0 || removed > 0)
    mesh = build_mesh(P.x, P.y, old_walls.x, old_walls.y, walls.segments, mesh_params, &previous);
  stats.seconds_remesh = seconds_since(clock);
  const std::vector<double> volume_change = volume_corrections(P, mesh, old_walls, def_.mass_correction);

  // Unknowns: wall nodes take the wall velocity, free-surface particles p = 0.
  clock = Clock::now();
  const std::size_t np = P.size(), nw = walls.size(), nn = np + nw;
  std::vector<NodeDofs> dofs(nn);
  const bool slip = def_.wall_condition == WallCondition::free_slip;
  const std::vector<Vec2> tangents = slip ? wall_tangents(walls) : std::vector<Vec2>{};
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
    if (slip) {
      d.rotated = true, d.tx = tangents[j].x, d.ty = tangents[j].y;
      d.u = {ndof++, -1};
      d.u_imposed = {0.0, -d.ty * walls.vx[j] + d.tx * walls.vy[j]};
    } else {
      d.u_imposed = {walls.vx[j], walls.vy[j]};
    }
    d.p = ndof++;
  }
  // A connected part of the domain with no p = 0 node has its pressure pinned at one node.
  {
    std::vector<int> parent(nn);
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](int a) {
      while (parent[a] != a) a = parent[a] = parent[parent[a]];
      return a;
    };
    for (const auto& t : mesh.triangles) parent[find(t[1])] = find(t[0]), parent[find(t[2])] = find(t[0]);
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
  }
  stats.dofs = static_cast<std::size_t>(ndof);

  // The sparsity pattern, and where each element entry goes in it.
  const std::size_t ne = mesh.triangles.size();
  auto local_dofs = [&](const std::array<int, 3>& t) {
    std::array<int, 9> g;
    for (int k = 0; k < 3; ++k) {
      const NodeDofs& d = dofs[t[k]];
      g[3 * k] = d.u[0], g[3 * k + 1] = d.u[1], g[3 * k + 2] = d.p;
    }
    return g;
  };
  SparseMatrix A(ndof, ndof);
  {
    std::vector<Eigen::Triplet<double, int>> entries;
    entries.reserve(81 * ne);
    for (const auto& t : mesh.triangles) {
      const auto g = local_dofs(t);
      for (int r : g)
        if (r >= 0)
          for (int c : g)
            if (c >= 0) entries.emplace_back(r, c, 0.0);
    }
    A.setFromTriplets(entries.begin(), entries.end());
    A.makeCompressed();
  }
  std::vector<int> slot(81 * ne, -1);
  for (std::size_t e = 0; e < ne; ++e) {
    const auto g = local_dofs(mesh.triangles[e]);
    for (int c = 0; c < 9; ++c) {
      if (g[c] < 0) continue;
      const int* begin = A.innerIndexPtr() + A.outerIndexPtr()[g[c]];
      const int* end = A.innerIndexPtr() + A.outerIndexPtr()[g[c] + 1];
      for (int r = 0; r < 9; ++r)
        if (g[r] >= 0)
          slot[81 * e + 9 * r + c] = static_cast<int>(std::lower_bound(begin, end, g[r]) - A.innerIndexPtr());
    }
  }
  stats.seconds_assemble += seconds_since(clock);

  // Nodal state: velocities of the iterate and of t^n.
  std::vector<double> ux(nn), uy(nn), un(nn), vn(nn), pr(nn, 0.0);
  for (std::size_t i = 0; i < np; ++i) ux[i] = un[i] = P.vx[i], uy[i] = vn[i] = P.vy[i];
  for (std::size_t j = 0; j < nw; ++j) {
    ux[np + j] = walls.vx[j], uy[np + j] = walls.vy[j];
    un[np + j] = old_walls.vx[j], vn[np + j] = old_walls.vy[j];
  }
  // The operators are evaluated on the midpoint configuration x^n + (dt/2) u^{n+1}. The area of
  // a linear triangle is quadratic in its vertices, so the midpoint rule is exact for it: a
  // discretely divergence-free velocity then moves every element from x^n to x^{n+1} at constant
  // area. On the end configuration x^{n+1}, as in plain implicit Euler, straining flow would
  // gain area at each step by (dt |grad u|)^2.
  std::vector<double> nx(nn), ny(nn);
  auto set_configuration = [&] {
    for (std::size_t i = 0; i < np; ++i) nx[i] = P.x[i] + 0.5 * dt * ux[i], ny[i] = P.y[i] + 0.5 * dt * uy[i];
    for (std::size_t j = 0; j < nw; ++j)
      nx[np + j] = 0.5 * (old_walls.x[j] + walls.x[j]), ny[np + j] = 0.5 * (old_walls.y[j] + walls.y[j]);
  };
  const ElementParams element_params{def_.density, def_.viscosity, def_.gravity.x,
                                     def_.gravity.y, def_.scaling_velocity, dt};
  auto element = [&](const std::array<int, 3>& t, int iteration) {
    const std::array<double, 3> ex{nx[t[0]], nx[t[1]], nx[t[2]]}, ey{ny[t[0]], ny[t[1]], ny[t[2]]};
    if (signed_area(ex[0], ey[0], ex[1], ey[1], ex[2], ey[2]) <= 0.0)
      throw NumericalError(fmt::format("an element inverted near {} at Picard iteration {}",
                                       where((ex[0] + ex[1] + ex[2]) / 3, (ey[0] + ey[1] + ey[2]) / 3),
                                       iteration + 1));
    return pspg_element(ex, ey, {un[t[0]], un[t[1]], un[t[2]]}, {vn[t[0]], vn[t[1]], vn[t[2]]},
                        element_params);
  };

  Eigen::VectorXd rhs(ndof), sol(ndof);
  std::vector<double> rx(nn, 0.0), ry(nn, 0.0), rx_old(nn, 0.0), ry_old(nn, 0.0);
  double omega = 1.0;
  bool converged = false;
  double increment = 1.0;
  const double velocity_floor = 1e-6 * def_.scaling_velocity * std::sqrt(static_cast<double>(nn));
  // True when no element of the midpoint configuration is inverted.
  auto configuration_valid = [&] {
    set_configuration();
    for (const auto& t : mesh.triangles)
      if (signed_area(nx[t[0]], ny[t[0]], nx[t[1]], ny[t[1]], nx[t[2]], ny[t[2]]) <= 0.0) return false;
    return true;
  };
  double last_relax = 0.0;
  for (int k = 0; k < def_.picard_max_iterations && !converged; ++k) {
    clock = Clock::now();
    // An iterate that inverts an element (an impact can overshoot) is pulled back towards the
    // previous one, halving the last update, before the step is declared failed.
    for (int back = 0; k > 0 && back < 4 && !configuration_valid(); ++back) {
      last_relax *= 0.5;
      for (std::size_t n = 0; n < nn; ++n) ux[n] -= last_relax * rx_old[n], uy[n] -= last_relax * ry_old[n];
    }
    set_configuration();
    std::fill(A.valuePtr(), A.valuePtr() + A.nonZeros(), 0.0);
    rhs.setZero();
    for (std::size_t e = 0; e < ne; ++e) {
      const auto& t = mesh.triangles[e];
      ElementSystem es = element(t, k);
      // Rotate the velocity dofs of free-slip wall nodes into their (t, n) frame.
      for (int a = 0; a < 3; ++a) {
        const NodeDofs& d = dofs[t[a]];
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
      for (int a = 0; a < 3; ++a) es.b[3 * a + 2] += volume_change[e] / (3.0 * dt);  // (q, div u) = (q, s)
      const auto g = local_dofs(t);
      std::array<double, 9> imposed{};
      for (int a = 0; a < 3; ++a)
        imposed[3 * a] = dofs[t[a]].u_imposed[0], imposed[3 * a + 1] = dofs[t[a]].u_imposed[1];
      for (int r = 0; r < 9; ++r) {
        if (g[r] < 0) continue;
        double b = es.b[r];
        for (int c = 0; c < 9; ++c) {
          if (g[c] >= 0) A.valuePtr()[slot[81 * e + 9 * r + c]] += es.a[9 * r + c];
          else b -= es.a[9 * r + c] * imposed[c];
        }
        rhs[g[r]] += b;
      }
    }
    stats.seconds_assemble += seconds_since(clock);

    clock = Clock::now();
    // Later Picard iterations change the matrix only through the geometry, by dt/2 times the
    // change of velocity: the last factorization, with iterative refinement against the new
    // matrix, solves them; a fresh factorization is made when refinement stalls.
    if (k == 0 && !solver_->analyze(A))
      throw NumericalError(fmt::format("the {} analysis of the system failed", solver_->name()));
    bool solved = false;
    if (k > 0) {
      const double target = kRefinementTolerance * rhs.norm();
      Eigen::VectorXd x = sol, dx(ndof);
      for (int r = 0; r < kRefinementSteps && !solved; ++r) {
        const Eigen::VectorXd residual = rhs - A * x;
        if (!residual.allFinite()) break;
        if (residual.norm() <= target) solved = true;
        else if (solver_->solve(residual, dx)) x += dx;
        else break;
      }
      if (solved) sol = x;
    }
    if (!solved) {
      if (!solver_->factorize(A))
        throw NumericalError(fmt::format("{} could not factorize the system ({} unknowns): singular",
                                         solver_->name(), ndof));
      ++stats.factorizations;
      if (!solver_->solve(rhs, sol)) throw NumericalError(fmt::format("{} failed to solve the system", solver_->name()));
    }
    if (!sol.allFinite()) {
      for (std::size_t n = 0; n < nn; ++n)
        for (int dof : {dofs[n].u[0], dofs[n].u[1], dofs[n].p})
          if (dof >= 0 && !std::isfinite(sol[dof]))
            throw NumericalError(fmt::format("a non-finite value in the solution near {}",
                                             where(nx[n], ny[n])));
      throw NumericalError(fmt::format("{} gave a non-finite solution", solver_->name()));
    }
    stats.seconds_solve += seconds_since(clock);

    // Picard with Aitken's dynamic relaxation: the geometry makes the fixed point converge only
    // linearly (a factor 0.3 per iteration at an impact); Aitken's factor omega extrapolates it.
    double change2 = 0.0, size2 = 0.0, worst = -1.0;
    std::size_t worst_node = 0;
    for (std::size_t n = 0; n < nn; ++n) {
      const NodeDofs& d = dofs[n];
      if (!mesh.in_element[n]) continue;
      const double s = d.u[0] >= 0 ? sol[d.u[0]] : d.u_imposed[0];
      const double c = d.u[1] >= 0 ? sol[d.u[1]] : d.u_imposed[1];
      const double vx = d.rotated ? d.tx * s - d.ty * c : s;
      const double vy = d.rotated ? d.ty * s + d.tx * c : c;
      rx[n] = vx - ux[n], ry[n] = vy - uy[n];
      const double change = std::hypot(rx[n], ry[n]);
      change2 += change * change;
      size2 += vx * vx + vy * vy;
      if (change > worst) worst = change, worst_node = n;
      pr[n] = d.p >= 0 ? sol[d.p] : 0.0;
    }
    if (k > 0) {
      double num = 0.0, den = 0.0;
      for (std::size_t n = 0; n < nn; ++n) {
        const double dx = rx[n] - rx_old[n], dy = ry[n] - ry_old[n];
        num += rx_old[n] * dx + ry_old[n] * dy;
        den += dx * dx + dy * dy;
      }
      omega = den > 0.0 ? std::clamp(-omega * num / den, 0.1, 1.0) : 1.0;
    }
    std::swap(rx, rx_old), std::swap(ry, ry_old);
    increment = std::sqrt(change2) / std::max(std::sqrt(size2), velocity_floor);
    stats.picard_iterations = k + 1;
    stats.picard_increment = increment;
    converged = increment < def_.picard_tolerance;
    const double relax = converged ? 1.0 : omega;  // a converged step keeps the solve's own u
    for (std::size_t n = 0; n < nn; ++n) ux[n] += relax * rx_old[n], uy[n] += relax * ry_old[n];
    last_relax = relax;
    if (!converged && k + 1 == def_.picard_max_iterations)
      throw NumericalError(fmt::format(
          "Picard iterations did not converge in {} (relative velocity increment {:.3g} > {:.3g}; "
          "largest change {:.3g} m/s near {})",
          def_.picard_max_iterations, increment, def_.picard_tolerance, worst,
          where(P.x[std::min(worst_node, np - 1)], P.y[std::min(worst_node, np - 1)])));
  }

  // Loads: the reaction at each wall node is the residual of its momentum rows (DESIGN step 4).
  clock = Clock::now();
  set_configuration();
  WallLoads& loads = next.loads;
  loads.fx.assign(nw, 0.0), loads.fy.assign(nw, 0.0), loads.p.assign(nw, 0.0), loads.wet.assign(nw, 0);
  for (const auto& t : mesh.triangles) {
    if (!mesh.is_wall(t[0]) && !mesh.is_wall(t[1]) && !mesh.is_wall(t[2])) continue;
    const ElementSystem es = element(t, def_.picard_max_iterations);
    std::array<double, 9> state;
    for (int a = 0; a < 3; ++a) state[3 * a] = ux[t[a]], state[3 * a + 1] = uy[t[a]], state[3 * a + 2] = pr[t[a]];
    const auto r = momentum_residual(es, state);
    for (int a = 0; a < 3; ++a)
      if (mesh.is_wall(t[a])) {
        const std::size_t j = t[a] - np;
        loads.fx[j] -= r[2 * a], loads.fy[j] -= r[2 * a + 1];
      }
  }
  for (std::size_t j = 0; j < nw; ++j)
    if (mesh.in_element[np + j]) loads.wet[j] = 1, loads.p[j] = pr[np + j];

  // Move (DESIGN step 6): x^{n+1} = x^n + dt v^{n+1}; free particles fly under gravity.
  next.x_before = P.x, next.y_before = P.y;
  for (std::size_t i = 0; i < np; ++i) {
    if (mesh.in_element[i]) {
      P.vx[i] = ux[i], P.vy[i] = uy[i], P.p[i] = pr[i];
    } else {
      P.vx[i] += dt * def_.gravity.x, P.vy[i] += dt * def_.gravity.y, P.p[i] = 0.0;
    }
    const double x_before = P.x[i], y_before = P.y[i];
    P.x[i] += dt * P.vx[i], P.y[i] += dt * P.vy[i];
    if (!std::isfinite(P.x[i]) || !std::isfinite(P.y[i]) || !std::isfinite(P.vx[i]) || !std::isfinite(P.vy[i]))
      throw NumericalError(fmt::format("particle {} has a non-finite {} after the move, from {}",
                                       P.id[i], std::isfinite(P.vx[i]) && std::isfinite(P.vy[i]) ? "position" : "velocity",
                                       where(x_before, y_before)));
    std::uint8_t f = 0;
    if (mesh.free_surface[i]) f |= kFreeSurface;
    if (mesh.in_element[i]) f |= kInElement;
    P.flags[i] = f;
  }
  for (const auto& t : mesh.triangles)
    if (mesh.is_wall(t[0]) || mesh.is_wall(t[1]) || mesh.is_wall(t[2]))
      for (int n : t)
        if (!mesh.is_wall(n)) P.flags[n] |= kContact;
  next.mesh = std::move(mesh);
  next.walls = walls;
  ++next.steps;
  stats.seconds_move = seconds_since(clock);
  state_ = std::move(next);
  return stats;
}

namespace {
/// Lumped nodal areas of the particles, m^2; a particle outside every element gets h^2.
std::vector<double> nodal_areas(const Particles& P, const Mesh& mesh, const WallNodes& w, double h) {
  const std::size_t np = P.size();
  std::vector<double> a(np, 0.0);
  auto X = [&](int n) { return mesh.is_wall(n) ? Vec2{w.x[n - np], w.y[n - np]} : Vec2{P.x[n], P.y[n]}; };
  for (const auto& t : mesh.triangles) {
    const Vec2 p0 = X(t[0]), p1 = X(t[1]), p2 = X(t[2]);
    const double third = signed_area(p0.x, p0.y, p1.x, p1.y, p2.x, p2.y) / 3.0;
    for (int n : t)
      if (!mesh.is_wall(n)) a[n] += third;
  }
  for (std::size_t i = 0; i < np; ++i)
    if (i >= mesh.in_element.size() || !mesh.in_element[i]) a[i] = h * h;
  return a;
}
}  // namespace

double FluidSolver::area() const {
  return mesh_area(state_.mesh, state_.particles.x, state_.particles.y, state_.walls.x, state_.walls.y);
}

double FluidSolver::kinetic_energy() const {
  const Particles& P = state_.particles;
  const auto a = nodal_areas(P, state_.mesh, state_.walls, def_.spacing);
  double e = 0.0;
  for (std::size_t i = 0; i < P.size(); ++i) e += a[i] * (P.vx[i] * P.vx[i] + P.vy[i] * P.vy[i]);
  return 0.5 * def_.density * e;
}

Vec2 FluidSolver::momentum() const {
  const Particles& P = state_.particles;
  const auto a = nodal_areas(P, state_.mesh, state_.walls, def_.spacing);
  Vec2 m{0.0, 0.0};
  for (std::size_t i = 0; i < P.size(); ++i) m = m + (def_.density * a[i]) * Vec2{P.vx[i], P.vy[i]};
  return m;
}

}  // namespace gannet::fluid
