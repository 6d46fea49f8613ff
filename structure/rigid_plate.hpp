#pragma once
// A fixed straight wall on a Box2D static body (docs/design.md, the targets).

#include <memory>
#include <optional>
#include <string>

#include "common/vec2.hpp"
#include "structure/fixed_target.hpp"
#include "structure/outline.hpp"

namespace gannet::structure {

struct RigidPlateDef {
  std::string name = "plate";
  Vec2 start{-0.1, 0.0};      ///< first end, m
  Vec2 end{0.1, 0.0};         ///< second end, m; the fluid side is on the left of start -> end
  double node_spacing = 0.0;  ///< target wall-node spacing, m (> 0); a node sits at the centre
};

/// The first problem of a plate's definition (equal or non-finite ends, a spacing <= 0), or
/// nullopt.
std::optional<DefProblem> check(const RigidPlateDef& def);

class RigidPlate final : public FixedTarget {
 public:
  /// @pre check(def) finds nothing (else std::invalid_argument).
  explicit RigidPlate(const RigidPlateDef& def);
  ~RigidPlate() override;

  /// The plate as a segment, start -> end.
  const Outline& outline() const { return outline_; }
  /// Distance from p (m) to the plate, m.
  double distance(Vec2 p) const { return outline_.distance(p); }
  /// A point whose path x0 -> x crosses the plate (Box2D's ray cast on the edge shape) goes
  /// back to where it crossed, `clearance` off the plate on the side it came from.
  std::size_t recover_penetration(const std::vector<double>& x0, const std::vector<double>& y0,
                                  std::vector<double>& x, std::vector<double>& y,
                                  double clearance) const override;

 private:
  struct Box2D;
  RigidPlateDef def_;
  Outline outline_;
  std::unique_ptr<Box2D> box2d_;
};

}  // namespace gannet::structure
