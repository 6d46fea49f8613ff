#pragma once
// A fixed circular cylinder (docs/design.md, the targets): the fluid flows around it. Its wall is a
// closed polygon of nodes on the circle, mirror-symmetric about the vertical through its centre.

#include <optional>
#include <string>

#include "common/vec2.hpp"
#include "structure/fixed_target.hpp"
#include "structure/outline.hpp"

namespace gannet::structure {

struct RigidCircleDef {
  std::string name = "cylinder";
  Vec2 center{0.0, 0.0};      ///< the centre, m
  double radius = 0.0;        ///< R, m (> 0)
  double node_spacing = 0.0;  ///< wall-node spacing along the circle, m (> 0, at most R)
};

/// The first problem of a circle's definition (a radius or spacing <= 0, a spacing over R), or
/// nullopt.
std::optional<DefProblem> check(const RigidCircleDef& def);

class RigidCircle final : public FixedTarget {
 public:
  /// @pre check(def) finds nothing (else std::invalid_argument).
  explicit RigidCircle(const RigidCircleDef& def);

  /// Its wall: N = max(8, 2 round(pi R / node_spacing)) nodes on the circle, node 0 at the top,
  /// clockwise (the fluid outside on the left of each segment); node N - k mirrors node k.
  const Outline& outline() const { return outline_; }
  /// A point inside the wall polygon goes out by Outline::push_out (the x0 are unused).
  std::size_t recover_penetration(const std::vector<double>& x0, const std::vector<double>& y0,
                                  std::vector<double>& x, std::vector<double>& y,
                                  double clearance) const override;

 private:
  RigidCircleDef def_;
  Outline outline_;
};

}  // namespace gannet::structure
