#pragma once
// What every fixed target shares: a wall that never moves, no state to save, and the fluid's
// total force as its report. Not a default of Target: a target that moves derives from Target.

#include <string>
#include <vector>

#include "common/vec2.hpp"
#include "structure/target.hpp"

namespace gannet::structure {

class FixedTarget : public Target {
 public:
  const std::string& name() const final { return name_; }
  WallGeometry wall() const final { return wall_; }
  /// Sums the nodal forces, N/m. Throws std::invalid_argument unless one load per wall node.
  void set_loads(const std::vector<double>& fx, const std::vector<double>& fy) override;
  void advance(double /*dt*/) final {}  // fixed: nothing moves
  void save_state() final {}            // fixed: no state changes
  void restore_state() final {}
  /// The last total force: what report() gives.
  void write_state(serial::Writer& out) const final;
  void read_state(serial::Reader& in) final;
  /// {"fx", "fy"}: the total fluid force, N/m.
  std::vector<Reported> report() const final { return {{"fx", force_.x}, {"fy", force_.y}}; }
  /// The total force of the last loads, N/m.
  Vec2 force() const { return force_; }

 protected:
  explicit FixedTarget(std::string name) : name_(std::move(name)) {}
  WallGeometry wall_;  ///< set once by the derived constructor; velocities zero

 private:
  std::string name_;
  Vec2 force_{0.0, 0.0};  ///< N/m
};

}  // namespace gannet::structure
