#include "fluid/volume_correction.hpp"

#include <algorithm>
#include <limits>

namespace gannet::fluid {

double particle_share(const Mesh& mesh, const std::array<int, 3>& t, Vec2 a, Vec2 b, Vec2 c) {
  const int k = 3 - mesh.is_wall(t[0]) - mesh.is_wall(t[1]) - mesh.is_wall(t[2]);
  return signed_area(a.x, a.y, b.x, b.y, c.x, c.y) / k;
}

// Each particle's share of the fluid domain, m^2: the sum of its particle_share()s, so the
// shares add up to the domain's area.
std::vector<double> owned_volumes(const Mesh& mesh, const std::vector<double>& px,
                                  const std::vector<double>& py, const std::vector<double>& wx,
                                  const std::vector<double>& wy) {
  const std::size_t np = px.size();
  auto X = [&](int n) {
    return mesh.is_wall(n) ? Vec2{wx[n - np], wy[n - np]} : Vec2{px[n], py[n]};
  };
  std::vector<double> v(np, 0.0);
  for (const auto& t : mesh.triangles) {
    const double share = particle_share(mesh, t, X(t[0]), X(t[1]), X(t[2]));
    for (int n : t)
      if (!mesh.is_wall(n)) v[n] += share;
  }
  return v;
}

// Gives reference volumes to the particles that have none yet (Particles::volume < 0): their
// share of `mesh`, or h^2 for a particle outside every element.
void set_missing_volumes(Particles& P, const Mesh& mesh, const WallNodes& w, double h) {
  P.volume.resize(P.size(), -1.0);
  P.dilatation.resize(P.size(), 0.0);
  if (std::none_of(P.volume.begin(), P.volume.end(), [](double v) { return v < 0.0; })) return;
  const std::vector<double> owned = owned_volumes(mesh, P.x, P.y, w.x, w.y);
  for (std::size_t i = 0; i < P.size(); ++i)
    if (P.volume[i] < 0.0)
      P.volume[i] = i < mesh.in_element.size() && mesh.in_element[i] ? owned[i] : h * h;
}

namespace {

// Each fragment's number of particles.
std::vector<int> fragment_sizes(const Mesh& mesh, std::size_t np) {
  std::vector<int> count(mesh.fragment_count, 0);
  for (std::size_t i = 0; i < np; ++i)
    if (mesh.fragment[i] >= 0) ++count[mesh.fragment[i]];
  return count;
}

// The size from which a fragment is a body (body_particles).
int body_size(const std::vector<int>& count) {
  const int largest = count.empty() ? 0 : *std::max_element(count.begin(), count.end());
  return std::min(kSprayParticles, largest);
}

// The particles of the bodies (fragments of body_size particles or more), in order.
std::vector<std::size_t> body_particles(const Particles& P, const Mesh& mesh,
                                        const std::vector<int>& count) {
  const int size = body_size(count);
  std::vector<std::size_t> body;
  for (std::size_t i = 0; i < P.size(); ++i)
    if (mesh.fragment[i] >= 0 && count[mesh.fragment[i]] >= size) body.push_back(i);
  return body;
}

// The fragment of the particle of `body` nearest to particle i. @pre body is not empty.
int nearest_body(const Particles& P, const Mesh& mesh, const std::vector<std::size_t>& body,
                 std::size_t i) {
  std::size_t best = body[0];
  double d2 = std::numeric_limits<double>::infinity();
  for (std::size_t j : body) {
    const double dx = P.x[j] - P.x[i], dy = P.y[j] - P.y[i];
    if (dx * dx + dy * dy < d2) d2 = dx * dx + dy * dy, best = j;
  }
  return mesh.fragment[best];
}

}  // namespace

std::vector<int> surplus_destinations(const Particles& P, const Mesh& mesh) {
  const std::vector<int> count = fragment_sizes(mesh, P.size());
  const std::vector<std::size_t> body = body_particles(P, mesh, count);
  std::vector<int> to(mesh.fragment_count, -1);
  if (body.empty()) return to;
  const int size = body_size(count);
  for (std::size_t i = 0; i < P.size(); ++i) {
    const int f = mesh.fragment[i];
    if (f < 0 || to[f] >= 0) continue;  // not in one, or not its first particle
    to[f] = count[f] >= size ? f : nearest_body(P, mesh, body, i);
  }
  return to;
}

// PFEM carries mass on the mesh, and a lone particle has none; nor can a few particles hold
// more area than their triangles give them. So a particle that the fluid domain no longer holds
// (it flies off alone, as spray; told apart by its kInElement flag, still the last step's)
// leaves its reference volume to the nearest body (a fragment of at least kSprayParticles
// particles), and a spray fragment passes the difference between its reference volume and its
// area to the nearest body. A body takes what it is given in proportion to its particles'
// reference volumes. The total is unchanged.
void settle_spray_volumes(Particles& P, const Mesh& mesh, const std::vector<double>& owned) {
  const std::size_t np = P.size();
  const int nf = mesh.fragment_count;
  const std::vector<int> count = fragment_sizes(mesh, np);
  const int bodies = body_size(count);
  const std::vector<std::size_t> body = body_particles(P, mesh, count);
  if (body.empty()) return;
  std::vector<double> area(nf, 0.0), reference(nf, 0.0), gain(nf, 0.0);
  std::vector<std::size_t> first(nf, np);
  for (std::size_t i = 0; i < np; ++i) {
    const int f = mesh.fragment[i];
    if (f >= 0) {
      area[f] += owned[i], reference[f] += P.volume[i];
      if (first[f] == np) first[f] = i;
    } else if ((P.flags[i] & kInElement) && P.volume[i] > 0.0) {
      gain[nearest_body(P, mesh, body, i)] += P.volume[i];
      P.volume[i] = 0.0;
    }
  }
  std::vector<double> scale(nf, 1.0);
  for (int f = 0; f < nf; ++f) {
    if (count[f] >= bodies || area[f] <= 0.0) continue;
    gain[nearest_body(P, mesh, body, first[f])] += reference[f] - area[f];
    if (reference[f] > 0.0) {
      scale[f] = area[f] / reference[f];
    } else {  // made only of returning spray: its particles take their shares of it
      for (std::size_t i = 0; i < np; ++i)
        if (mesh.fragment[i] == f) P.volume[i] = owned[i];
    }
  }
  for (int f = 0; f < nf; ++f)
    if (count[f] >= bodies && reference[f] > 0.0)
      scale[f] = std::max(0.0, 1.0 + gain[f] / reference[f]);
  for (std::size_t i = 0; i < np; ++i)
    if (mesh.fragment[i] >= 0) P.volume[i] *= scale[mesh.fragment[i]];
}

// Each particle's fragment in the mesh of t^n, by particle id (ids survive the reordering,
// removals and additions of the next remesh); a particle in no fragment is left out.
FragmentsById fragments_by_id(const Particles& P, const Mesh& mesh) {
  FragmentsById of;
  of.reserve(P.size());
  for (std::size_t i = 0; i < P.size() && i < mesh.fragment.size(); ++i)
    if (mesh.fragment[i] >= 0) of.emplace(P.id[i], mesh.fragment[i]);
  return of;
}

// When a body splits, its parts share its reference volume in proportion to their areas. A
// particle's reference volume is its share of the first mesh that held it, and that share
// changes as the flow carries it from the interior to the surface (a surface particle owns
// about half the area of an interior one), so the reference volumes of one part of a body say
// little about that part's area. Each fragment's parent is the fragment of t^n that most of its
// particles come from; the parts of a parent are the bodies (of at least kSprayParticles
// particles, or the largest) that have it as parent, and their total reference volume is
// unchanged.
void share_volume_at_splits(Particles& P, const Mesh& mesh, const std::vector<double>& owned,
                            const FragmentsById& previous) {
  const std::size_t np = P.size();
  const int nf = mesh.fragment_count;
  if (nf < 2 || previous.empty()) return;
  std::vector<int> count(nf, 0);
  std::vector<double> area(nf, 0.0), reference(nf, 0.0);
  std::vector<std::unordered_map<int, int>> votes(nf);
  for (std::size_t i = 0; i < np; ++i) {
    const int f = mesh.fragment[i];
    if (f < 0) continue;
    ++count[f], area[f] += owned[i], reference[f] += P.volume[i];
    if (const auto it = previous.find(P.id[i]); it != previous.end()) ++votes[f][it->second];
  }
  const int largest = *std::max_element(count.begin(), count.end());
  const int body_size = std::min(kSprayParticles, largest);
  std::unordered_map<int, std::vector<int>> parts;  // parent -> its body parts
  for (int f = 0; f < nf; ++f) {
    if (count[f] < body_size || votes[f].empty() || area[f] <= 0.0 || reference[f] <= 0.0) continue;
    const auto parent =
        std::max_element(votes[f].begin(), votes[f].end(),
                         [](const auto& a, const auto& b) { return a.second < b.second; });
    parts[parent->first].push_back(f);
  }
  std::vector<double> scale(nf, 1.0);
  for (const auto& [parent, fs] : parts) {
    if (fs.size() < 2) continue;
    double v = 0.0, a = 0.0;
    for (int f : fs) v += reference[f], a += area[f];
    for (int f : fs) scale[f] = area[f] * (v / a) / reference[f];
  }
  for (std::size_t i = 0; i < np; ++i)
    if (mesh.fragment[i] >= 0) P.volume[i] *= scale[mesh.fragment[i]];
}

// The area change that the continuity equation imposes on each element over the step, m^2
// (FluidDef::mass_correction). Each fragment's area error, its area minus the reference volumes
// of its particles, sets a target: a uniform dilatation that restores the fraction beta of it.
// A particle's share of the mesh is not a measure of its mass (an edge flip moves area between
// particles), but a fragment's area is; and spray takes no volume away (settle_spray_volumes).
// The dilatation applied moves towards the target by kCorrectionSmoothing per step, its state
// carried by the particles (Particles::dilatation) through merges and splits of fragments: the
// pressure that drives a dilatation answers its change from one step to the next, about
// rho (R/dt)^2 times the change for a body of size R, and remeshing makes the area error jitter
// from step to step, so an unsmoothed correction would be pressure noise.
std::vector<double> volume_corrections(Particles& P, const Mesh& mesh, const WallNodes& w,
                                       double beta, const FragmentsById& previous,
                                       const std::vector<double>& density_ratio) {
  std::vector<double> change(mesh.triangles.size(), 0.0);
  if (beta <= 0.0 || mesh.fragment_count == 0) return change;
  const std::size_t np = P.size();
  const std::vector<double> owned = owned_volumes(mesh, P.x, P.y, w.x, w.y);
  settle_spray_volumes(P, mesh, owned);
  share_volume_at_splits(P, mesh, owned, previous);
  const int nf = mesh.fragment_count;
  std::vector<double> area(nf, 0.0), reference(nf, 0.0), applied(nf, 0.0);
  for (std::size_t i = 0; i < np; ++i) {
    const int f = mesh.fragment[i];
    if (f < 0) continue;
    // The weakly compressible fluid's area at p = 0 (its mass over rho0) is what the reference
    // volumes count.
    const double at_rest = density_ratio.empty() ? owned[i] : owned[i] * density_ratio[i];
    area[f] += at_rest, reference[f] += P.volume[i], applied[f] += owned[i] * P.dilatation[i];
  }
  std::vector<double> rate(nf, 0.0);  // relative area change of the fragment in this step
  for (int f = 0; f < nf; ++f) {
    if (area[f] <= 0.0) continue;
    const double target = std::clamp(-beta * (area[f] - reference[f]) / area[f],
                                     -kMaxVolumeCorrection, kMaxVolumeCorrection);
    const double last = applied[f] / area[f];
    rate[f] = last + kCorrectionSmoothing * (target - last);
  }
  for (std::size_t i = 0; i < np; ++i)
    P.dilatation[i] = mesh.fragment[i] >= 0 ? rate[mesh.fragment[i]] : 0.0;
  auto X = [&](int n) {
    return mesh.is_wall(n) ? Vec2{w.x[n - np], w.y[n - np]} : Vec2{P.x[n], P.y[n]};
  };
  for (std::size_t e = 0; e < mesh.triangles.size(); ++e) {
    const auto& t = mesh.triangles[e];
    const double share = particle_share(mesh, t, X(t[0]), X(t[1]), X(t[2]));
    for (int n : t)
      if (!mesh.is_wall(n) && mesh.fragment[n] >= 0) change[e] += rate[mesh.fragment[n]] * share;
  }
  return change;
}

double mesh_area(const Mesh& mesh, const std::vector<double>& px, const std::vector<double>& py,
                 const std::vector<double>& wx, const std::vector<double>& wy) {
  const std::size_t np = px.size();
  auto X = [&](int n) {
    return mesh.is_wall(n) ? Vec2{wx[n - np], wy[n - np]} : Vec2{px[n], py[n]};
  };
  double total = 0.0;
  for (const auto& t : mesh.triangles) {
    const Vec2 a = X(t[0]), b = X(t[1]), c = X(t[2]);
    total += signed_area(a.x, a.y, b.x, b.y, c.x, c.y);
  }
  return total;
}

std::vector<double> nodal_areas(const Particles& P, const Mesh& mesh, const WallNodes& w,
                                double h) {
  const std::size_t np = P.size();
  std::vector<double> a(np, 0.0);
  auto X = [&](int n) {
    return mesh.is_wall(n) ? Vec2{w.x[n - np], w.y[n - np]} : Vec2{P.x[n], P.y[n]};
  };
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

}  // namespace gannet::fluid
