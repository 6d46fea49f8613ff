#include "fluid/momentum.hpp"

#include "common/vec2.hpp"
#include "fluid/volume_correction.hpp"

namespace gannet::fluid {

std::vector<double> lumped_masses(const Mesh& mesh, const std::vector<double>& x,
                                  const std::vector<double>& y, double rho) {
  std::vector<double> m(mesh.particle_count, 0.0);
  for (const auto& t : mesh.triangles) {
    const double third =
        rho * signed_area(x[t[0]], y[t[0]], x[t[1]], y[t[1]], x[t[2]], y[t[2]]) / 3.0;
    for (int n : t)
      if (!mesh.is_wall(n)) m[n] += third;
  }
  return m;
}

std::vector<double> lumped_masses(const Mesh& mesh, const std::vector<double>& x,
                                  const std::vector<double>& y, const std::vector<double>& rho) {
  std::vector<double> m(mesh.particle_count, 0.0);
  for (const auto& t : mesh.triangles) {
    const double third = signed_area(x[t[0]], y[t[0]], x[t[1]], y[t[1]], x[t[2]], y[t[2]]) / 3.0;
    for (int n : t)
      if (!mesh.is_wall(n)) m[n] += rho[n] * third;
  }
  return m;
}

void shift_to_carried_momentum(NodalFields& f, const Mesh& mesh, const Particles& P,
                               const std::vector<double>& m, const std::vector<int>& destinations) {
  const std::size_t nf = static_cast<std::size_t>(mesh.fragment_count);
  std::vector<Vec2> deficit(nf, Vec2{0.0, 0.0});  // carried less held, N s/m
  std::vector<double> mass(nf, 0.0);              // kg/m
  std::vector<int> members(nf, 0);
  for (std::size_t i = 0; i < P.size(); ++i) {
    const int k = mesh.fragment[i];
    if (k < 0) continue;
    deficit[k] = deficit[k] + (P.mass[i] - m[i]) * Vec2{P.vx[i], P.vy[i]};
    mass[k] += m[i], ++members[k];
  }
  auto bulk = [&](int k) { return k >= 0 && members[k] >= kSprayParticles && mass[k] > 0.0; };
  // A spray fragment's carried momentum beyond its own goes to the nearest body, as its
  // reference volume beyond its area does (settle_spray_volumes): the momentum is kept.
  for (std::size_t k = 0; k < nf; ++k) {
    const int to = destinations[k];
    if (!bulk(static_cast<int>(k)) && bulk(to)) deficit[to] = deficit[to] + deficit[k];
  }
  for (std::size_t i = 0; i < P.size(); ++i) {
    const int k = mesh.fragment[i];
    const Vec2 shift = bulk(k) ? (1.0 / mass[k]) * deficit[k] : Vec2{0.0, 0.0};
    f.un[i] = P.vx[i] + shift.x, f.vn[i] = P.vy[i] + shift.y;
  }
}

void carry_masses(Particles& P, const Mesh& mesh, const std::vector<double>& m, double rho,
                  double h) {
  for (std::size_t i = 0; i < P.size(); ++i)
    if (mesh.in_element[i])
      P.mass[i] = m[i];
    else if (!(P.mass[i] > 0.0))
      P.mass[i] = rho * (P.volume[i] > 0.0 ? P.volume[i] : h * h);
}

}  // namespace gannet::fluid
