#pragma once
// A target's wall as geometry: a polyline of points, open (a plate) or closed (the outline of a
// solid, its points clockwise so that the fluid outside is on the left of each segment). Every
// target and the case reader ask it the same questions: is a point inside, which point of the
// wall is nearest, and where does a point that got inside go back out.

#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

#include "common/vec2.hpp"

namespace gannet::structure {

class Outline {
 public:
  /// The nearest point of the outline to a query point.
  struct Nearest {
    std::size_t segment = 0;  ///< segment i runs from point i to point i + 1 (mod the count)
    double distance = 0.0;    ///< m
    Vec2 point;               ///< m
  };

  Outline() = default;
  /// @pre at least 2 points (3 when closed), m.
  Outline(std::vector<Vec2> points, bool closed);
  /// The polyline of x[i], y[i], m.
  Outline(const std::vector<double>& x, const std::vector<double>& y, bool closed);

  const std::vector<Vec2>& points() const { return points_; }
  bool closed() const { return closed_; }
  /// The number of segments: points - 1, or points when closed.
  std::size_t segments() const { return closed_ ? points_.size() : points_.size() - 1; }
  /// The first and second end of segment i, m.
  Vec2 a(std::size_t i) const { return points_[i]; }
  Vec2 b(std::size_t i) const { return points_[(i + 1) % points_.size()]; }
  /// The unit normal on the left of segment i, a -> b: outward for a clockwise closed outline.
  Vec2 normal(std::size_t i) const;
  /// The bounding box of the points, m.
  Box bounds() const;
  /// The signed area of a closed outline, m^2: negative when clockwise.
  double signed_area() const;
  /// Two segments that touch although they are not neighbours, the first such pair in (i, j)
  /// order, or nullopt (a simple polyline).
  std::optional<std::pair<std::size_t, std::size_t>> self_intersection() const;
  /// Whether this outline and `other` share a point: two segments touch, or one lies inside the
  /// other (a closed one).
  bool meets(const Outline& other) const;

  /// Whether p (m) lies inside a closed outline (ray crossing, half-open in y, so that a ray
  /// through a corner counts it once); always false for an open one.
  bool contains(Vec2 p) const;
  /// The nearest point of the outline to p (m); of equally near segments, the first.
  Nearest nearest(Vec2 p) const;
  /// The distance from p (m) to the outline, m.
  double distance(Vec2 p) const { return nearest(p).distance; }
  /// A point inside a closed outline, or outside but nearer than `clearance` (m, >= 0), moved to
  /// `clearance` off its nearest segment along that segment's normal; a point inside that is as
  /// near to the two segments of a corner goes out along the corner's bisector, `clearance` from
  /// the corner. Any other point is returned as it is.
  Vec2 push_out(Vec2 p, double clearance) const;
  /// Penetration recovery: every point (x[i], y[i]) (m) inside the closed outline goes out by
  /// push_out(); the others stay as they are. Returns how many moved.
  std::size_t push_out_inside(std::vector<double>& x, std::vector<double>& y,
                              double clearance) const;

 private:
  std::vector<Vec2> points_;
  bool closed_ = false;
};

}  // namespace gannet::structure
