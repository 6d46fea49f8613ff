#pragma once
// The plane geometry that a rigid body's check (rigid_body_check.cpp) and the body itself
// (rigid_body.cpp) share: omega x r, finite vectors, a polygon's signed area, and the outline a
// definition gives at rest. Internal to gannet_structure.

#include <cmath>
#include <vector>

#include "common/vec2.hpp"
#include "structure/rigid_body.hpp"

namespace gannet::structure::rigid_outline {

/// omega x r for omega = 1 rad/s about +z.
inline Vec2 perp(Vec2 r) {
  return {-r.y, r.x};
}
inline bool finite(Vec2 v) {
  return std::isfinite(v.x) && std::isfinite(v.y);
}

/// Twice the signed area of a closed polygon, m^2 (negative when clockwise).
inline double twice_signed_area(const std::vector<Vec2>& p) {
  double a = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) a += cross(p[i] - p[0], p[(i + 1) % p.size()] - p[0]);
  return a;
}

/// The outline at rest as the definition gives it: a rectangle's corners (clockwise: along the
/// upper (+thickness) face from the start end, then back along the lower), or the polygon, m.
inline std::vector<Vec2> given_outline(const RigidBodyDef& d) {
  if (d.shape != "rectangle") return d.outline;
  const Vec2 u{std::cos(d.angle), std::sin(d.angle)}, w = perp(u);
  const Vec2 l = (0.5 * d.size.x) * u, t = (0.5 * d.size.y) * w;
  return {d.center - l + t, d.center + l + t, d.center + l - t, d.center - l - t};
}

}  // namespace gannet::structure::rigid_outline
