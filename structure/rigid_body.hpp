#pragma once
// A movable rigid target on a Box2D dynamic body (docs/design.md, the targets): a flap hinged to
// the ground with a torsional spring, a plate on linear springs, or a free body, driven by the
// fluid's wall loads. The Box2D world is in centimetres and float; the outline, the wall nodes
// and every reported number are computed in double, in metres, from the body's position and angle.

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/vec2.hpp"
#include "structure/outline.hpp"
#include "structure/target.hpp"

namespace gannet::structure {

/// A rigid body's definition. Its geometry is the rest configuration, where every spring is
/// relaxed; the initial_* fields start it away from rest. Fields that do not apply to its
/// mount must keep their defaults (check() names the one that does not).
struct RigidBodyDef {
  std::string name = "body";
  std::string mount = "hinged";  ///< "hinged", "springs" or "free"

  std::string shape = "rectangle";  ///< "rectangle" (center, size, angle) or "polygon" (outline)
  Vec2 center{0.0, 0.0};            ///< rectangle: its centre, m
  Vec2 size{0.0, 0.0};              ///< rectangle: {length, thickness}, m, each > 0
  double angle = 0.0;               ///< rectangle: its length's direction from +x, rad (ccw)
  std::vector<Vec2> outline;        ///< polygon: >= 3 corners, m, simple, cw or ccw (kept cw)

  double density = 0.0;           ///< kg/m^3, > 0 unless mass is given; mass = density * area
  std::optional<double> mass;     ///< mass per metre, kg/m (> 0), instead of density * area
  std::optional<double> inertia;  ///< about the centre of mass, kg m^2/m (> 0); default: uniform

  std::optional<Vec2> hinge;          ///< hinged (required): the ground pivot, m
  double rotational_stiffness = 0.0;  ///< hinged: about the hinge; springs with free rotation:
                                      ///< about the centre of mass; N m/rad per m, >= 0
  double rotational_damping = 0.0;    ///< as rotational_stiffness; N m s/rad per m, >= 0

  double kx = 0.0;      ///< springs: stiffness along x at the centre of mass, N/m per m, >= 0
  double ky = 0.0;      ///< springs: stiffness along y, N/m per m, >= 0
  double cx = 0.0;      ///< springs: damping along x, N s/m per m, >= 0
  double cy = 0.0;      ///< springs: damping along y, N s/m per m, >= 0
  bool lock_x = false;  ///< springs: no motion along x (then kx = cx = 0)
  bool lock_y = false;  ///< springs: no motion along y (then ky = cy = 0)
  std::optional<bool> lock_rotation;  ///< springs: no rotation; default true (not all three locked)

  Vec2 gravity{0.0, 0.0};     ///< body force per unit mass, m/s^2, any mount
  double node_spacing = 0.0;  ///< wall-node spacing along the outline, m (> 0); corners are nodes
  std::vector<MonitorDef> monitors;  ///< body points rigidly attached (need not lie inside)

  double initial_rotation = 0.0;          ///< rad, ccw; about the hinge, or the centre of mass
  Vec2 initial_displacement{0.0, 0.0};    ///< springs, free: of the centre of mass, m
  Vec2 initial_velocity{0.0, 0.0};        ///< springs, free: of the centre of mass, m/s
  double initial_angular_velocity = 0.0;  ///< rad/s
};

/// The first problem of a rigid body's definition, naming its field, or nullopt.
std::optional<DefProblem> check(const RigidBodyDef& def);

class RigidBody final : public Target {
 public:
  /// @pre check(def) finds nothing (else std::invalid_argument).
  explicit RigidBody(const RigidBodyDef& def);
  ~RigidBody() override;

  const std::string& name() const override { return def_.name; }
  /// The closed outline, clockwise (the fluid, outside, on the left of each a -> b), from the
  /// outline's first corner, at about node_spacing; velocities v + omega x r.
  WallGeometry wall() const override;
  /// Stores the nodal forces, N/m, and forms their total and their torque about the centre of
  /// mass, held constant over the next advance(). Throws std::invalid_argument unless one load per
  /// wall node.
  void set_loads(const std::vector<double>& fx, const std::vector<double>& fy) override;
  /// A point inside the outline (at its present position; the x0 are unused) goes out to the
  /// nearest face, `clearance` (m) off it. Returns how many points were moved.
  std::size_t recover_penetration(const std::vector<double>& x0, const std::vector<double>& y0,
                                  std::vector<double>& x, std::vector<double>& y,
                                  double clearance) const override;
  /// Advances by dt (s, > 0) in Box2D substeps, with the springs and dampers applied at every
  /// substep. Throws NumericalError on a non-finite load or state.
  void advance(double dt) override;
  /// Saves the position, angle and velocities (Box2D's float values, bit for bit) and the loads.
  void save_state() override;
  /// Restores them: the same advance() then gives the same state. @pre save_state() was called.
  void restore_state() override;
  /// The body's position, angle and velocities (Box2D's floats, bit for bit) and the loads. The
  /// Box2D world is rebuilt by the constructor in the same order, and with warm starting off
  /// and no contacts it keeps no other state between substeps.
  void write_state(serial::Writer& out) const override;
  void read_state(serial::Reader& in) override;
  /// "fx", "fy" (N/m), "angle" (rad, from rest), "<monitor>.ux", "<monitor>.uy" (m, from rest),
  /// "kinetic_energy" (J/m).
  std::vector<Reported> report() const override;

  /// The mass per metre, kg/m.
  double mass() const { return mass_; }
  /// The moment of inertia about the centre of mass, kg m^2/m.
  double inertia() const { return inertia_; }
  /// The area of the outline, m^2.
  double area() const { return area_; }
  /// The centre of mass now, m.
  Vec2 center_of_mass() const;
  /// The centre of mass's velocity now, m/s.
  Vec2 velocity() const;
  /// The rotation from the rest configuration, rad, counter-clockwise.
  double rotation() const;
  /// The angular velocity, rad/s, counter-clockwise.
  double angular_velocity() const;
  /// Where the body point at p (m, in the rest configuration) is now, m.
  Vec2 position_of(Vec2 p) const;
  /// The total force of the last loads, N/m.
  Vec2 force() const { return force_; }
  /// Their torque about the centre of mass where they were set, N m/m, counter-clockwise.
  double torque() const { return torque_; }
  /// Kinetic energy, J/m.
  double kinetic_energy() const;
  /// The outline now, its corners clockwise, m.
  Outline outline_now() const;
  /// Whether p (m) lies inside the outline now.
  bool inside(Vec2 p) const;
  /// How many Box2D substeps advance(dt) takes from the present state and loads.
  int substeps(double dt) const;

 private:
  enum class Mount { kHinged, kSprings, kFree };
  void setup_geometry();
  void setup_mass();
  void setup_box2d();

  struct Box2D;
  struct State;
  RigidBodyDef def_;
  Mount mount_ = Mount::kHinged;
  bool lock_rotation_ = false;
  std::vector<Vec2> outline_local_;  ///< clockwise corners relative to the rest centre of mass, m
  std::vector<Vec2> nodes_local_;    ///< wall nodes relative to the rest centre of mass, m
  Vec2 rest_center_;                 ///< the rest centre of mass, m
  Vec2 origin_;        ///< the Box2D world's origin: the hinge, or the rest centre of mass, m
  double area_ = 0.0;  ///< m^2
  double polar_moment_ = 0.0;    ///< polar second moment of area about the centroid, m^4
  double mass_ = 0.0;            ///< kg/m
  double inertia_ = 0.0;         ///< about the centre of mass, kg m^2/m
  double pivot_inertia_ = 0.0;   ///< about the hinge (hinged) or the centre of mass, kg m^2/m
  std::vector<double> fx_, fy_;  ///< the last nodal loads, N/m
  Vec2 force_{0.0, 0.0};         ///< N/m
  double torque_ = 0.0;          ///< about the centre of mass, N m/m
  std::unique_ptr<Box2D> box2d_;
  std::unique_ptr<State> saved_;
};

}  // namespace gannet::structure
