#pragma once
// A fixed closed outline, a B-spline nose plus straight segments, on a Box2D static chain
// (DESIGN.md targets table; REFERENCE.md "Pseudo leading edge").

#include <memory>
#include <string>
#include <vector>

#include "common/vec2.hpp"
#include "structure/bspline.hpp"
#include "structure/fixed_target.hpp"

namespace gannet::structure {

struct RigidLeadingEdgeDef {
  std::string name = "leading_edge";
  std::vector<Vec2> nose_control_points;  ///< the nose's B-spline control points, m; it runs first -> last
  int degree = 2;                         ///< the nose's B-spline degree (>= 1)
  std::vector<Vec2> straight_points;      ///< corners after the nose's last point, m; the outline closes to its first
  double node_spacing = 0.0;              ///< target wall-node spacing along the arc, m (> 2 b2_linearSlop in Box2D units)
};

class RigidLeadingEdge final : public FixedTarget {
 public:
  /// @pre a valid B-spline nose with a horizontal tangent, node_spacing large enough for Box2D (else std::invalid_argument).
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
  /// Distance from p (m) to the wall polyline, m; candidates from a b2DynamicTree, distances in double.
  double distance(Vec2 p) const;
  /// Whether p (m) lies inside the closed wall polyline (ray crossing, in double).
  bool inside(Vec2 p) const;
  /// p (m) moved to the outside of the wall, at clearance (m, >= 0) from the nearest segment along its outward normal.
  Vec2 push_out(Vec2 p, double clearance) const;
  /// A point that ends the step inside the outline (or was there; the x0 are unused: a closed
  /// outline has an inside) goes out by push_out().
  std::size_t recover_penetration(const std::vector<double>& x0, const std::vector<double>& y0,
                                  std::vector<double>& x, std::vector<double>& y,
                                  double clearance) const override;

 private:
  struct Nearest {
    std::size_t segment;  // wall segment i: node i -> node i+1 (mod n)
    double distance;      // m
    Vec2 point;           // nearest point on it, m
  };
  Nearest nearest(Vec2 p) const;
  Vec2 outward_normal(std::size_t segment) const;

  struct Box2D;
  RigidLeadingEdgeDef def_;
  BSpline nose_;
  double u_apex_ = 0.5;
  Vec2 apex_;
  double moment_ = 0.0;   ///< about the apex, N m/m
  std::unique_ptr<Box2D> box2d_;
};

}  // namespace gannet::structure
