// RigidBody (rigid_body.hpp): its geometry, mass and Box2D world set up from the definition,
// its wall and loads, its time step in Box2D substeps, and its saved and checkpointed state.
// The definition's check() is in rigid_body_check.cpp.

#include "structure/rigid_body.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "common/error.hpp"
#include "common/serial.hpp"
#include "structure/box2d_units.hpp"
#include "structure/rigid_body_outline.hpp"

namespace gannet::structure {
namespace {

// Box2D solver iterations per substep. The body hangs on at most one joint to the ground, and
// one velocity iteration solves that joint's block system (revolute: 2x2 point; prismatic:
// 2x2 perpendicular + angle; wheel: 1x1) exactly, and one position iteration removes its drift
// by a full Newton step (NGS); Box2D's usual 8 and 3 leave margin and cost microseconds.
constexpr int kVelocityIterations = 8;
constexpr int kPositionIterations = 3;
// Substeps: at least 10 per advance(dt); at least 100 per shortest natural period (the
// symplectic Euler period error is (omega h)^2/24, 1.6e-4); a damper's time scale m/c at least
// 10 substeps (explicit damping: stable below 2, accurate when small); and at most a quarter
// of Box2D's b2_maxTranslation and b2_maxRotation per substep, beyond which Box2D silently
// clamps the velocity.
constexpr int kMinSubsteps = 10;
constexpr double kSubstepsPerPeriod = 100.0;
constexpr double kSubstepsPerDampingTime = 10.0;
constexpr double kMaxMotionFraction = 0.25;
constexpr int kMaxSubsteps = 100'000'000;

using rigid_outline::finite;
using rigid_outline::given_outline;
using rigid_outline::perp;
using rigid_outline::twice_signed_area;

Vec2 rotate(Vec2 r, double c, double s) {
  return {c * r.x - s * r.y, s * r.x + c * r.y};
}

}  // namespace

struct RigidBody::Box2D {
  b2World world{b2Vec2(0.0f, 0.0f)};
  b2Body* ground = nullptr;  // static, at the Box2D origin
  b2Body* body = nullptr;    // dynamic; its origin is its centre of mass
  b2Joint* joint = nullptr;  // none for a free body (or springs with nothing locked)
};

struct RigidBody::State {
  b2Vec2 position;  // Box2D units
  float angle = 0.0f;
  b2Vec2 velocity;  // Box2D units/s
  float angular_velocity = 0.0f;
  std::vector<double> fx, fy;
  Vec2 force;
  double torque = 0.0;
};

RigidBody::RigidBody(const RigidBodyDef& def) : def_(def), box2d_(std::make_unique<Box2D>()) {
  if (const auto problem = check(def)) throw_invalid("RigidBody '" + def.name + "'", *problem);
  setup_geometry();
  setup_mass();
  setup_box2d();
  fx_.assign(nodes_local_.size(), 0.0);
  fy_.assign(nodes_local_.size(), 0.0);
}

RigidBody::~RigidBody() = default;

void RigidBody::setup_geometry() {
  std::vector<Vec2> outline = given_outline(def_);
  const std::size_t n = outline.size();
  // Clockwise, so that the fluid outside is on the left of each a -> b; corner 0 stays first.
  if (twice_signed_area(outline) > 0.0) std::reverse(outline.begin() + 1, outline.end());

  // Area, centroid and polar second moment about the centroid, relative to corner 0 (exact for
  // a polygon; counter-clockwise signs, hence the minus for the clockwise order).
  double a2 = 0.0, j12 = 0.0;
  Vec2 c6{0.0, 0.0};
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 p = outline[i] - outline[0], q = outline[(i + 1) % n] - outline[0];
    const double k = -cross(p, q);
    a2 += k;
    c6 = c6 + k * (p + q);
    j12 += k * (dot(p, p) + dot(p, q) + dot(q, q));
  }
  area_ = 0.5 * a2;
  const Vec2 centroid_rel = (1.0 / (3.0 * a2)) * c6;
  rest_center_ = outline[0] + centroid_rel;
  polar_moment_ = j12 / 12.0 - area_ * dot(centroid_rel, centroid_rel);
  for (const Vec2& p : outline) outline_local_.push_back(p - rest_center_);

  // Wall nodes: each edge in equal parts of about node_spacing, its corners included.
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = outline_local_[i], b = outline_local_[(i + 1) % n];
    const long parts = std::max(1L, std::lround(norm(b - a) / def_.node_spacing));
    for (long k = 0; k < parts; ++k)
      nodes_local_.push_back(a + (static_cast<double>(k) / static_cast<double>(parts)) * (b - a));
  }
}

void RigidBody::setup_mass() {
  const RigidBodyDef& d = def_;
  mass_ = d.mass ? *d.mass : d.density * area_;
  inertia_ =
      d.inertia ? *d.inertia : mass_ / area_ * polar_moment_;  // default: the mass spread uniformly
  if (d.mount == "hinged") {
    mount_ = Mount::kHinged;
    const Vec2 arm = rest_center_ - *d.hinge;
    pivot_inertia_ = inertia_ + mass_ * dot(arm, arm);  // parallel axis
    origin_ = *d.hinge;
    lock_rotation_ = false;
  } else if (d.mount == "springs") {
    mount_ = Mount::kSprings;
    lock_rotation_ = d.lock_rotation.value_or(true);
    pivot_inertia_ = inertia_;
    origin_ = rest_center_;
  } else {
    mount_ = Mount::kFree;
    pivot_inertia_ = inertia_;
    origin_ = rest_center_;
    lock_rotation_ = false;
  }
}

void RigidBody::setup_box2d() {
  // The Box2D world's origin is the hinge or the rest centre of mass, so that its float
  // positions hold displacements (small) rather than absolute positions.
  b2World& world = box2d_->world;
  world.SetGravity(acceleration_to_box2d(def_.gravity));
  // A slow oscillation must never fall asleep (Box2D's tolerance is 1 cm/s here). Without warm
  // starting the joint impulses hold no state across substeps, so restore_state() is exact. No
  // fixtures, no contacts: nothing to sweep continuously.
  world.SetAllowSleeping(false);
  world.SetWarmStarting(false);
  world.SetContinuousPhysics(false);

  b2BodyDef ground_def;
  ground_def.type = b2_staticBody;
  box2d_->ground = world.CreateBody(&ground_def);

  const bool translate_x = mount_ != Mount::kHinged && !def_.lock_x;
  const bool translate_y = mount_ != Mount::kHinged && !def_.lock_y;
  b2BodyDef body_def;
  body_def.type = b2_dynamicBody;
  body_def.allowSleep = false;
  body_def.position = to_box2d(rest_center_ - origin_);
  // Rotation locked with no joint to lock it (springs free in x and y): Box2D's own flag. It
  // must be set here: SetFixedRotation() later would reset the mass data from the (absent)
  // fixtures.
  body_def.fixedRotation = lock_rotation_ && translate_x && translate_y;
  b2Body* body = box2d_->body = world.CreateBody(&body_def);
  // No fixture: the fluid is not in the Box2D world, and the outline (any polygon, not only a
  // convex one of <= 8 corners) lives in double here. The mass data is set explicitly, with
  // the body's origin at its centre of mass, so that Box2D's mass and inertia are the SI values
  // in Box2D units (box2d_units.hpp).
  b2MassData mass_data;
  mass_data.mass = mass_to_box2d(mass_);
  mass_data.center.SetZero();
  mass_data.I = inertia_to_box2d(inertia_);
  body->SetMassData(&mass_data);
  if (body->GetMass() != mass_data.mass ||
      (!body_def.fixedRotation && body->GetInertia() != mass_data.I))
    throw std::logic_error("RigidBody '" + def_.name + "': Box2D did not take the mass data");

  if (mount_ == Mount::kHinged) {
    b2RevoluteJointDef joint;
    joint.Initialize(box2d_->ground, body, to_box2d(*def_.hinge - origin_));
    box2d_->joint = world.CreateJoint(&joint);
  } else if (mount_ == Mount::kSprings && !translate_x && !translate_y) {
    b2RevoluteJointDef joint;  // the centre of mass held, rotation free
    joint.Initialize(box2d_->ground, body, body->GetWorldCenter());
    box2d_->joint = world.CreateJoint(&joint);
  } else if (mount_ == Mount::kSprings && translate_x != translate_y) {
    const b2Vec2 axis = translate_x ? b2Vec2(1.0f, 0.0f) : b2Vec2(0.0f, 1.0f);
    if (lock_rotation_) {
      b2PrismaticJointDef joint;  // translation along the axis only
      joint.Initialize(box2d_->ground, body, body->GetWorldCenter(), axis);
      box2d_->joint = world.CreateJoint(&joint);
    } else {
      b2WheelJointDef joint;  // translation along the axis and rotation; its own spring stays off
      joint.Initialize(box2d_->ground, body, body->GetWorldCenter(), axis);
      joint.stiffness = 0.0f;
      joint.damping = 0.0f;
      box2d_->joint = world.CreateJoint(&joint);
    }
  }

  // The initial state: rotated about the hinge (hinged) or the centre of mass.
  const double c = std::cos(def_.initial_rotation), s = std::sin(def_.initial_rotation);
  Vec2 center = rest_center_ + def_.initial_displacement, velocity = def_.initial_velocity;
  if (mount_ == Mount::kHinged) {
    const Vec2 arm = rotate(rest_center_ - *def_.hinge, c, s);
    center = *def_.hinge + arm;
    velocity = def_.initial_angular_velocity * perp(arm);
  }
  body->SetTransform(to_box2d(center - origin_), static_cast<float>(def_.initial_rotation));
  body->SetLinearVelocity(velocity_to_box2d(velocity));
  body->SetAngularVelocity(static_cast<float>(def_.initial_angular_velocity));
}

Vec2 RigidBody::center_of_mass() const {
  return origin_ + from_box2d(box2d_->body->GetPosition());
}
Vec2 RigidBody::velocity() const {
  return velocity_from_box2d(box2d_->body->GetLinearVelocity());
}
double RigidBody::rotation() const {
  return static_cast<double>(box2d_->body->GetAngle());
}
double RigidBody::angular_velocity() const {
  return static_cast<double>(box2d_->body->GetAngularVelocity());
}

Vec2 RigidBody::position_of(Vec2 p) const {
  const double a = rotation();
  return center_of_mass() + rotate(p - rest_center_, std::cos(a), std::sin(a));
}

Outline RigidBody::outline_now() const {
  const Vec2 center = center_of_mass();
  const double a = rotation(), c = std::cos(a), s = std::sin(a);
  std::vector<Vec2> out;
  out.reserve(outline_local_.size());
  for (const Vec2& r : outline_local_) out.push_back(center + rotate(r, c, s));
  return Outline(std::move(out), true);
}

WallGeometry RigidBody::wall() const {
  const Vec2 center = center_of_mass(), v = velocity();
  const double a = rotation(), c = std::cos(a), s = std::sin(a), w = angular_velocity();
  WallGeometry g;
  const std::size_t n = nodes_local_.size();
  g.x.resize(n), g.y.resize(n), g.vx.resize(n), g.vy.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 r = rotate(nodes_local_[i], c, s);
    const Vec2 node_velocity = v + w * perp(r);
    g.x[i] = center.x + r.x, g.y[i] = center.y + r.y;
    g.vx[i] = node_velocity.x, g.vy[i] = node_velocity.y;
  }
  g.closed = true;
  return g;
}

void RigidBody::set_loads(const std::vector<double>& fx, const std::vector<double>& fy) {
  if (fx.size() != nodes_local_.size() || fy.size() != nodes_local_.size())
    throw std::invalid_argument(def_.name + ": set_loads needs one load per wall node (" +
                                std::to_string(nodes_local_.size()) + "), not " +
                                std::to_string(fx.size()) + " and " + std::to_string(fy.size()));
  fx_ = fx, fy_ = fy;
  const double a = rotation(), c = std::cos(a), s = std::sin(a);
  force_ = {0.0, 0.0};
  torque_ = 0.0;
  for (std::size_t i = 0; i < fx.size(); ++i) {
    const Vec2 f{fx[i], fy[i]};
    force_ = force_ + f;
    torque_ += cross(rotate(nodes_local_[i], c, s), f);
  }
}

bool RigidBody::inside(Vec2 p) const {
  return outline_now().contains(p);
}

std::size_t RigidBody::recover_penetration(const std::vector<double>& /*x0*/,
                                           const std::vector<double>& /*y0*/,
                                           std::vector<double>& x, std::vector<double>& y,
                                           double clearance) const {
  return outline_now().push_out_inside(x, y, clearance);
}

int RigidBody::substeps(double dt) const {
  const RigidBodyDef& d = def_;
  // The shortest natural period and damping time of the mount.
  double omega = 0.0, rate = 0.0;  // rad/s, 1/s
  auto mode = [&](double k, double c, double m) {
    omega = std::max(omega, std::sqrt(k / m));
    rate = std::max(rate, c / m);
  };
  const bool rotates = !lock_rotation_;
  if (mount_ == Mount::kHinged || (mount_ == Mount::kSprings && rotates))
    mode(d.rotational_stiffness, d.rotational_damping, pivot_inertia_);
  if (mount_ == Mount::kSprings && !d.lock_x) mode(d.kx, d.cx, mass_);
  if (mount_ == Mount::kSprings && !d.lock_y) mode(d.ky, d.cy, mass_);
  double n = std::ceil(dt * std::max(omega * kSubstepsPerPeriod / (2.0 * std::numbers::pi),
                                     rate * kSubstepsPerDampingTime));

  // Bounds on the speeds over the step, for Box2D's per-substep limits on the centre of mass's
  // translation and the rotation: the present speed, plus what the loads, gravity and springs
  // can add in dt, plus what the springs' stored energy can give back.
  const Vec2 v = velocity(), disp = center_of_mass() - rest_center_;
  const double w = angular_velocity(), a = rotation();
  double w_bound = 0.0, v_bound = 0.0;
  if (rotates) {
    double t = std::abs(torque_) + d.rotational_stiffness * std::abs(a) +
               d.rotational_damping * std::abs(w);
    if (mount_ == Mount::kHinged)
      t += norm(rest_center_ - *d.hinge) * (norm(force_) + mass_ * norm(d.gravity));
    w_bound = std::abs(w) + dt * t / pivot_inertia_ +
              std::sqrt(d.rotational_stiffness / pivot_inertia_) * std::abs(a);
  }
  if (mount_ == Mount::kHinged) {
    v_bound = w_bound * norm(rest_center_ - *d.hinge);
  } else {
    const double f = norm(force_) + mass_ * norm(d.gravity) + d.kx * std::abs(disp.x) +
                     d.ky * std::abs(disp.y) + d.cx * std::abs(v.x) + d.cy * std::abs(v.y);
    v_bound = norm(v) + dt * f / mass_ + std::sqrt(std::max(d.kx, d.ky) / mass_) * norm(disp);
  }
  const double max_translation = static_cast<double>(b2_maxTranslation) / kBox2DUnitsPerMetre;  // m
  n = std::max(n, std::ceil(dt * v_bound / (kMaxMotionFraction * max_translation)));
  n = std::max(
      n, std::ceil(dt * w_bound / (kMaxMotionFraction * static_cast<double>(b2_maxRotation))));
  n = std::max(n, static_cast<double>(kMinSubsteps));
  if (!(n <= kMaxSubsteps))
    throw NumericalError(
        fmt::format("rigid body '{}': a step of {:g} s needs {:g} Box2D substeps (more than {})",
                    d.name, dt, n, kMaxSubsteps));
  return static_cast<int>(n);
}

void RigidBody::advance(double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw std::invalid_argument(def_.name + ": advance needs a finite dt > 0 s, not " +
                                fmt::format("{}", dt));
  if (!finite(force_) || !std::isfinite(torque_))
    throw NumericalError(
        fmt::format("rigid body '{}': non-finite fluid load ({}, {}) N/m, {} N m/m", def_.name,
                    force_.x, force_.y, torque_));
  const RigidBodyDef& d = def_;
  const int n = substeps(dt);
  const float h = static_cast<float>(dt / n);
  b2Body* body = box2d_->body;
  for (int i = 0; i < n; ++i) {
    // Springs and dampers from the present state; the fluid's load held over the step.
    Vec2 force = force_;
    double torque = torque_;
    if (!lock_rotation_)
      torque -= d.rotational_stiffness * rotation() + d.rotational_damping * angular_velocity();
    if (mount_ == Mount::kSprings) {
      const Vec2 disp = center_of_mass() - rest_center_, v = velocity();
      if (!d.lock_x) force.x -= d.kx * disp.x + d.cx * v.x;
      if (!d.lock_y) force.y -= d.ky * disp.y + d.cy * v.y;
    }
    body->ApplyForceToCenter(force_to_box2d(force), true);
    body->ApplyTorque(torque_to_box2d(torque), true);
    box2d_->world.Step(h, kVelocityIterations, kPositionIterations);
    // Box2D clamps a velocity that would move more than b2_maxTranslation or b2_maxRotation in
    // a substep; substeps() keeps well below, so reaching it means the speed bound failed.
    const b2Vec2 vb = body->GetLinearVelocity();
    const float wb = body->GetAngularVelocity();
    if (!(h * vb.Length() < 0.99f * b2_maxTranslation) ||
        !(std::abs(h * wb) < 0.99f * b2_maxRotation))
      throw NumericalError(
          fmt::format("rigid body '{}': moved too far in a Box2D substep of {:g} s (v = {:g} m/s, "
                      "omega = {:g} rad/s)",
                      d.name, static_cast<double>(h), norm(velocity()), angular_velocity()));
  }
  if (!finite(center_of_mass()) || !std::isfinite(rotation()))
    throw NumericalError(
        fmt::format("rigid body '{}': non-finite position after a step of {:g} s", d.name, dt));
}

void RigidBody::save_state() {
  const b2Body* body = box2d_->body;
  if (!saved_) saved_ = std::make_unique<State>();
  saved_->position = body->GetPosition();
  saved_->angle = body->GetAngle();
  saved_->velocity = body->GetLinearVelocity();
  saved_->angular_velocity = body->GetAngularVelocity();
  saved_->fx = fx_, saved_->fy = fy_;
  saved_->force = force_, saved_->torque = torque_;
}

void RigidBody::restore_state() {
  if (!saved_) throw std::logic_error(def_.name + ": restore_state before any save_state");
  b2Body* body = box2d_->body;
  body->SetTransform(saved_->position, saved_->angle);
  body->SetLinearVelocity(saved_->velocity);
  body->SetAngularVelocity(saved_->angular_velocity);
  fx_ = saved_->fx, fy_ = saved_->fy;
  force_ = saved_->force, torque_ = saved_->torque;
}

void RigidBody::write_state(serial::Writer& out) const {
  const b2Body* body = box2d_->body;
  const b2Vec2 position = body->GetPosition(), velocity = body->GetLinearVelocity();
  out("x", position.x), out("y", position.y), out("angle", body->GetAngle());
  out("vx", velocity.x), out("vy", velocity.y), out("angular_velocity", body->GetAngularVelocity());
  out("fx", fx_), out("fy", fy_);
  out("force_x", force_.x), out("force_y", force_.y), out("torque", torque_);
}

void RigidBody::read_state(serial::Reader& in) {
  b2Vec2 position, velocity;
  float angle = 0.0f, angular_velocity = 0.0f;
  in("x", position.x), in("y", position.y), in("angle", angle);
  in("vx", velocity.x), in("vy", velocity.y), in("angular_velocity", angular_velocity);
  in("fx", fx_), in("fy", fy_);
  in("force_x", force_.x), in("force_y", force_.y), in("torque", torque_);
  if (fx_.size() != fy_.size() || (!fx_.empty() && fx_.size() != nodes_local_.size()))
    in.fail("rigid body '" + def_.name + "': the loads do not match its wall nodes");
  b2Body* body = box2d_->body;
  body->SetTransform(position, angle);
  body->SetLinearVelocity(velocity);
  body->SetAngularVelocity(angular_velocity);
}

double RigidBody::kinetic_energy() const {
  const Vec2 v = velocity();
  const double w = angular_velocity();
  return 0.5 * mass_ * dot(v, v) + 0.5 * inertia_ * w * w;
}

std::vector<Reported> RigidBody::report() const {
  std::vector<Reported> r{{"fx", force_.x}, {"fy", force_.y}, {"angle", rotation()}};
  for (const MonitorDef& m : def_.monitors) {
    const Vec2 u = position_of(m.at) - m.at;
    r.push_back({m.name + ".ux", u.x});
    r.push_back({m.name + ".uy", u.y});
  }
  r.push_back({"kinetic_energy", kinetic_energy()});
  return r;
}

}  // namespace gannet::structure
