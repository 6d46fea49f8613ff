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
  return {static_cast<float>(p.x * kBox2DUnitsPerMetre),
          static_cast<float>(p.y * kBox2DUnitsPerMetre)};
}
inline Vec2 from_box2d(b2Vec2 p) {
  return {static_cast<double>(p.x) / kBox2DUnitsPerMetre,
          static_cast<double>(p.y) / kBox2DUnitsPerMetre};
}

// Dynamics. The Box2D world keeps the second and the kilogram, and a Box2D body is a slice of
// gannet's 2D body 1 m deep: its mass in kg is gannet's kg/m, its force gannet's N/m. So, with
// L = kBox2DUnitsPerMetre (units/m) and M = kBox2DMassUnitsPerKilogram (= 1):
//   length, m -> x L;  velocity, m/s -> x L;  acceleration, m/s^2 -> x L
//   angle, rad, and angular velocity, rad/s: unchanged (the time unit is the second)
//   mass, kg/m -> x M;  inertia, kg m^2/m -> x M L^2
//   force, N/m -> x M L;  torque, N m/m -> x M L^2
// so that F = m a and T = I alpha hold in both systems. Stiffnesses follow: linear N/m per m
// (force/length) -> x M, torsional N m/rad per m -> x M L^2.

inline constexpr double kBox2DMassUnitsPerKilogram = 1.0;

/// A mass per metre of depth, kg/m, in Box2D mass units.
inline float mass_to_box2d(double kg_per_m) {
  return static_cast<float>(kg_per_m * kBox2DMassUnitsPerKilogram);
}
/// A moment of inertia per metre of depth, kg m^2/m, in Box2D units (M L^2).
inline float inertia_to_box2d(double kg_m2_per_m) {
  const double s = kBox2DMassUnitsPerKilogram * kBox2DUnitsPerMetre * kBox2DUnitsPerMetre;
  return static_cast<float>(kg_m2_per_m * s);
}
/// A force per metre of depth, N/m, in Box2D units (M L / s^2).
inline b2Vec2 force_to_box2d(Vec2 n_per_m) {
  const double s = kBox2DMassUnitsPerKilogram * kBox2DUnitsPerMetre;
  return {static_cast<float>(n_per_m.x * s), static_cast<float>(n_per_m.y * s)};
}
/// A torque per metre of depth, N m/m, in Box2D units (M L^2 / s^2).
inline float torque_to_box2d(double n_m_per_m) {
  const double s = kBox2DMassUnitsPerKilogram * kBox2DUnitsPerMetre * kBox2DUnitsPerMetre;
  return static_cast<float>(n_m_per_m * s);
}
/// A velocity, m/s, in Box2D units per second.
inline b2Vec2 velocity_to_box2d(Vec2 m_per_s) {
  return to_box2d(m_per_s);
}
/// A Box2D velocity, units/s, in m/s.
inline Vec2 velocity_from_box2d(b2Vec2 v) {
  return from_box2d(v);
}
/// An acceleration, m/s^2, in Box2D units per second squared.
inline b2Vec2 acceleration_to_box2d(Vec2 m_per_s2) {
  return to_box2d(m_per_s2);
}

}  // namespace gannet::structure
