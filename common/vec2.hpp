#pragma once
#include <cmath>

namespace gannet {

/// A 2D vector in SI units (its meaning, m or m/s or N/m, is the declaration's).
struct Vec2 {
  double x = 0.0;
  double y = 0.0;
};

inline Vec2 operator+(Vec2 a, Vec2 b) {
  return {a.x + b.x, a.y + b.y};
}
inline Vec2 operator-(Vec2 a, Vec2 b) {
  return {a.x - b.x, a.y - b.y};
}
inline Vec2 operator*(double s, Vec2 a) {
  return {s * a.x, s * a.y};
}
inline double dot(Vec2 a, Vec2 b) {
  return a.x * b.x + a.y * b.y;
}
inline double cross(Vec2 a, Vec2 b) {
  return a.x * b.y - a.y * b.x;
}
inline double norm(Vec2 a) {
  return std::hypot(a.x, a.y);
}

/// The point of the segment [a, b] nearest to p, in the unit of the arguments (a when a == b).
inline Vec2 nearest_on_segment(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double len2 = dot(ab, ab);
  double s = len2 > 0.0 ? dot(p - a, ab) / len2 : 0.0;
  s = s < 0.0 ? 0.0 : (s > 1.0 ? 1.0 : s);
  return a + s * ab;
}

/// Distance from point p to the segment [a, b], in the unit of the arguments.
inline double distance_to_segment(Vec2 p, Vec2 a, Vec2 b) {
  return norm(p - nearest_on_segment(p, a, b));
}

/// An axis-aligned box, m.
struct Box {
  Vec2 lo;  ///< lower-left corner, m
  Vec2 hi;  ///< upper-right corner, m
  bool contains(Vec2 p) const { return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y; }
};

}  // namespace gannet
