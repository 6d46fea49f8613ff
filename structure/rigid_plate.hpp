#pragma once
// A fixed straight wall on a Box2D static body (DESIGN.md targets table).

#include <memory>
#include <string>

#include "common/vec2.hpp"
#include "structure/fixed_target.hpp"

namespace gannet::structure {

struct RigidPlateDef {
  std::string name = "plate";
  Vec2 start{-0.1, 0.0};      ///< first end, m
  Vec2 end{0.1, 0.0};         ///< second end, m; the fluid side is on the left of start -> end
  double node_spacing = 0.0;  ///< target wall-node spacing, m (> 0); a node sits at the centre
};

class RigidPlate final : public FixedTarget {
 public:
  /// @pre start != end and node_spacing > 0.
  explicit RigidPlate(const RigidPlateDef& def);
  ~RigidPlate() override;

  /// Distance from p to the plate, m, by Box2D's distance query on the plate's edge shape.
  double distance(Vec2 p) const;
  /// A point whose path x0 -> x crosses the plate (Box2D's ray cast on the edge shape) goes
  /// back to where it crossed, `clearance` off the plate on the side it came from.
  std::size_t recover_penetration(const std::vector<double>& x0, const std::vector<double>& y0,
                                  std::vector<double>& x, std::vector<double>& y,
                                  double clearance) const override;

 private:
  struct Box2D;
  RigidPlateDef def_;
  std::unique_ptr<Box2D> box2d_;
};

}  // namespace gannet::structure
