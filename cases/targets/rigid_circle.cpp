// The case format's "rigid_circle": a fixed circular cylinder the fluid flows around
// (structure/rigid_circle.hpp).

#include "cases/target_registry.hpp"
#include "structure/rigid_circle.hpp"

namespace gannet::cases {

void register_rigid_circle() {
  using structure::RigidCircleDef;
  TargetType<RigidCircleDef> t;
  t.name = "rigid_circle";
  t.keys = {"center", "radius", "node_spacing"};
  t.read = [](const Scope& s, const TargetContext& context) {
    RigidCircleDef d;
    d.name = s.name();
    d.node_spacing = s.number("node_spacing", context.spacing, kPositive, "m", "1.0e-3");
    d.center = s.vec2("center", std::nullopt, "m", "[0.0, -0.02]");
    d.radius = s.number("radius", std::nullopt, kPositive, "m", "0.02");
    return d;
  };
  t.write = [](const RigidCircleDef& d, TomlWriter& w) {
    w.line("center", toml_vec(d.center), "m");
    w.line("radius", toml_number(d.radius), "m");
    w.line("node_spacing", toml_number(d.node_spacing), "m");
  };
  t.check = [](const RigidCircleDef& d) { return structure::check(d); };
  t.build = [](const RigidCircleDef& d) { return std::make_unique<structure::RigidCircle>(d); };
  register_target(std::move(t));
}

}  // namespace gannet::cases
