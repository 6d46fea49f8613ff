// The case format's "rigid_body": a movable rigid target on Box2D, hinged with a torsional
// spring, on springs, or free (structure/rigid_body.hpp).

#include <fmt/format.h>

#include <initializer_list>
#include <tuple>

#include "cases/target_registry.hpp"
#include "structure/rigid_body.hpp"

namespace gannet::cases {
namespace {

using structure::RigidBodyDef;

/// The keys of the case file that the shape and the mount rule out are errors, not ignored.
RigidBodyDef read_rigid_body(const Scope& s, const TargetContext& context) {
  RigidBodyDef t;
  t.name = s.name();
  t.node_spacing = read_node_spacing(s, context);
  t.gravity = read_gravity(s, context);
  t.monitors = read_monitors(s);
  t.mount = s.choice("mount", std::nullopt, {"hinged", "springs", "free"});
  t.shape = s.choice("shape", t.shape, {"rectangle", "polygon"});
  auto not_for = [&](std::initializer_list<std::string_view> keys, const std::string& what,
                     const std::string& fix) {
    for (std::string_view key : keys)
      if (s.has(key)) s.fail_at(key, fmt::format("is not used by {}", what), fix);
  };
  if (t.shape == "rectangle") {
    not_for({"outline"}, "a rigid_body of shape \"rectangle\" (it takes center, size and angle)",
            "Remove it, or set shape = \"polygon\"");
    t.center = s.vec2("center", std::nullopt, "m", "[0.0, -0.005]");
    t.size = s.vec2("size", std::nullopt, "m", "[0.3, 0.01]");
    t.angle = s.number("angle", t.angle, kAnyNumber, "rad", "0.0");
  } else {
    not_for({"center", "size", "angle"}, "a rigid_body of shape \"polygon\" (it takes outline)",
            "Remove it, or set shape = \"rectangle\"");
    t.outline = s.points("outline", 1, "m", "[[0.0, 0.0], [0.3, 0.0], [0.3, -0.01]]");
  }
  if (s.has("density") && s.has("mass"))
    s.fail_at("mass", "and density are both given; the mass is density times area",
              "Give one of them: remove mass or density");
  if (s.has("mass"))
    t.mass = s.number("mass", std::nullopt, kPositive, "kg/m", "8.1");
  else
    t.density = s.number("density", std::nullopt, kPositive, "kg/m^3", "2700.0");
  if (s.has("inertia"))
    t.inertia = s.number("inertia", std::nullopt, kPositive, "kg m^2/m", "0.06");
  t.initial_rotation = s.number("initial_rotation", t.initial_rotation, kAnyNumber, "rad", "0.0");
  t.initial_angular_velocity =
      s.number("initial_angular_velocity", t.initial_angular_velocity, kAnyNumber, "rad/s", "0.0");
  const std::string mount = fmt::format("a rigid_body of mount \"{}\"", t.mount);
  if (t.mount == "hinged") {
    not_for({"kx", "ky", "cx", "cy", "lock_x", "lock_y", "lock_rotation", "initial_displacement",
             "initial_velocity"},
            mount +
                " (it takes hinge, rotational_stiffness, rotational_damping, initial_rotation and "
                "initial_angular_velocity)",
            "Remove it, or set mount = \"springs\"");
    t.hinge = s.vec2("hinge", std::nullopt, "m", "[0.0, 0.0]");
  } else {
    not_for({"hinge"}, mount + " (only a hinged body has a hinge)",
            "Remove it, or set mount = \"hinged\"");
    if (t.mount == "free")
      not_for({"rotational_stiffness", "rotational_damping", "kx", "ky", "cx", "cy", "lock_x",
               "lock_y", "lock_rotation"},
              mount + " (no spring holds it)", "Remove it, or set mount = \"springs\"");
    t.initial_displacement =
        s.vec2("initial_displacement", t.initial_displacement, "m", "[0.0, 0.0]");
    t.initial_velocity = s.vec2("initial_velocity", t.initial_velocity, "m/s", "[0.0, 0.0]");
  }
  if (t.mount == "springs") {
    t.kx = s.number("kx", t.kx, kNonNegative, "N/m per m", "1.0e5");
    t.ky = s.number("ky", t.ky, kNonNegative, "N/m per m", "1.0e5");
    t.cx = s.number("cx", t.cx, kNonNegative, "N s/m per m", "100.0");
    t.cy = s.number("cy", t.cy, kNonNegative, "N s/m per m", "100.0");
    t.lock_x = s.boolean("lock_x", t.lock_x);
    t.lock_y = s.boolean("lock_y", t.lock_y);
    if (s.has("lock_rotation")) t.lock_rotation = s.boolean("lock_rotation", true);
    for (auto [lock, k, c] : {std::tuple{t.lock_x, "kx", "cx"}, std::tuple{t.lock_y, "ky", "cy"}})
      for (std::string_view key : {k, c})
        if (lock && s.has(key))
          s.fail_at(key,
                    fmt::format("does not apply: the motion is locked ({} = true)",
                                key[1] == 'x' ? "lock_x" : "lock_y"),
                    "Remove it, or unlock that motion");
    if (t.lock_rotation.value_or(true))
      for (std::string_view key : {"rotational_stiffness", "rotational_damping"})
        if (s.has(key))
          s.fail_at(key, "does not apply: the rotation is locked (lock_rotation defaults to true)",
                    "Remove it, or set lock_rotation = false");
  }
  if (t.mount != "free") {
    t.rotational_stiffness = s.number("rotational_stiffness", t.rotational_stiffness, kNonNegative,
                                      "N m/rad per m", "1.0e4");
    t.rotational_damping = s.number("rotational_damping", t.rotational_damping, kNonNegative,
                                    "N m s/rad per m", "1.0");
  }
  return t;
}

void write_rigid_body(const RigidBodyDef& t, TomlWriter& w) {
  w.line("mount", toml_quoted(t.mount));
  w.line("shape", toml_quoted(t.shape));
  if (t.shape == "rectangle") {
    w.line("center", toml_vec(t.center), "m");
    w.line("size", toml_vec(t.size), "m, length and thickness");
    w.line("angle", toml_number(t.angle), "rad");
  } else {
    w.line("outline", toml_points(t.outline), "m");
  }
  if (t.mass)
    w.line("mass", toml_number(*t.mass), "kg/m");
  else
    w.line("density", toml_number(t.density), "kg/m^3");
  if (t.inertia) w.line("inertia", toml_number(*t.inertia), "kg m^2/m, about the centre of mass");
  if (t.mount == "hinged") w.line("hinge", toml_vec(t.hinge.value_or(Vec2{})), "m");
  if (t.mount == "hinged" || (t.mount == "springs" && !t.lock_rotation.value_or(true))) {
    w.line("rotational_stiffness", toml_number(t.rotational_stiffness), "N m/rad per m");
    w.line("rotational_damping", toml_number(t.rotational_damping), "N m s/rad per m");
  }
  if (t.mount == "springs") {
    if (!t.lock_x) w.line("kx", toml_number(t.kx), "N/m per m");
    if (!t.lock_y) w.line("ky", toml_number(t.ky), "N/m per m");
    if (!t.lock_x) w.line("cx", toml_number(t.cx), "N s/m per m");
    if (!t.lock_y) w.line("cy", toml_number(t.cy), "N s/m per m");
    w.line("lock_x", toml_bool(t.lock_x));
    w.line("lock_y", toml_bool(t.lock_y));
    if (t.lock_rotation) w.line("lock_rotation", toml_bool(*t.lock_rotation));
  }
  w.line("initial_rotation", toml_number(t.initial_rotation), "rad");
  w.line("initial_angular_velocity", toml_number(t.initial_angular_velocity), "rad/s");
  if (t.mount != "hinged") {
    w.line("initial_displacement", toml_vec(t.initial_displacement), "m");
    w.line("initial_velocity", toml_vec(t.initial_velocity), "m/s");
  }
  w.line("gravity", toml_vec(t.gravity), "m/s^2");
  w.line("node_spacing", toml_number(t.node_spacing), "m");
  write_monitors(t.monitors, w);
}

}  // namespace

void register_rigid_body() {
  // The keys, in the order the messages list them.
  // clang-format off
  std::vector<std::string> keys{
      "mount", "shape", "center", "size", "angle", "outline", "density", "mass", "inertia", "hinge",
      "rotational_stiffness", "rotational_damping", "kx", "ky", "cx", "cy", "lock_x", "lock_y",
      "lock_rotation", "gravity", "node_spacing", "initial_rotation", "initial_displacement",
      "initial_velocity", "initial_angular_velocity", "monitor"};
  // clang-format on
  auto t = target_type<structure::RigidBody, RigidBodyDef>("rigid_body", std::move(keys), true);
  t.read = read_rigid_body;
  t.write = write_rigid_body;
  t.monitors = [](const RigidBodyDef& d) { return d.monitors; };
  register_target(std::move(t));
}

}  // namespace gannet::cases
