#pragma once
// A fixed closed outline, a B-spline nose plus straight segments, on a Box2D static chain
// (docs/design.md, the targets; docs/validation.md, the cases).

#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "common/vec2.hpp"
#include "structure/bspline.hpp"
#include "structure/fixed_target.hpp"
#include "structure/outline.hpp"

namespace gannet::structure {

struct RigidLeadingEdgeDef {
  std::string name = "leading_edge";
  std::vector<Vec2>
      nose_control_points;  ///< the nose's B-spline control points, m; it runs first -> last
  int degree = 2;           ///< the nose's B-spline degree (>= 1)
  std::vector<Vec2>
      straight_points;  ///< corners after the nose's last point, m; the outline closes to its first
  double node_spacing =
      0.0;  ///< target wall-node spacing along the arc, m (> 2 b2_linearSlop in Box2D units)
};

/// The first problem of a leading edge's definition (a nose too short for its degree, no apex,
/// a spacing under Box2D's scale, an outline that encloses no area), or nullopt.
std::optional<DefProblem> check(const RigidLeadingEdgeDef& def);

class RigidLeadingEdge final : public FixedTarget {
 public:
  /// @pre check(def) finds nothing (else std::invalid_argument).
  explicit RigidLeadingEdge(const RigidLeadingEdgeDef& def);
  ~RigidLeadingEdge() override;

  /// Its wall nodes run clockwise (the fluid, outside, on the left of each a -> b), closed.
  /// Sums the nodal forces, N/m, and their moment about the apex, N m/m.
  void set_loads(const std::vector<double>& fx, const std::vector<double>& fy) override;

  /// The nose's apex (its point with a horizontal tangent, highest if several), m; a wall node.
  Vec2 apex() const { return apex_; }
  /// The nose's parameter at the apex, in (0, 1).
  double apex_parameter() const { return u_apex_; }
  /// The nose curve, m.
  const BSpline& nose() const { return nose_; }
  /// The total moment of the last loads about the apex, N m/m (counter-clockwise positive).
  double moment() const { return moment_; }
  /// The closed wall polyline, m.
  const Outline& outline() const { return outline_; }
  /// Distance from p (m) to the wall polyline, m.
  double distance(Vec2 p) const { return outline_.distance(p); }
  /// Whether p (m) lies inside the closed wall polyline.
  bool inside(Vec2 p) const { return outline_.contains(p); }
  /// p (m) moved to the outside of the wall, clearance (m, >= 0) off it (Outline::push_out).
  Vec2 push_out(Vec2 p, double clearance) const { return outline_.push_out(p, clearance); }
  /// A point that ends the step inside the outline (the x0 are unused: a closed outline has an
  /// inside) goes out by push_out().
  std::size_t recover_penetration(const std::vector<double>& x0, const std::vector<double>& y0,
                                  std::vector<double>& x, std::vector<double>& y,
                                  double clearance) const override;

 private:
  friend std::optional<DefProblem> check(const RigidLeadingEdgeDef& def);
  struct Geometry;
  static std::variant<Geometry, DefProblem> geometry_of(const RigidLeadingEdgeDef& def);
  static Geometry checked_geometry(const RigidLeadingEdgeDef& def);
  RigidLeadingEdge(const RigidLeadingEdgeDef& def, const Geometry& geometry);

  struct Box2D;
  RigidLeadingEdgeDef def_;
  BSpline nose_;
  double u_apex_ = 0.5;
  Vec2 apex_;
  double moment_ = 0.0;  ///< about the apex, N m/m
  Outline outline_;      ///< the wall nodes, clockwise, closed
  std::unique_ptr<Box2D> box2d_;
};

}  // namespace gannet::structure
