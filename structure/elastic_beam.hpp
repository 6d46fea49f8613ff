#pragma once
// An elastic beam of finite thickness (docs/design.md, the targets): co-rotational 2D
// Euler-Bernoulli frame elements with a lumped mass, time-integrated by SUNDIALS IDA behind
// IdaIntegrator. Its wall is the closed outline of the beam: the two faces at +-thickness/2 from
// the axis and the two end faces. Everything is per metre of depth (2D).

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/vec2.hpp"
#include "structure/elastic_beam_element.hpp"
#include "structure/ida_integrator.hpp"
#include "structure/target.hpp"

namespace gannet::structure {

/// How an end of the beam is held. Its held dofs are removed from the system.
enum class BeamEnd {
  clamped,  ///< no displacement, no rotation
  pinned,   ///< no displacement, free rotation
  free,     ///< nothing held
};

/// "clamped", "pinned" or "free".
std::string_view to_string(BeamEnd end);
/// The BeamEnd that text names ("clamped", "pinned", "free"), or nullopt.
std::optional<BeamEnd> beam_end_from_string(std::string_view text);

/// The faces of the beam's outline. "Upper" is the side on the left of start -> end.
enum class BeamFace {
  upper,  ///< at +thickness/2 along the left normal of start -> end, run start -> end
  end,    ///< the end face at `end`, run from the upper face to the lower face
  lower,  ///< at -thickness/2, run end -> start
  start,  ///< the end face at `start`, run from the lower face to the upper face
};

struct ElasticBeamDef {
  std::string name = "beam";  ///< non-empty
  Vec2 start{0.0, 0.0};       ///< the axis' first end in the reference configuration, m
  Vec2 end{1.0, 0.0};         ///< its second end, m; != start
  /// m, > 0 and below the length; per metre of depth A = thickness, I = thickness^3/12
  double thickness = 0.02;
  double density = 2700.0;       ///< kg/m^3, > 0
  double youngs_modulus = 70e9;  ///< E, Pa, > 0
  double poisson_ratio = 0.3;    ///< nu, in (-1, 0.5); used only with plane_strain
  /// true: the plate modulus E/(1 - nu^2) (a wide plate); false: E (a beam)
  bool plane_strain = false;
  int elements = 20;  ///< beam elements along the axis, >= 1, equal lengths
  BeamEnd start_condition = BeamEnd::clamped;  ///< how `start` is held
  BeamEnd end_condition = BeamEnd::free;       ///< how `end` is held
  double rayleigh_alpha = 0.0;                 ///< mass-proportional damping, 1/s, >= 0
  double rayleigh_beta = 0.0;                  ///< stiffness-proportional damping, s, >= 0
  double node_spacing = 0.0;  ///< the wall nodes' spacing along the outline, m, > 0
  Vec2 gravity{0.0, 0.0};     ///< body force per unit mass, m/s^2
  std::vector<MonitorDef>
      monitors;  ///< reported displacements: each reads the axis point nearest its `at`
  double relative_tolerance = 1e-6;  ///< IDA's rtol, in (0, 1)
  /// IDA's atol on displacements, m, > 0; rotations get it / length (rad), the velocities
  /// both times omega_ref = sqrt(EI / (rho A L^4)) (m/s, rad/s).
  double absolute_tolerance = 1e-9;
  long max_steps = 100000;  ///< IDA internal steps allowed in one advance(dt), >= 1
  /// IDA's highest BDF order, in [1, 5]. 2 by default: BDF 3 to 5 are not A-stable, and the
  /// beam's undamped axial and rotation modes (about 2 c / element length) then force tiny steps.
  int max_order = 2;
};

/// The most elements a beam may have: its nodal arrays stay small, and the run's size check
/// (cases/) weighs IDA's dense Jacobian against the machine's memory.
inline constexpr int kMaxElements = 100000;

/// The first problem of a beam's definition, naming its field, or nullopt.
std::optional<DefProblem> check(const ElasticBeamDef& def);

/// The memory the beam's IDA needs, bytes: its dense Jacobian and its LU, of (2 unknowns)^2
/// doubles each, with up to 6 unknowns per node. @pre check(def) finds nothing.
double ida_memory_estimate(const ElasticBeamDef& def);

/// An elastic beam target. State: nodal displacements u, w (m), rotations theta (rad) and their
/// rates, per node from `start` to `end`; time t (s), from 0.
class ElasticBeam final : public Target {
 public:
  /// @pre check(def) finds nothing (else std::invalid_argument).
  explicit ElasticBeam(const ElasticBeamDef& def);
  ~ElasticBeam() override;
  ElasticBeam(const ElasticBeam&) = delete;
  ElasticBeam& operator=(const ElasticBeam&) = delete;

  // --- Target ---
  const std::string& name() const override { return def_.name; }
  /// The outline's nodes in the current state (after the last advance(): t^{n+1} once the step
  /// is taken), clockwise (the fluid outside, on the left of each
  /// a -> b), closed. Node 0 is the upper face's corner at `start`; then the upper face, the end
  /// face, the lower face and the start face (wall_nodes_on()). Velocities are exact rates.
  WallGeometry wall() const override;
  /// The fluid's force at each wall node (N/m), in wall() order. Each acts on its material point
  /// of the outline: its nodal loads are the transpose of the map that moves the wall nodes, on
  /// the current configuration (same total force and moment). Throws std::invalid_argument unless
  /// one load per wall node, NumericalError when one is not finite.
  void set_loads(const std::vector<double>& fx, const std::vector<double>& fy) override;
  /// A point inside the current outline goes out to the nearest face, `clearance` (m, >= 0) off
  /// it along its outward normal (the x0 are unused: a closed outline has an inside).
  std::size_t recover_penetration(const std::vector<double>& x0, const std::vector<double>& y0,
                                  std::vector<double>& x, std::vector<double>& y,
                                  double clearance) const override;
  /// Integrates with IDA from time() to time() + dt (dt > 0, s) under the last loads and gravity.
  /// IDA restarts (IDAReInit) after set_loads(), save_state(), restore_state(), solve_static()
  /// or set_state(); otherwise it goes on with its history. Throws NumericalError when IDA fails;
  /// the state is then the one before the call.
  void advance(double dt) override;
  /// Saves y, y' and t.
  void save_state() override;
  /// Restores the saved y, y' and t; the next advance() re-initialises IDA there.
  /// @pre save_state() was called (else std::logic_error).
  void restore_state() override;
  /// y, y', t, the wall loads and IDA's counters. IDA's own history (order, step size,
  /// differences) never crosses a step: every step starts it again (save_state()), so the next
  /// advance() from a read state is the one from the written state.
  void write_state(serial::Writer& out) const override;
  void read_state(serial::Reader& in) override;
  /// "fx", "fy" (the fluid's total force, N/m), "<monitor>.ux", "<monitor>.uy" for each monitor
  /// (m), "kinetic_energy", "strain_energy" (J/m), then IDA's statistics since the start:
  /// "ida_steps", "ida_error_test_failures", "ida_newton_failures" (counts).
  std::vector<Reported> report() const override;

  // --- Statics ---
  /// Static equilibrium under the current loads and gravity: Newton on f_int(u) = f_ext(u) with
  /// the tangent stiffness, from the current displacements, load-stepped when a full step does not
  /// converge. Rates become zero. Returns the Newton iterations. Throws NumericalError when it
  /// does not converge, std::logic_error when the supports leave a rigid motion free.
  int solve_static();

  // --- State ---
  /// The current time, s.
  double time() const { return t_; }
  /// Sets the full state: 3 values per node (u, w in m; theta in rad) and their rates (m/s,
  /// rad/s). Held dofs must be 0 (else std::invalid_argument).
  void set_state(const std::vector<double>& displacements, const std::vector<double>& rates);
  /// The 3 dofs per node (u, w, m; theta, rad), held ones 0.
  std::vector<double> displacements() const;
  /// Their rates (m/s; rad/s).
  std::vector<double> rates() const;
  /// The FE nodes, count elements + 1.
  std::size_t node_count() const { return node_count_; }
  /// Node i's position in the reference configuration, m.
  Vec2 node_reference(std::size_t i) const;
  /// Node i's displacement, m.
  Vec2 node_displacement(std::size_t i) const;
  /// Node i's rotation, rad (counter-clockwise positive).
  double node_rotation(std::size_t i) const;
  /// The axis point at reference arc length s (m, in [0, length()], from `start`), current, m.
  Vec2 axis_position(double s) const;
  /// Its displacement from the reference, m.
  Vec2 axis_displacement(double s) const;
  /// Monitor k's displacement (the axis point nearest its `at`), m.
  Vec2 monitor_displacement(std::size_t k) const;
  /// The reference arc length of monitor k's axis point, m.
  double monitor_arc_length(std::size_t k) const;
  /// Kinetic energy of the lumped mass, J/m.
  double kinetic_energy() const;
  /// Strain energy of the elements, J/m.
  double strain_energy() const;

  // --- Loads ---
  /// The total force of the last wall loads, N/m.
  Vec2 total_wall_force() const;
  /// Their total moment about `about` (m), N m/m, counter-clockwise positive, at the current wall
  /// nodes.
  double total_wall_moment(Vec2 about) const;
  /// The FE nodal loads that the wall loads map to on the current configuration: 3 per node
  /// (fx, fy in N/m; moment in N m/m), held dofs included. Gravity is not in them.
  std::vector<double> nodal_wall_loads() const;
  /// The total force of nodal_wall_loads(), N/m.
  Vec2 total_nodal_force() const;
  /// Their total moment about `about` (m) at the current node positions, N m/m.
  double total_nodal_moment(Vec2 about) const;

  // --- Geometry and properties ---
  /// The wall nodes of one face, in wall() order, both of its corners included.
  std::vector<std::size_t> wall_nodes_on(BeamFace face) const;
  /// The axis length in the reference configuration, m.
  double length() const { return length_; }
  /// EI per metre of depth, N m (E or E/(1 - nu^2) times thickness^3/12).
  double bending_stiffness() const { return section_ei_; }
  /// EA per metre of depth, N/m.
  double axial_stiffness() const { return section_ea_; }
  /// rho A, kg/m per metre of depth, kg/m^2.
  double mass_per_length() const { return mass_per_length_; }
  /// IDA's counters since construction.
  IdaStats ida_stats() const;
  /// The definition it was built from.
  const ElasticBeamDef& def() const { return def_; }

 private:
  struct WallPoint {
    std::size_t element;  // the element it lies on
    double xi;            // in [0, 1] along it
    double offset;        // m, along the section normal
  };
  struct AxisPoint {
    std::size_t element;
    double xi;
  };

  // The element frames of displacements q (3 per node).
  struct Configuration {
    std::vector<beam_element::Current> current;
    std::vector<beam_element::Frame> frame;
  };

  // Setup.
  void setup_dofs();
  void setup_wall();
  void setup_monitors();
  void setup_integrator();
  /// IDA, set up at the first call.
  IdaIntegrator& integrator();
  AxisPoint axis_point(double s) const;

  // The full dof vectors (3 per node) from the free unknowns, and back.
  std::vector<double> scatter(const double* unknowns) const;
  void gather(const std::vector<double>& full, double* unknowns) const;
  Configuration configuration(const std::vector<double>& q) const;
  beam_element::Reference reference(std::size_t element) const;

  // Assembly on full dof vectors. k (row-major, full size squared) when not null.
  double assemble_internal(const Configuration& c, std::vector<double>& f,
                           std::vector<double>* k) const;
  void assemble_wall_loads(const Configuration& c, double factor, std::vector<double>& f) const;
  void assemble_gravity(double factor, std::vector<double>& f) const;
  void assemble_damping(const Configuration& c, const std::vector<double>& qd,
                        std::vector<double>& f) const;

  // IDA: y = [u_free, v_free], F = [u' - v; M v' + C v + f_int(u) - f_ext(u)].
  int evaluate_residual(const double* y, const double* yp, double* r) const;
  int evaluate_jacobian(double cj, const double* y, double* j) const;
  std::vector<double> consistent_rates(const std::vector<double>& y) const;
  std::size_t unknowns() const { return free_.size(); }

  static constexpr std::size_t kDofs = 3;  // u, w, theta per node

  ElasticBeamDef def_;
  double length_ = 0.0;           // m
  double element_length_ = 0.0;   // m
  Vec2 axis_{1.0, 0.0};           // unit, start -> end
  double section_ea_ = 0.0;       // N/m
  double section_ei_ = 0.0;       // N m
  double mass_per_length_ = 0.0;  // kg/m^2
  std::size_t node_count_ = 0;
  std::vector<double> mass_;       // lumped, per full dof: kg/m on translations, kg m on rotations
  std::vector<std::size_t> free_;  // full dof of each unknown
  std::vector<long> unknown_of_;   // unknown of each full dof, -1 when held

  std::vector<WallPoint> wall_points_;
  std::size_t upper_count_ = 0, end_count_ = 0;  // segments on a long face and on an end face
  std::vector<double> load_x_, load_y_;          // N/m at each wall node
  bool loaded_ = false;                          // some wall load is non-zero
  std::vector<AxisPoint> monitor_points_;
  std::vector<double> monitor_arc_;  // m

  std::vector<double> y_, yp_;  // [u_free, v_free] and its rate
  double t_ = 0.0;              // s
  struct Saved {
    std::vector<double> y, yp;
    double t = 0.0;
  };
  std::optional<Saved> saved_;
  bool restart_ = true;                 // the next advance() re-initialises IDA
  std::unique_ptr<IdaIntegrator> ida_;  // from the first advance()
  IdaStats initial_stats_;              // the counters IDA starts from (a resumed run's)
};

}  // namespace gannet::structure
