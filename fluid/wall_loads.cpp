#include "fluid/wall_loads.hpp"

#include <array>

namespace gannet::fluid {

// Loads: the reaction at each wall node is the residual of its momentum rows (DESIGN step 4),
// on the configuration of the fields; `iteration` is for the message of an inverted element.
void compute_loads(const Mesh& mesh, const NodalFields& f, const ElementParams& q,
                   const std::vector<double>& ux, const std::vector<double>& uy,
                   const std::vector<double>& pr, int iteration, WallLoads& loads) {
  const std::size_t np = mesh.particle_count, nw = loads.fx.size();
  loads.fx.assign(nw, 0.0), loads.fy.assign(nw, 0.0), loads.p.assign(nw, 0.0),
      loads.wet.assign(nw, 0);
  for (const auto& t : mesh.triangles) {
    if (!mesh.is_wall(t[0]) && !mesh.is_wall(t[1]) && !mesh.is_wall(t[2])) continue;
    const ElementSystem es = element_system(t, f, q, iteration);
    std::array<double, 9> state;
    for (int a = 0; a < 3; ++a)
      state[3 * a] = ux[t[a]], state[3 * a + 1] = uy[t[a]], state[3 * a + 2] = pr[t[a]];
    const auto r = momentum_residual(es, state);
    for (int a = 0; a < 3; ++a)
      if (mesh.is_wall(t[a])) {
        const std::size_t j = t[a] - np;
        loads.fx[j] -= r[2 * a], loads.fy[j] -= r[2 * a + 1];
      }
  }
  for (std::size_t j = 0; j < nw; ++j)
    if (mesh.in_element[np + j]) loads.wet[j] = 1, loads.p[j] = pr[np + j];
}

}  // namespace gannet::fluid
