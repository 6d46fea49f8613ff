#include "fluid/move.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>

#include "common/error.hpp"

namespace gannet::fluid {

// Move (DESIGN step 6): x^{n+1} = x^n + dt v^{n+1}; free particles fly under gravity. Sets the
// particle flags from the mesh.
void move_particles(Particles& P, const Mesh& mesh, const std::vector<double>& ux,
                    const std::vector<double>& uy, const std::vector<double>& pr, double dt,
                    Vec2 gravity) {
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (mesh.in_element[i]) {
      P.vx[i] = ux[i], P.vy[i] = uy[i], P.p[i] = pr[i];
    } else {
      P.vx[i] += dt * gravity.x, P.vy[i] += dt * gravity.y, P.p[i] = 0.0;
    }
    const double x_before = P.x[i], y_before = P.y[i];
    P.x[i] += dt * P.vx[i], P.y[i] += dt * P.vy[i];
    if (!std::isfinite(P.x[i]) || !std::isfinite(P.y[i]) || !std::isfinite(P.vx[i]) ||
        !std::isfinite(P.vy[i]))
      throw NumericalError(
          fmt::format("particle {} has a non-finite {} after the move, from {}", P.id[i],
                      std::isfinite(P.vx[i]) && std::isfinite(P.vy[i]) ? "position" : "velocity",
                      where(x_before, y_before)));
    std::uint8_t flag = 0;
    if (mesh.free_surface[i]) flag |= kFreeSurface;
    if (mesh.in_element[i]) flag |= kInElement;
    P.flags[i] = flag;
  }
  for (const auto& t : mesh.triangles)
    if (mesh.is_wall(t[0]) || mesh.is_wall(t[1]) || mesh.is_wall(t[2]))
      for (int n : t)
        if (!mesh.is_wall(n)) P.flags[n] |= kContact;
}

}  // namespace gannet::fluid
