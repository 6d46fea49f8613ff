// The jet of cases/jet_cylinder.toml on the rigid circle: the problem is symmetric about the
// jet's axis, so the cylinder feels no lateral force, and the fluid flows round it without
// entering it.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "cases/case_reader.hpp"
#include "cases/scenario.hpp"
#include "structure/rigid_circle.hpp"

namespace gannet::cases {
namespace {

namespace fs = std::filesystem;

// Through the impact, to 1.5 ms (the jet meets the cylinder, 1 mm below it at 10 m/s, at
// 0.1 ms, and spreads over its top), the lateral impulse is under 1e-3 of the vertical one: the
// particles, the wall and the mesh stay mirror images, to round-off for the first 30 steps. Later
// the two sheets that wrap round the cylinder separate from it where the smallest asymmetry
// decides (it starts at the cells on the axis, which no triangulation divides symmetrically),
// and the force is not checked. Over the whole run (12.1 ms) no particle ends a step inside the
// cylinder's wall.
TEST(JetOnCylinder, TheImpactIsSymmetricAndTheFluidNeverEntersTheCylinder) {
  const CaseDef def = resolve_case(read_case_file(
      fs::path(GANNET_SOURCE_DIR) / "cases" / "jet_cylinder.toml", {"output.progress=false"}));
  auto sim = build_simulation(def);
  sim->initialize();
  const auto* cylinder = dynamic_cast<const structure::RigidCircle*>(sim->targets().at(0).get());
  ASSERT_NE(cylinder, nullptr);
  constexpr double kImpact = 1.5e-3;  // s
  Vec2 impulse{0.0, 0.0};             // N s/m, through the impact
  while (sim->is_ongoing()) {
    const coupling::StepReport r = sim->advance();
    const auto& P = sim->fluid().particles();
    for (std::size_t i = 0; i < P.size(); ++i)
      ASSERT_FALSE(cylinder->outline().contains({P.x[i], P.y[i]}))
          << "particle " << P.id[i] << " inside the cylinder after step " << r.step;
    if (sim->time() <= kImpact + 1e-9) impulse = impulse + r.dt * cylinder->force();
  }
  EXPECT_LT(impulse.y, -0.1);  // the jet pushes the cylinder down: 20 N s/m of momentum arrive
  EXPECT_LT(std::abs(impulse.x), 1e-3 * std::abs(impulse.y));
}

}  // namespace
}  // namespace gannet::cases
