// The case format's "rigid_circle": a fixed circular cylinder the fluid flows around
// (structure/rigid_circle.hpp).

#include "structure/rigid_circle.hpp"
#include "cases/target_registry.hpp"

namespace gannet::cases {

void register_rigid_circle() {
  using structure::RigidCircleDef;
  auto t = target_type<structure::RigidCircle, RigidCircleDef>(
      "rigid_circle", {"center", "radius", "node_spacing"});
  t.read = [](const Scope& s, const TargetContext& context) {
    RigidCircleDef d;
    d.name = s.name();
    d.node_spacing = read_node_spacing(s, context);
    d.center = s.vec2("center", std::nullopt, "m", "[0.0, -0.02]");
    d.radius = s.number("radius", std::nullopt, kPositive, "m", "0.02");
    return d;
  };
  t.write = [](const RigidCircleDef& d, TomlWriter& w) {
    w.line("center", toml_vec(d.center), "m");
    w.line("radius", toml_number(d.radius), "m");
    w.line("node_spacing", toml_number(d.node_spacing), "m");
  };
  register_target(std::move(t));
}

}  // namespace gannet::cases
