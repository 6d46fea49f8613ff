// The case format's "rigid_leading_edge": a fixed closed outline, a B-spline nose plus straight
// segments (structure/rigid_leading_edge.hpp).

#include "structure/rigid_leading_edge.hpp"
#include "cases/target_registry.hpp"

namespace gannet::cases {

void register_rigid_leading_edge() {
  using structure::RigidLeadingEdgeDef;
  auto t = target_type<structure::RigidLeadingEdge, RigidLeadingEdgeDef>(
      "rigid_leading_edge", {"nose", "degree", "straight", "node_spacing"});
  t.read = [](const Scope& s, const TargetContext& context) {
    RigidLeadingEdgeDef d;
    d.name = s.name();
    d.node_spacing = read_node_spacing(s, context);
    d.degree = s.integer("degree", d.degree, 1, "2");
    d.nose_control_points =
        s.points("nose", 1, "m", "[[-0.040, -0.100], [0.0, 0.100], [0.040, -0.100]]");
    d.straight_points = s.points("straight", 0, "m", "[[0.0, -0.300]]");
    return d;
  };
  t.write = [](const RigidLeadingEdgeDef& d, TomlWriter& w) {
    w.line("nose", toml_points(d.nose_control_points), "m, B-spline control points");
    w.line("degree", std::to_string(d.degree));
    w.line("straight", toml_points(d.straight_points), "m, nose end -> these -> nose start");
    w.line("node_spacing", toml_number(d.node_spacing), "m");
  };
  register_target(std::move(t));
}

}  // namespace gannet::cases
