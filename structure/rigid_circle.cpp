#include "structure/rigid_circle.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace gannet::structure {

std::optional<DefProblem> check(const RigidCircleDef& def) {
  if (!std::isfinite(def.center.x) || !std::isfinite(def.center.y))
    return DefProblem{"center", "must be finite", "Give center as [x, y] in m"};
  if (!(def.radius > 0.0) || !std::isfinite(def.radius))
    return DefProblem{"radius", fmt::format("must be a finite number > 0 m, not {}", def.radius),
                      "Set radius in m, e.g. radius = 0.02"};
  if (!(def.node_spacing > 0.0) || !(def.node_spacing <= def.radius))
    return DefProblem{
        "node_spacing",
        fmt::format("must be in (0, radius = {} m], not {}", def.radius, def.node_spacing),
        "Set node_spacing to at most the radius (it defaults to the fluid spacing h)"};
  if (2.0 * std::numbers::pi * def.radius / def.node_spacing > kMaxWallNodes)
    return DefProblem{"node_spacing",
                      fmt::format("{} m gives more than {:g} wall nodes on a circle of radius {} m",
                                  def.node_spacing, kMaxWallNodes, def.radius),
                      "Increase node_spacing (it defaults to the fluid spacing h)"};
  return std::nullopt;
}

RigidCircle::RigidCircle(const RigidCircleDef& def) : FixedTarget(def.name), def_(def) {
  if (const auto problem = check(def)) throw_invalid("RigidCircle '" + def.name + "'", *problem);
  const long half = std::max(4L, std::lround(std::numbers::pi * def.radius / def.node_spacing));
  const long count = 2 * half;
  std::vector<Vec2> nodes(static_cast<std::size_t>(count));
  // Node k at the angle 2 pi k / N clockwise from the top. The right half is computed and the
  // left half mirrored, so that the wall is symmetric to the last bit.
  for (long k = 0; k <= half; ++k) {
    const double angle = std::numbers::pi * static_cast<double>(k) / static_cast<double>(half);
    const Vec2 offset{def.radius * std::sin(angle), def.radius * std::cos(angle)};
    nodes[static_cast<std::size_t>(k)] = def.center + offset;
    if (k > 0 && k < half)
      nodes[static_cast<std::size_t>(count - k)] = def.center + Vec2{-offset.x, offset.y};
  }
  nodes[0].x = nodes[static_cast<std::size_t>(half)].x = def.center.x;  // exactly on the axis
  for (const Vec2 p : nodes) wall_.x.push_back(p.x), wall_.y.push_back(p.y);
  wall_.vx.assign(nodes.size(), 0.0);
  wall_.vy.assign(nodes.size(), 0.0);
  wall_.closed = true;
  outline_ = Outline(std::move(nodes), true);
}

std::size_t RigidCircle::recover_penetration(const std::vector<double>& /*x0*/,
                                             const std::vector<double>& /*y0*/,
                                             std::vector<double>& x, std::vector<double>& y,
                                             double clearance) const {
  return outline_.push_out_inside(x, y, clearance);
}

}  // namespace gannet::structure
