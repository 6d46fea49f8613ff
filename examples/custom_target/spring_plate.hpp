#pragma once
// A rigid rectangular plate on a vertical spring: m u'' + k u = F, by the implicit midpoint rule.
// Its frequency in vacuum is sqrt(k/m) / (2 pi). SI units.

#include <optional>
#include <string>
#include <vector>

#include "common/vec2.hpp"
#include "structure/outline.hpp"
#include "structure/target.hpp"

namespace spring {

struct SpringPlateDef {
  std::string name = "spring";
  gannet::Vec2 start{-0.4, 0.0};  ///< the left end of the top face, m
  gannet::Vec2 end{0.4, 0.0};     ///< its right end (level with start), m
  double thickness = 0.02;        ///< m (> 0)
  double mass = 124.8;            ///< per metre of depth, kg/m (> 0)
  double stiffness = 1.2317e9;    ///< of the spring, per metre of depth, N/m^2 (> 0)
  double node_spacing = 0.0;      ///< wall-node spacing, m (> 0)
};

/// The first problem of a definition (a top face that is not level, a value <= 0), or nullopt.
std::optional<gannet::structure::DefProblem> check(const SpringPlateDef& def);

class SpringPlate final : public gannet::structure::Target {
 public:
  explicit SpringPlate(const SpringPlateDef& def);

  const std::string& name() const override { return def_.name; }
  gannet::structure::WallGeometry wall() const override;
  void set_loads(const std::vector<double>& fx, const std::vector<double>& fy) override;
  std::size_t recover_penetration(const std::vector<double>& x0, const std::vector<double>& y0,
                                  std::vector<double>& x, std::vector<double>& y,
                                  double clearance) const override;
  void advance(double dt) override;
  void save_state() override { saved_u_ = u_, saved_v_ = v_; }
  void restore_state() override { u_ = saved_u_, v_ = saved_v_; }
  void write_state(gannet::serial::Writer& out) const override;
  void read_state(gannet::serial::Reader& in) override;
  std::vector<gannet::structure::Reported> report() const override;

 private:
  SpringPlateDef def_;
  std::vector<gannet::Vec2> rest_;        ///< wall nodes at rest, clockwise from the top-left, m
  double u_ = 0.0, v_ = 0.0;              ///< displacement (m) and velocity (m/s), upwards
  double fx_ = 0.0, fy_ = 0.0;            ///< the fluid's last force, N/m
  double saved_u_ = 0.0, saved_v_ = 0.0;  ///< the state at t^n
};

/// Registers "spring_plate" with the case format.
void register_spring_plate();

}  // namespace spring
