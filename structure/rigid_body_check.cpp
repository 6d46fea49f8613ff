// check() of a rigid body's definition (rigid_body.hpp): its shape and outline, spacing,
// monitors, mass, springs, gravity and initial state, and the fields its mount uses, each
// problem naming the field to change.

#include "structure/rigid_body.hpp"

#include <fmt/format.h>

#include <cmath>
#include <string>
#include <tuple>
#include <utility>

#include "structure/rigid_body_outline.hpp"

namespace gannet::structure {
namespace {

using rigid_outline::finite;
using rigid_outline::given_outline;
using rigid_outline::twice_signed_area;

bool is_zero(Vec2 v) {
  return v.x == 0.0 && v.y == 0.0;
}

}  // namespace

std::optional<DefProblem> check(const RigidBodyDef& d) {
  auto bad = [](std::string field, std::string problem, std::string fix) {
    return DefProblem{std::move(field), std::move(problem), std::move(fix)};
  };
  auto not_finite = [](double v) { return !std::isfinite(v); };
  if (d.name.empty() || d.name.find('.') != std::string::npos)
    return bad("name", fmt::format("must be non-empty and without dots, not '{}'", d.name),
               "Give a name such as \"flap\"");
  if (d.shape == "rectangle") {
    if (!d.outline.empty())
      return bad("outline", "is for shape \"polygon\"; a rectangle has center, size and angle",
                 "Remove it, or set shape = \"polygon\"");
    if (!finite(d.center)) return bad("center", "must be finite", "Give center as [x, y] in m");
    if (!(d.size.x > 0.0 && d.size.y > 0.0 && finite(d.size)))
      return bad("size",
                 fmt::format("must be positive (length, thickness) in m, not [{}, {}]", d.size.x,
                             d.size.y),
                 "Set size = [length, thickness], e.g. size = [0.3, 0.01]");
    if (not_finite(d.angle)) return bad("angle", "must be finite", "Give angle in rad");
  } else if (d.shape == "polygon") {
    if (!is_zero(d.center) || !is_zero(d.size) || d.angle != 0.0)
      return bad("center", "and size and angle are for shape \"rectangle\"; a polygon has outline",
                 "Remove them, or set shape = \"rectangle\"");
    if (d.outline.size() < 3)
      return bad("outline",
                 fmt::format("has {} corners; a polygon needs at least 3", d.outline.size()),
                 "Give at least 3 corners, e.g. outline = [[0.0, 0.0], [0.3, 0.0], [0.3, -0.01]]");
    for (const Vec2& p : d.outline)
      if (!finite(p))
        return bad("outline", "must have finite corners", "Give each corner as [x, y] in m");
  } else {
    return bad("shape", fmt::format("must be \"rectangle\" or \"polygon\", not \"{}\"", d.shape),
               "Set shape = \"rectangle\" or shape = \"polygon\"");
  }
  const std::vector<Vec2> corners = given_outline(d);
  const std::size_t n = corners.size();
  for (std::size_t i = 0; i < n; ++i)
    if (!(norm(corners[(i + 1) % n] - corners[i]) > 0.0))
      return bad(
          "outline",
          fmt::format("has two equal consecutive corners ({} and {})", i + 1, (i + 1) % n + 1),
          "Remove the repeated corner");
  const Outline outline(corners, true);
  if (const auto cross = outline.self_intersection())
    return bad("outline",
               fmt::format("crosses itself (edges {} and {})", cross->first, cross->second),
               "Give a simple polygon: no two edges may cross or touch");
  if (!(std::abs(twice_signed_area(corners)) > 0.0))
    return bad("outline", "encloses no area", "Give corners that enclose an area");
  if (!(d.node_spacing > 0.0) || not_finite(d.node_spacing))
    return bad("node_spacing", fmt::format("must be a finite number > 0 m, not {}", d.node_spacing),
               "Set node_spacing in m, e.g. node_spacing = 1.0e-3");
  double perimeter = 0.0;
  for (std::size_t i = 0; i < n; ++i) perimeter += norm(corners[(i + 1) % n] - corners[i]);
  if (perimeter / d.node_spacing > kMaxWallNodes)
    return bad("node_spacing",
               fmt::format("{} m gives more than {:g} wall nodes on a perimeter of {} m",
                           d.node_spacing, kMaxWallNodes, perimeter),
               "Increase node_spacing (it defaults to the fluid spacing h)");
  if (auto problem = check_monitors(d.monitors)) return problem;

  if (d.mass) {
    if (!(*d.mass > 0.0) || not_finite(*d.mass))
      return bad("mass", fmt::format("must be > 0 kg/m, not {}", *d.mass),
                 "Set mass in kg/m, e.g. mass = 8.1");
    if (d.density != 0.0)
      return bad("mass", "and density are both given; the mass is density times area",
                 "Give one of them: remove mass or density");
  } else if (!(d.density > 0.0) || not_finite(d.density)) {
    return bad("density", fmt::format("must be > 0 kg/m^3 (or give mass), not {}", d.density),
               "Set density in kg/m^3, e.g. density = 2700.0");
  }
  if (d.inertia && (!(*d.inertia > 0.0) || not_finite(*d.inertia)))
    return bad("inertia", fmt::format("must be > 0 kg m^2/m, not {}", *d.inertia),
               "Set inertia in kg m^2/m");
  for (const auto& [field, v] :
       {std::pair{"rotational_stiffness", d.rotational_stiffness},
        std::pair{"rotational_damping", d.rotational_damping}, std::pair{"kx", d.kx},
        std::pair{"ky", d.ky}, std::pair{"cx", d.cx}, std::pair{"cy", d.cy}})
    if (!(v >= 0.0) || not_finite(v))
      return bad(field, fmt::format("must be a finite number >= 0, not {}", v),
                 "Give a stiffness or damping >= 0");
  if (!finite(d.gravity))
    return bad("gravity", "must be finite", "Give gravity as [gx, gy] in m/s^2");
  if (not_finite(d.initial_rotation))
    return bad("initial_rotation", "must be finite", "Give it in rad");
  if (not_finite(d.initial_angular_velocity))
    return bad("initial_angular_velocity", "must be finite", "Give it in rad/s");
  if (!finite(d.initial_displacement))
    return bad("initial_displacement", "must be finite", "Give it as [x, y] in m");
  if (!finite(d.initial_velocity))
    return bad("initial_velocity", "must be finite", "Give it as [vx, vy] in m/s");

  const bool no_linear_springs = d.kx == 0.0 && d.ky == 0.0 && d.cx == 0.0 && d.cy == 0.0;
  const bool no_locks = !d.lock_x && !d.lock_y && !d.lock_rotation.has_value();
  const std::string mount = fmt::format("a rigid_body of mount \"{}\"", d.mount);
  if (d.mount == "hinged") {
    if (!d.hinge)
      return bad("hinge", "is required for mount \"hinged\"",
                 "Add hinge = [x, y], the ground pivot in m");
    if (!finite(*d.hinge)) return bad("hinge", "must be finite", "Give hinge as [x, y] in m");
    if (!no_linear_springs)
      return bad("kx", "and ky, cx, cy are not used by " + mount,
                 "Remove them, or set mount = \"springs\"");
    if (!no_locks)
      return bad("lock_x", "and lock_y, lock_rotation are not used by " + mount,
                 "Remove them, or set mount = \"springs\"");
    if (!is_zero(d.initial_displacement))
      return bad("initial_displacement", "must be zero for a hinged body", "Use initial_rotation");
    if (!is_zero(d.initial_velocity))
      return bad("initial_velocity", "must be zero for a hinged body",
                 "Use initial_angular_velocity");
  } else if (d.mount == "springs") {
    if (d.hinge)
      return bad("hinge", "is not used by " + mount + " (only a hinged body has a hinge)",
                 "Remove it, or set mount = \"hinged\"");
    const bool rotation_locked = d.lock_rotation.value_or(true);
    if (d.lock_x && d.lock_y && rotation_locked)
      return bad(d.lock_rotation ? "lock_rotation" : "lock_y",
                 "locks the last free motion: lock_x, lock_y and lock_rotation (default true) are "
                 "all true, so "
                 "nothing could move",
                 "Unlock one of them, e.g. lock_y = false");
    for (const auto& [lock, k, c, axis] :
         {std::tuple{d.lock_x, d.kx, d.cx, 'x'}, std::tuple{d.lock_y, d.ky, d.cy, 'y'}}) {
      if (lock && (k != 0.0 || c != 0.0))
        return bad(
            fmt::format("k{}", axis),
            fmt::format("and c{} do not apply: the motion is locked (lock_{} = true)", axis, axis),
            "Remove them, or unlock that motion");
      const double u0 = axis == 'x' ? d.initial_displacement.x : d.initial_displacement.y;
      const double v0 = axis == 'x' ? d.initial_velocity.x : d.initial_velocity.y;
      if (lock && (u0 != 0.0 || v0 != 0.0))
        return bad("initial_displacement",
                   fmt::format("and initial_velocity must have no {} part when lock_{} is true",
                               axis, axis),
                   "Remove it, or unlock that motion");
    }
    if (rotation_locked && (d.rotational_stiffness != 0.0 || d.rotational_damping != 0.0))
      return bad("rotational_stiffness",
                 "and rotational_damping do not apply: the rotation is locked (lock_rotation "
                 "defaults to true)",
                 "Remove them, or set lock_rotation = false");
    if (rotation_locked && (d.initial_rotation != 0.0 || d.initial_angular_velocity != 0.0))
      return bad("initial_rotation",
                 "and initial_angular_velocity must be zero when the rotation is locked",
                 "Remove them, or set lock_rotation = false");
  } else if (d.mount == "free") {
    if (d.hinge)
      return bad("hinge", "is not used by " + mount + " (only a hinged body has a hinge)",
                 "Remove it, or set mount = \"hinged\"");
    for (const auto& [field, v] :
         {std::pair{"rotational_stiffness", d.rotational_stiffness},
          std::pair{"rotational_damping", d.rotational_damping}, std::pair{"kx", d.kx},
          std::pair{"ky", d.ky}, std::pair{"cx", d.cx}, std::pair{"cy", d.cy}})
      if (v != 0.0)
        return bad(field, "is not used by " + mount + " (no spring holds it)",
                   "Remove it, or set mount = \"springs\"");
    if (!no_locks)
      return bad("lock_x", "and lock_y, lock_rotation are not used by " + mount,
                 "Remove them, or set mount = \"springs\"");
  } else {
    return bad("mount",
               fmt::format("must be \"hinged\", \"springs\" or \"free\", not \"{}\"", d.mount),
               "Set mount = \"hinged\", \"springs\" or \"free\"");
  }
  return std::nullopt;
}

}  // namespace gannet::structure
