#pragma once
// Box2D tunes its tolerances for objects of metres (linear slop 5 mm) and is single precision.
// gannet's walls are millimetres, so the Box2D world is in centimetres: 1 Box2D unit = 1 cm.
// gannet's own geometry stays in double, in metres; convert only at this boundary.
// Private to structure/: never include it from a public header.

#include <box2d/box2d.h>

#include "common/vec2.hpp"

namespace gannet::structure {

inline constexpr double kBox2DUnitsPerMetre = 100.0;

inline b2Vec2 to_box2d(Vec2 p) {
  return {static_cast<float>(p.x * kBox2DUnitsPerMetre), static_cast<float>(p.y * kBox2DUnitsPerMetre)};
}
inline Vec2 from_box2d(b2Vec2 p) {
  return {static_cast<double>(p.x) / kBox2DUnitsPerMetre, static_cast<double>(p.y) / kBox2DUnitsPerMetre};
}

}  // namespace gannet::structure
