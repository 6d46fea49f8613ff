// RigidBody: a Box2D dynamic body on a hinge, on springs, or free, against the analytic
// solutions of the rigid-body and single-degree-of-freedom oscillator equations.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "structure/rigid_body.hpp"

using gannet::Vec2;
using gannet::structure::RigidBody;
using gannet::structure::RigidBodyDef;
using gannet::structure::WallGeometry;

namespace {

constexpr double kPi = std::numbers::pi;

// An aluminium flap 100 x 5 mm (2700 kg/m^3: 1.35 kg/m), hinged at its left end.
constexpr double kLength = 0.1, kThickness = 0.005, kDensity = 2700.0;
// Mass, kg/m; inertia about the centre, m (L^2 + t^2) / 12, and about the hinge (parallel
// axis), kg m^2/m.
constexpr double kMass = kDensity * kLength * kThickness;
constexpr double kInertia = kMass * (kLength * kLength + kThickness * kThickness) / 12.0;
constexpr double kHingeInertia = kInertia + kMass * (0.5 * kLength) * (0.5 * kLength);

RigidBodyDef flap_def() {
  RigidBodyDef def;
  def.name = "flap";
  def.mount = "hinged";
  def.center = {0.5 * kLength, 0.0};
  def.size = {kLength, kThickness};
  def.density = kDensity;
  def.hinge = Vec2{0.0, 0.0};
  def.rotational_stiffness = 10.0;  // N m/rad per m
  def.node_spacing = 0.002;
  def.monitors = {{"tip", {kLength, 0.0}}};
  return def;
}

RigidBodyDef plate_on_springs_def() {
  RigidBodyDef def;
  def.name = "plate";
  def.mount = "springs";
  def.center = {0.0, 0.0};
  def.size = {kLength, kThickness};
  def.density = kDensity;
  def.lock_x = true;  // it only translates vertically
  def.ky = 1.0e4;     // N/m per m
  def.node_spacing = 0.002;
  def.monitors = {{"center", {0.0, 0.0}}};
  return def;
}

double value(const RigidBody& body, const std::string& key) {
  for (const auto& r : body.report())
    if (r.key == key) return r.value;
  ADD_FAILURE() << "no report key " << key;
  return 0.0;
}

// Samples f() after each of `steps` advances of dt; times at the sample.
struct Series {
  std::vector<double> t, s;
};
Series run(RigidBody& body, double dt, int steps, const std::function<double()>& f) {
  Series out;
  for (int i = 1; i <= steps; ++i) {
    body.advance(dt);
    out.t.push_back(i * dt);
    out.s.push_back(f());
  }
  return out;
}

// The mean period from the first to the last zero crossing (linear interpolation; two per period).
double period_from_crossings(const Series& x) {
  std::vector<double> crossings;
  for (std::size_t i = 1; i < x.s.size(); ++i)
    if ((x.s[i - 1] < 0.0) != (x.s[i] < 0.0))
      crossings.push_back(x.t[i - 1] + (x.t[i] - x.t[i - 1]) * x.s[i - 1] / (x.s[i - 1] - x.s[i]));
  if (crossings.size() < 5) {
    ADD_FAILURE() << "only " << crossings.size() << " zero crossings";
    return 0.0;
  }
  return 2.0 * (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
}

// The positive peaks, each refined by a parabola through its three samples.
std::vector<double> peaks(const Series& x) {
  std::vector<double> out;
  for (std::size_t i = 1; i + 1 < x.s.size(); ++i) {
    const double a = x.s[i - 1], b = x.s[i], c = x.s[i + 1];
    if (b > 0.0 && b >= a && b > c)
      out.push_back(b + 0.125 * (a - c) * (a - c) / (2.0 * b - a - c));
  }
  return out;
}

double signed_area(const WallGeometry& w) {
  double a = 0.0;
  for (std::size_t i = 0; i < w.x.size(); ++i) {
    const std::size_t j = (i + 1) % w.x.size();
    a += 0.5 * (w.x[i] * w.y[j] - w.x[j] * w.y[i]);
  }
  return a;
}

}  // namespace

TEST(RigidBody, MassAndInertiaOfTheRectangle) {
  const RigidBody flap(flap_def());
  EXPECT_NEAR(flap.area(), kLength * kThickness, 1e-18);
  EXPECT_NEAR(flap.mass(), kMass, 1e-12 * kMass);
  // The polygon formula is exact for the rectangle.
  EXPECT_NEAR(flap.inertia(), kInertia, 1e-12 * kInertia);
  EXPECT_NEAR(flap.center_of_mass().x, 0.5 * kLength, 1e-9);
  EXPECT_NEAR(flap.center_of_mass().y, 0.0, 1e-9);
}

// 1. Small undamped oscillation: T = 2 pi sqrt(I_hinge / k), I_hinge by the parallel-axis theorem.
TEST(RigidBody, HingedFlapPeriod) {
  RigidBodyDef def = flap_def();
  def.initial_rotation = 3.0 * kPi / 180.0;
  RigidBody flap(def);
  const double period = 2.0 * kPi * std::sqrt(kHingeInertia / def.rotational_stiffness);  // 0.133 s
  double hinge_drift = 0.0, amplitude_late = 0.0;
  const Series angle = run(flap, 1e-3, static_cast<int>(6.0 * period / 1e-3), [&] {
    hinge_drift = std::max(hinge_drift, norm(flap.position_of(*def.hinge) - *def.hinge));
    return flap.rotation();
  });
  const std::size_t last_period = angle.s.size() - static_cast<std::size_t>(period / 1e-3);
  for (std::size_t i = last_period; i < angle.s.size(); ++i)
    amplitude_late = std::max(amplitude_late, std::abs(angle.s[i]));
  EXPECT_NEAR(period_from_crossings(angle), period, 0.01 * period);
  // Undamped: the amplitude stays 3 degrees (symplectic Euler keeps the energy bounded).
  EXPECT_NEAR(amplitude_late, def.initial_rotation, 0.01 * def.initial_rotation);
  // The revolute joint holds the hinge to Box2D's float precision (positions ~5 cm: ulp ~5e-9 m).
  EXPECT_LT(hinge_drift, 1e-7);
  EXPECT_NEAR(value(flap, "angle"), flap.rotation(), 0.0);
}

// The flap hanging from its hinge under gravity, no spring: a compound pendulum,
// T = 2 pi sqrt(I_hinge / (m g d)), d the hinge-to-centre distance (3 degrees: the amplitude's
// correction, theta^2/16 = 2e-4, is far inside the 1%).
TEST(RigidBody, HingedFlapPendulumUnderGravity) {
  RigidBodyDef def = flap_def();
  def.center = {0.0, -0.5 * kLength};
  def.angle = -0.5 * kPi;  // hanging down
  def.rotational_stiffness = 0.0;
  def.gravity = {0.0, -9.81};
  def.initial_rotation = 3.0 * kPi / 180.0;
  RigidBody flap(def);
  const double period = 2.0 * kPi * std::sqrt(kHingeInertia / (kMass * 9.81 * 0.5 * kLength));
  const Series angle =
      run(flap, 1e-3, static_cast<int>(4.0 * period / 1e-3), [&] { return flap.rotation(); });
  EXPECT_NEAR(period_from_crossings(angle), period, 0.01 * period);  // 0.518 s
}

// 2. Viscous damping: successive peaks decay by the log decrement delta = 2 pi zeta / sqrt(1 -
// zeta^2), zeta = c / (2 sqrt(k I_hinge)). Tolerance 2%: the explicit damper of the symplectic
// Euler substeps changes the decay rate by about zeta omega h (2e-4 here), the parabola through
// the sampled peaks (dt = 1 ms, omega dt = 0.047) adds ~1e-4; 2% leaves margin for both while
// still telling a damper applied about the wrong inertia (a factor 2 here) or per step instead of
// per substep.
TEST(RigidBody, DampedFlapLogDecrement) {
  RigidBodyDef def = flap_def();
  const double zeta = 0.05;
  def.rotational_damping = 2.0 * zeta * std::sqrt(def.rotational_stiffness * kHingeInertia);
  def.initial_rotation = 3.0 * kPi / 180.0;
  RigidBody flap(def);
  const double period = 2.0 * kPi * std::sqrt(kHingeInertia / def.rotational_stiffness);
  const Series angle =
      run(flap, 1e-3, static_cast<int>(6.0 * period / 1e-3), [&] { return flap.rotation(); });
  const std::vector<double> p = peaks(angle);
  ASSERT_GE(p.size(), 5u);
  const double delta = std::log(p.front() / p.back()) / static_cast<double>(p.size() - 1);
  const double zeta_measured = delta / std::sqrt(4.0 * kPi * kPi + delta * delta);
  EXPECT_NEAR(zeta_measured, zeta, 0.02 * zeta);
}

// 3. Plate on vertical springs (a prismatic joint locks x and the rotation): T = 2 pi sqrt(m/k),
// and a constant load F gives the static offset F/k.
TEST(RigidBody, SpringMountedPlatePeriodAndStaticOffset) {
  {
    RigidBodyDef def = plate_on_springs_def();
    def.initial_displacement = {0.0, 0.001};
    RigidBody plate(def);
    const double period = 2.0 * kPi * std::sqrt(kMass / def.ky);  // 0.0730 s
    double off_axis = 0.0;
    const Series uy = run(plate, 5e-4, static_cast<int>(6.0 * period / 5e-4), [&] {
      off_axis =
          std::max({off_axis, std::abs(value(plate, "center.ux")), std::abs(plate.rotation())});
      return value(plate, "center.uy");
    });
    EXPECT_NEAR(period_from_crossings(uy), period, 0.01 * period);
    EXPECT_LT(off_axis, 1e-9);  // the locked x and rotation stay at rest (float Box2D)
  }
  {
    RigidBodyDef def = plate_on_springs_def();
    // Damping ratio 0.7: settled (e^-18) after 0.3 s.
    def.cy = 2.0 * 0.7 * std::sqrt(def.ky * kMass);
    RigidBody plate(def);
    const double load = -20.0;  // N/m, spread over the wall nodes
    const std::size_t n = plate.wall().x.size();
    plate.set_loads(std::vector<double>(n, 0.0),
                    std::vector<double>(n, load / static_cast<double>(n)));
    run(plate, 1e-3, 300, [] { return 0.0; });
    EXPECT_NEAR(value(plate, "fy"), load, 1e-12);
    EXPECT_NEAR(value(plate, "center.uy"), load / def.ky, 0.01 * std::abs(load / def.ky));
  }
}

// The other spring mounts: rotation about the centre of mass (x and y locked: a revolute joint
// there), translation and rotation together (a wheel joint), and x and y both free with the
// rotation locked (no joint, Box2D's fixed rotation).
TEST(RigidBody, OtherSpringMountsPeriods) {
  {
    RigidBodyDef def = plate_on_springs_def();
    def.lock_y = true, def.ky = 0.0;
    def.lock_rotation = false;
    def.rotational_stiffness = 1.0;  // N m/rad per m
    def.initial_rotation = 0.05;
    RigidBody plate(def);
    const double period = 2.0 * kPi * std::sqrt(kInertia / def.rotational_stiffness);  // 0.211 s
    const Series a =
        run(plate, 1e-3, static_cast<int>(5.0 * period / 1e-3), [&] { return plate.rotation(); });
    EXPECT_NEAR(period_from_crossings(a), period, 0.01 * period);
    EXPECT_LT(norm(plate.center_of_mass()), 1e-9);
  }
  {
    RigidBodyDef def = plate_on_springs_def();  // x locked, y and rotation free
    def.lock_rotation = false;
    def.rotational_stiffness = 1.0;
    def.initial_rotation = 0.05;
    def.initial_displacement = {0.0, 0.001};
    RigidBody plate(def);
    const double period_y = 2.0 * kPi * std::sqrt(kMass / def.ky);
    const double period_a = 2.0 * kPi * std::sqrt(kInertia / def.rotational_stiffness);
    Series a;
    const Series y = run(plate, 5e-4, static_cast<int>(5.0 * period_a / 5e-4), [&] {
      a.s.push_back(plate.rotation());
      return plate.center_of_mass().y;
    });
    a.t = y.t;
    EXPECT_NEAR(period_from_crossings(y), period_y, 0.01 * period_y);
    EXPECT_NEAR(period_from_crossings(a), period_a, 0.01 * period_a);
  }
  {
    RigidBodyDef def = plate_on_springs_def();
    def.lock_x = false;
    def.kx = 2.5e3;  // half the frequency of y
    def.initial_displacement = {0.001, 0.001};
    RigidBody plate(def);
    const double period_x = 2.0 * kPi * std::sqrt(kMass / def.kx);  // 0.146 s
    const Series x = run(plate, 5e-4, static_cast<int>(5.0 * period_x / 5e-4),
                         [&] { return value(plate, "center.ux"); });
    EXPECT_NEAR(period_from_crossings(x), period_x, 0.01 * period_x);
    EXPECT_EQ(plate.rotation(), 0.0);
  }
}

// 4. A free body: x = F t^2 / (2 m) under a constant force, theta = T t^2 / (2 I) under a couple,
// and free fall y = -g t^2 / 2.
TEST(RigidBody, FreeBodyUnderConstantLoads) {
  RigidBodyDef def = flap_def();
  def.mount = "free";
  def.hinge.reset();
  def.rotational_stiffness = 0.0;
  const double time = 0.2;  // s, 200 steps of 1 ms
  {
    RigidBody body(def);
    const Vec2 force{2.0, -1.0};  // N/m
    const std::size_t n = body.wall().x.size();
    body.set_loads(std::vector<double>(n, force.x / static_cast<double>(n)),
                   std::vector<double>(n, force.y / static_cast<double>(n)));
    EXPECT_NEAR(body.torque(), 0.0, 1e-15);  // the nodes are symmetric about the centre
    run(body, 1e-3, 200, [] { return 0.0; });
    const Vec2 moved = body.center_of_mass() - def.center;
    EXPECT_NEAR(moved.x, force.x * time * time / (2.0 * kMass),
                0.01 * std::abs(force.x * time * time / (2.0 * kMass)));
    EXPECT_NEAR(moved.y, force.y * time * time / (2.0 * kMass),
                0.01 * std::abs(force.y * time * time / (2.0 * kMass)));
    EXPECT_NEAR(std::abs(body.rotation()), 0.0, 1e-9);
  }
  {
    RigidBody body(def);
    const WallGeometry w = body.wall();
    const double f = 0.01;  // N/m per node: +x on the upper half, -x on the lower half
    std::vector<double> fx(w.x.size()), fy(w.x.size(), 0.0);
    double torque = 0.0;  // about the centre (0.05, 0), N m/m
    for (std::size_t i = 0; i < w.x.size(); ++i) {
      fx[i] = w.y[i] > 0.0 ? f : -f;
      torque += -w.y[i] * fx[i];
    }
    body.set_loads(fx, fy);
    EXPECT_NEAR(body.torque(), torque, 1e-15);
    EXPECT_NEAR(norm(body.force()), 0.0, 1e-15);
    run(body, 1e-3, 200, [] { return 0.0; });
    const double expected = torque * time * time / (2.0 * kInertia);  // rad
    EXPECT_NEAR(body.rotation(), expected, 0.01 * std::abs(expected));
    EXPECT_LT(norm(body.center_of_mass() - def.center), 1e-9);
  }
  {
    def.gravity = {0.0, -9.81};
    RigidBody body(def);
    run(body, 1e-3, 200, [] { return 0.0; });
    const double expected = -0.5 * 9.81 * time * time;
    EXPECT_NEAR(body.center_of_mass().y, expected, 0.01 * std::abs(expected));
    EXPECT_NEAR(value(body, "kinetic_energy"), 0.5 * kMass * 9.81 * 9.81 * time * time,
                0.01 * 0.5 * kMass * 9.81 * 9.81 * time * time);
  }
}

// 5. The wall: a non-convex polygon given counter-clockwise comes back clockwise from its first
// corner, every corner a node, at about node_spacing; velocities v + omega x r match the
// positions' finite differences.
TEST(RigidBody, WallNodesAndVelocities) {
  RigidBodyDef def;
  def.name = "ell";
  def.mount = "free";
  def.shape = "polygon";
  const std::vector<Vec2> ell = {{0.0, 0.0},   {0.06, 0.0},  {0.06, 0.02},
                                 {0.02, 0.02}, {0.02, 0.05}, {0.0, 0.05}};
  def.outline = ell;  // counter-clockwise, an L of area 0.06*0.02 + 0.02*0.03 = 1.8e-3 m^2
  def.density = 1000.0;
  def.node_spacing = 0.004;
  def.initial_velocity = {0.3, -0.2};
  def.initial_angular_velocity = 2.0;
  RigidBody body(def);
  EXPECT_NEAR(body.area(), 1.8e-3, 1e-15);

  const WallGeometry w0 = body.wall();
  ASSERT_TRUE(w0.closed);
  // Clockwise: the fluid outside on the left of a -> b.
  EXPECT_NEAR(signed_area(w0), -1.8e-3, 1e-15);
  EXPECT_EQ(w0.x[0], 0.0);
  EXPECT_EQ(w0.y[0], 0.0);
  for (const Vec2& corner : ell) {
    bool found = false;
    for (std::size_t i = 0; i < w0.x.size(); ++i)
      found = found || std::hypot(w0.x[i] - corner.x, w0.y[i] - corner.y) < 1e-15;
    EXPECT_TRUE(found) << corner.x << ", " << corner.y;
  }
  for (std::size_t i = 0; i < w0.x.size(); ++i) {
    const std::size_t j = (i + 1) % w0.x.size();
    const double d = std::hypot(w0.x[j] - w0.x[i], w0.y[j] - w0.y[i]);
    EXPECT_GE(d, 0.75 * def.node_spacing) << "segment " << i;
    EXPECT_LE(d, 1.25 * def.node_spacing) << "segment " << i;
  }

  // Spinning and drifting with no load, the motion is exact in Box2D. Over delta = 5 ms the
  // chord (x1 - x0)/delta equals the mean of the end velocities to 2 tan(phi/2)/phi - 1 =
  // phi^2/12 = 8e-6 relative (phi = omega delta = 0.01) of omega r ~ 0.1 m/s: 1e-6 m/s. The
  // float Box2D state adds more: the angle's ulp (6e-8 rad at 0.5 rad) moves a node 3e-9 m, and
  // the centre's (1e-8 m at 9 cm from rest) up to 1e-8 m, over delta up to ~4e-6 m/s.
  // Tolerance 1e-5 m/s, on node speeds of ~0.3 m/s.
  body.advance(0.25);  // to an angle of 0.5 rad
  const double delta = 5e-3;
  const WallGeometry a = body.wall();
  body.advance(delta);
  const WallGeometry b = body.wall();
  ASSERT_EQ(a.x.size(), w0.x.size());
  ASSERT_EQ(b.x.size(), w0.x.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < a.x.size(); ++i) {
    const double ex = (b.x[i] - a.x[i]) / delta - 0.5 * (a.vx[i] + b.vx[i]);
    const double ey = (b.y[i] - a.y[i]) / delta - 0.5 * (a.vy[i] + b.vy[i]);
    worst = std::max(worst, std::hypot(ex, ey));
  }
  EXPECT_LT(worst, 1e-5);
  // And each node's velocity is v + omega x r about the centre of mass.
  const Vec2 c = body.center_of_mass(), v = body.velocity();
  for (std::size_t i = 0; i < b.x.size(); ++i) {
    EXPECT_NEAR(b.vx[i], v.x - body.angular_velocity() * (b.y[i] - c.y), 1e-12);
    EXPECT_NEAR(b.vy[i], v.y + body.angular_velocity() * (b.x[i] - c.x), 1e-12);
  }
}

TEST(RigidBody, RecoverPenetration) {
  RigidBodyDef def = flap_def();
  def.initial_rotation = 0.5;  // the flap turned 0.5 rad about the hinge at the origin
  const RigidBody flap(def);
  // Body points by their rest coordinates (the flap along +x, 5 mm thick about y = 0).
  auto at = [&](double along, double across) { return flap.position_of({along, across}); };
  // Inside, 1 mm under the upper face at mid-length; inside, 0.5 mm from the far end; outside.
  const Vec2 p1 = at(0.05, 0.0015), p2 = at(0.0995, -0.001), p3 = at(0.05, 0.004);
  std::vector<double> x{p1.x, p2.x, p3.x}, y{p1.y, p2.y, p3.y};
  const std::vector<double> x0 = x, y0 = y;
  const double clearance = 1e-4;
  EXPECT_TRUE(flap.inside(p1));
  EXPECT_TRUE(flap.inside(p2));
  EXPECT_FALSE(flap.inside(p3));
  EXPECT_EQ(flap.recover_penetration(x0, y0, x, y, clearance), 2u);
  // Out through the nearest face, `clearance` off it; exact to rounding (1e-12 m on 0.1 m).
  const Vec2 q1 = at(0.05, 0.0025 + clearance), q2 = at(0.1 + clearance, -0.001);
  EXPECT_NEAR(x[0], q1.x, 1e-12);
  EXPECT_NEAR(y[0], q1.y, 1e-12);
  EXPECT_NEAR(x[1], q2.x, 1e-12);
  EXPECT_NEAR(y[1], q2.y, 1e-12);
  EXPECT_EQ(x[2], p3.x);
  EXPECT_EQ(y[2], p3.y);
}

// Box2D clamps a body that moves more than b2_maxTranslation (2 cm here) in a substep; a fast
// body gets more substeps instead, and moves x = v t (exact for a constant velocity; 1e-6 m
// leaves room for the float Box2D position, ulp 4e-8 m at 0.5 m).
TEST(RigidBody, FastBodyIsNotClampedByBox2D) {
  RigidBodyDef def = flap_def();
  def.mount = "free";
  def.hinge.reset();
  def.rotational_stiffness = 0.0;
  def.initial_velocity = {50.0, 0.0};  // m/s: 5 cm in 1 ms
  RigidBody body(def);
  EXPECT_GE(body.substeps(1e-3), 10);
  // 0.5 m per step: at most 5 mm (a quarter of the limit) per substep.
  EXPECT_GE(body.substeps(1e-2), 100);
  body.advance(1e-2);
  EXPECT_NEAR(body.center_of_mass().x - def.center.x, 0.5, 1e-6);
}

// 6. A restore followed by the same advance gives the same state, to the bit.
TEST(RigidBody, SaveRestoreReproduces) {
  RigidBodyDef def = flap_def();
  def.rotational_damping = 0.01;
  RigidBody flap(def);
  const std::size_t n = flap.wall().x.size();
  flap.set_loads(std::vector<double>(n, 0.0), std::vector<double>(n, -0.05));
  for (int i = 0; i < 5; ++i) flap.advance(1e-3);
  flap.save_state();
  const auto at_save = flap.report();
  for (int i = 0; i < 7; ++i) flap.advance(1e-3);
  const auto first = flap.report();
  const WallGeometry first_wall = flap.wall();
  // A trial that is undone.
  flap.set_loads(std::vector<double>(n, 1.0), std::vector<double>(n, 1.0));
  flap.advance(1e-3);
  flap.restore_state();
  const auto restored = flap.report();
  ASSERT_EQ(restored.size(), at_save.size());
  for (std::size_t k = 0; k < restored.size(); ++k)
    EXPECT_EQ(restored[k].value, at_save[k].value) << restored[k].key;
  for (int i = 0; i < 7; ++i) flap.advance(1e-3);
  const auto second = flap.report();
  for (std::size_t k = 0; k < first.size(); ++k)
    EXPECT_EQ(second[k].value, first[k].value) << first[k].key;
  const WallGeometry second_wall = flap.wall();
  EXPECT_EQ(second_wall.x, first_wall.x);
  EXPECT_EQ(second_wall.vy, first_wall.vy);
  EXPECT_NE(value(flap, "angle"), 0.0);
  // The report's keys, in order.
  std::vector<std::string> keys;
  for (const auto& r : second) keys.push_back(r.key);
  EXPECT_EQ(keys,
            (std::vector<std::string>{"fx", "fy", "angle", "tip.ux", "tip.uy", "kinetic_energy"}));
}

namespace {
// A bad def throws std::invalid_argument naming the field.
void expect_bad(const std::string& field, const std::function<void(RigidBodyDef&)>& change) {
  RigidBodyDef def = flap_def();
  change(def);
  try {
    RigidBody body(def);
    ADD_FAILURE() << "no throw for " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}
}  // namespace

TEST(RigidBody, BadParametersNameTheField) {
  expect_bad("mount", [](RigidBodyDef& d) { d.mount = "hanging"; });
  expect_bad("shape", [](RigidBodyDef& d) { d.shape = "circle"; });
  expect_bad("size", [](RigidBodyDef& d) { d.size = {0.0, 0.005}; });
  expect_bad("density", [](RigidBodyDef& d) { d.density = -1.0; });
  expect_bad("density", [](RigidBodyDef& d) { d.mass = 1.0; });  // both given
  expect_bad("mass", [](RigidBodyDef& d) { d.density = 0.0, d.mass = 0.0; });
  expect_bad("inertia", [](RigidBodyDef& d) { d.inertia = -1.0; });
  expect_bad("node_spacing", [](RigidBodyDef& d) { d.node_spacing = 0.0; });
  expect_bad("hinge", [](RigidBodyDef& d) { d.hinge.reset(); });
  expect_bad("rotational_stiffness", [](RigidBodyDef& d) { d.rotational_stiffness = -1.0; });
  expect_bad("rotational_damping", [](RigidBodyDef& d) { d.rotational_damping = std::nan(""); });
  expect_bad("kx", [](RigidBodyDef& d) { d.kx = 1.0; });  // not for a hinged flap
  expect_bad("initial_velocity", [](RigidBodyDef& d) { d.initial_velocity = {1.0, 0.0}; });
  expect_bad("monitors", [](RigidBodyDef& d) { d.monitors.push_back({"tip", {0.0, 0.0}}); });
  expect_bad("monitor", [](RigidBodyDef& d) { d.monitors.push_back({"a.b", {0.0, 0.0}}); });
  expect_bad("name", [](RigidBodyDef& d) { d.name = ""; });
  expect_bad("outline", [](RigidBodyDef& d) {
    d.shape = "polygon", d.size = {}, d.center = {};
    d.outline = {{0.0, 0.0}, {0.1, 0.0}};
  });
  expect_bad("center", [](RigidBodyDef& d) {  // a polygon with the rectangle's centre
    d.shape = "polygon", d.size = {};
    d.outline = {{0.0, 0.0}, {0.1, 0.0}, {0.1, 0.1}};
  });
  expect_bad("outline", [](RigidBodyDef& d) {
    d.shape = "polygon", d.size = {}, d.center = {};
    d.outline = {{0.0, 0.0}, {0.1, 0.1}, {0.1, 0.0}, {0.0, 0.1}};  // a bow tie
  });
  // Springs: a hinge; a spring along a locked direction; everything locked; a rotational spring
  // with the rotation locked (the default).
  expect_bad("hinge", [](RigidBodyDef& d) { d.mount = "springs"; });
  auto springs = [](RigidBodyDef& d) {
    d.mount = "springs", d.hinge.reset(), d.rotational_stiffness = 0.0;
  };
  expect_bad("ky", [&](RigidBodyDef& d) { springs(d), d.lock_y = true, d.ky = 1.0; });
  expect_bad("lock_rotation", [&](RigidBodyDef& d) { springs(d), d.lock_x = d.lock_y = true; });
  expect_bad("rotational_stiffness",
             [&](RigidBodyDef& d) { springs(d), d.rotational_stiffness = 1.0; });
  expect_bad("rotational_stiffness", [](RigidBodyDef& d) { d.mount = "free", d.hinge.reset(); });

  RigidBody flap(flap_def());
  EXPECT_THROW(flap.advance(0.0), std::invalid_argument);
  EXPECT_THROW(flap.set_loads({1.0}, {1.0}), std::invalid_argument);
}
