// The case format's "rigid_plate": a fixed straight wall (structure/rigid_plate.hpp).

#include "structure/rigid_plate.hpp"
#include "cases/target_registry.hpp"

namespace gannet::cases {

void register_rigid_plate() {
  using structure::RigidPlateDef;
  auto t = target_type<structure::RigidPlate, RigidPlateDef>("rigid_plate",
                                                             {"start", "end", "node_spacing"});
  t.read = [](const Scope& s, const TargetContext& context) {
    RigidPlateDef d;
    d.name = s.name();
    d.node_spacing = read_node_spacing(s, context);
    d.start = s.vec2("start", std::nullopt, "m", "[-0.1, 0.0]");
    d.end = s.vec2("end", std::nullopt, "m", "[0.1, 0.0]");
    return d;
  };
  t.write = [](const RigidPlateDef& d, TomlWriter& w) {
    w.line("start", toml_vec(d.start), "m");
    w.line("end", toml_vec(d.end), "m");
    w.line("node_spacing", toml_number(d.node_spacing), "m");
  };
  // The segment itself, not its nodes: the gap to a body and the "auto" end time use it.
  t.outline = [](const RigidPlateDef& d) { return structure::Outline({d.start, d.end}, false); };
  register_target(std::move(t));
}

}  // namespace gannet::cases
