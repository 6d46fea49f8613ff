#include "cases/scenario.hpp"

#include <cmath>
#include <stdexcept>

#include "structure/rigid_plate.hpp"

namespace gannet::cases {

fluid::Particles seed_body(const BodyDef& body, double h) {
  fluid::Particles P;
  if (body.shape != "rectangle") throw std::invalid_argument("seed_body: unknown shape " + body.shape);
  const long nx = std::max(1L, std::lround(body.size.x / h));
  const long ny = std::max(1L, std::lround(body.size.y / h));
  const double x0 = body.center.x - 0.5 * body.size.x, y0 = body.center.y - 0.5 * body.size.y;
  for (long j = 0; j <= ny; ++j)
    for (long i = 0; i <= nx; ++i)
      P.push_back(x0 + body.size.x * static_cast<double>(i) / static_cast<double>(nx),
                  y0 + body.size.y * static_cast<double>(j) / static_cast<double>(ny), body.velocity.x,
                  body.velocity.y);
  return P;
}

std::unique_ptr<coupling::Simulation> build_simulation(const CaseDef& def) {
  const double h = def.fluid.spacing;
  fluid::Particles particles;
  for (const auto& body : def.bodies) {
    const fluid::Particles P = seed_body(body, h);
    for (std::size_t i = 0; i < P.size(); ++i) particles.push_back(P.x[i], P.y[i], P.vx[i], P.vy[i]);
  }
  std::vector<std::unique_ptr<structure::Target>> targets;
  for (const auto& t : def.targets) {
    if (t.type != "rigid_plate") throw std::invalid_argument("build_simulation: unknown target " + t.type);
    structure::RigidPlateDef plate;
    plate.name = t.name;
    plate.start = t.start;
    plate.end = t.end;
    plate.node_spacing = t.node_spacing.value_or(h);
    targets.push_back(std::make_unique<structure::RigidPlate>(plate));
  }
  coupling::CouplingDef coupling;
  coupling.dt = def.time.dt.value();
  coupling.end_time = def.time.end.value();
  coupling.max_retries = def.time.max_retries;
  return std::make_unique<coupling::Simulation>(coupling, fluid::FluidSolver(def.fluid, std::move(particles)),
                                                std::move(targets));
}

}  // namespace gannet::cases
