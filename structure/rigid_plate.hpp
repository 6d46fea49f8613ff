#pragma once
// A fixed straight wall on a Box2D static body (DESIGN.md targets table).

#include <memory>
#include <string>

#include "common/vec2.hpp"
#include "structure/target.hpp"

namespace gannet::structure {

struct RigidPlateDef {
  std::string name = "plate";
  Vec2 start{-0.1, 0.0};      ///< first end, m
  Vec2 end{0.1, 0.0};         ///< second end, m; the fluid side is on the left of start -> end
  double node_spacing = 0.0;  ///< target wall-node spacing, m (> 0); a node sits at the centre
};

class RigidPlate final : public Target {
 public:
  /// @pre start != end and node_spacing > 0.
  explicit RigidPlate(const RigidPlateDef& def);
  ~RigidPlate() override;

  const std::string& name() const override { return def_.name; }
  WallGeometry wall() const override { return wall_; }
  void set_loads(const std::vector<double>& fx, const std::vector<double>& fy) override;
  void advance(double /*dt*/) override {}  // fixed: nothing moves
  void save_state() override {}            // fixed: no state changes
  void restore_state() override {}
  std::vector<Reported> report() const override;

  /// Distance from p to the plate, m, by Box2D's distance query on the plate's edge shape.
  double distance(Vec2 p) const;

 private:
  struct Box2D;
  RigidPlateDef def_;
  WallGeometry wall_;
  Vec2 force_{0.0, 0.0};  ///< total fluid force, N/m
  std::unique_ptr<Box2D> box2d_;
};

}  // namespace gannet::structure
