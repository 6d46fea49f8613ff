#pragma once
// CaseDef: a case file as plain data (STYLE.md rule 4). The reader (case_reader.hpp) fills it
// from TOML and validates every value once; the scenario builder turns it into a simulation.
// "auto" values are std::nullopt until resolve_case() fills them in.

#include <optional>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "common/vec2.hpp"
#include "fluid/fluid_def.hpp"

namespace gannet::cases {

/// A fluid body: the particles seeded at t = 0.
struct BodyDef {
  std::string name;           ///< unique among bodies; addressed by --set body.<name>.<key>
  /// "rectangle" (keys center, size), "bird_hemi" or "bird_flat" (keys tip, radius, length and
  /// optionally direction). bird_hemi: a semicircular nose of radius R facing `direction`, then
  /// a straight part, area 2R(length - R) + pi R^2/2; bird_flat: a 2R x length rectangle.
  std::string shape = "rectangle";
  Vec2 center{0.0, 0.0};      ///< rectangle: centre of the shape, m
  Vec2 size{0.0, 0.0};        ///< rectangle: width and height, m (> 0)
  Vec2 tip{0.0, 0.0};         ///< bird: the nose tip (centre of the front face for bird_flat), m
  double radius = 0.0;        ///< bird: semi-width R, m (> 0)
  double length = 0.0;        ///< bird: total length, tip to tail, m (>= 2R for bird_hemi)
  Vec2 direction{0.0, -1.0};  ///< bird: where the nose points (non-zero; normalised when used)
  Vec2 velocity{0.0, 0.0};    ///< initial velocity, m/s
  SourceLocation where;       ///< where the [[body]] table starts
};

/// A point that a moving target follows: history columns <target>.<name>.ux and .uy.
struct MonitorDef {
  std::string name;        ///< unique within its target, non-empty, without dots
  Vec2 at{0.0, 0.0};       ///< the point at rest, m (a beam reads the axis point nearest to it)
  SourceLocation where;    ///< where the [[target.monitor]] table starts
};

/// A target: what the fluid hits.
struct TargetDef {
  std::string name;            ///< unique among targets; history columns <name>.<key>
  /// "rigid_plate", "rigid_leading_edge" (fixed), "rigid_body" or "elastic_beam" (moving)
  std::string type = "rigid_plate";
  Vec2 start{0.0, 0.0};        ///< rigid_plate, elastic_beam: first end of the wall / axis, m
  Vec2 end{0.0, 0.0};          ///< rigid_plate, elastic_beam: second end, m
  /// rigid_leading_edge: the nose's B-spline control points, m (>= degree + 1 of them)
  std::vector<Vec2> nose;
  int degree = 2;              ///< rigid_leading_edge: the nose's B-spline degree (>= 1)
  /// rigid_leading_edge: corners after the nose's last point, m; the outline runs nose end ->
  /// these -> nose start
  std::vector<Vec2> straight;
  std::optional<double> node_spacing;  ///< wall node spacing, m; default: the fluid spacing h

  // rigid_body (structure/rigid_body.hpp). Keys that do not apply to its mount are errors.
  std::string mount = "hinged";       ///< rigid_body: "hinged", "springs" or "free"
  std::string shape = "rectangle";    ///< rigid_body: "rectangle" or "polygon"
  Vec2 center{0.0, 0.0};              ///< rigid_body rectangle: its centre, m
  Vec2 size{0.0, 0.0};                ///< rigid_body rectangle: {length, thickness}, m (> 0)
  double angle = 0.0;                 ///< rigid_body rectangle: its length's direction from +x, rad
  std::vector<Vec2> outline;          ///< rigid_body polygon: >= 3 corners, m
  std::optional<double> density;      ///< rigid_body (or mass), elastic_beam: kg/m^3 (> 0)
  std::optional<double> mass;         ///< rigid_body: kg/m (> 0), instead of density
  std::optional<double> inertia;      ///< rigid_body: about the centre of mass, kg m^2/m (> 0)
  std::optional<Vec2> hinge;          ///< rigid_body hinged: the ground pivot, m
  double rotational_stiffness = 0.0;  ///< rigid_body hinged / springs: N m/rad per m (>= 0)
  double rotational_damping = 0.0;    ///< rigid_body hinged / springs: N m s/rad per m (>= 0)
  double kx = 0.0, ky = 0.0;          ///< rigid_body springs: stiffness, N/m per m (>= 0)
  double cx = 0.0, cy = 0.0;          ///< rigid_body springs: damping, N s/m per m (>= 0)
  bool lock_x = false, lock_y = false;  ///< rigid_body springs: no motion along x / y
  std::optional<bool> lock_rotation;  ///< rigid_body springs: no rotation; default true
  double initial_rotation = 0.0;          ///< rigid_body: rad, ccw, from rest
  Vec2 initial_displacement{0.0, 0.0};    ///< rigid_body springs, free: of the centre of mass, m
  Vec2 initial_velocity{0.0, 0.0};        ///< rigid_body springs, free: of the centre of mass, m/s
  double initial_angular_velocity = 0.0;  ///< rigid_body: rad/s, ccw

  // elastic_beam (structure/elastic_beam.hpp): start, end and density above, and
  double thickness = 0.0;             ///< elastic_beam: m (> 0, below the length)
  double youngs_modulus = 0.0;        ///< elastic_beam: E, Pa (> 0)
  double poisson_ratio = 0.3;         ///< elastic_beam: nu, in (-1, 0.5)
  bool plane_strain = false;          ///< elastic_beam: true: modulus E/(1 - nu^2), a wide plate
  int elements = 20;                  ///< elastic_beam: beam elements along the axis (>= 1)
  std::string start_condition = "clamped";  ///< elastic_beam: "clamped", "pinned" or "free"
  std::string end_condition = "free";       ///< elastic_beam: "clamped", "pinned" or "free"
  double rayleigh_alpha = 0.0;        ///< elastic_beam: mass-proportional damping, 1/s (>= 0)
  double rayleigh_beta = 0.0;         ///< elastic_beam: stiffness-proportional damping, s (>= 0)

  /// rigid_body, elastic_beam: body force per unit mass, m/s^2; default: the fluid's gravity
  std::optional<Vec2> gravity;
  std::vector<MonitorDef> monitors;   ///< rigid_body, elastic_beam: [[target.monitor]]
  SourceLocation where;

  /// Whether the target moves (so it needs a two-way coupling scheme).
  bool moves() const { return type == "rigid_body" || type == "elastic_beam"; }
};

/// A probe on a target's wall.
struct ProbeDef {
  std::string name;            ///< unique; history column <name>.p for a point probe
  std::string type = "point";  ///< "point" (pressure at the wall node nearest `at`) or "line"
  std::string target;          ///< name of the target it reads
  Vec2 at{0.0, 0.0};           ///< point probe: where, m
  std::vector<double> times;   ///< line probe: output times, s (each >= 0)
  SourceLocation where;
};

struct TimeDef {
  std::optional<double> dt;    ///< time step, s; nullopt = "auto": h / (3 u0)
  std::optional<double> end;   ///< end time, s; nullopt = "auto": first contact + 1.2 H/u0
  int max_retries = 4;         ///< halvings of dt tried on a failed step before exit 3
  int hold_steps = 4;          ///< accepted steps at a reduced dt before it doubles back
};

struct OutputDef {
  double vtk_interval = 0.0;   ///< s between fluid.pvd/targets.pvd frames; 0 = first and last only
  bool progress = true;        ///< print a progress line to stderr
  bool render = false;         ///< render the frames (render/frame_*.png, animation) after the run
  std::string render_field = "pressure";  ///< "pressure", "velocity" or "fragment"
  int render_every = 1;        ///< render every N-th VTK frame (>= 1)
};

/// [coupling]: how the fluid and the targets exchange data within a step.
struct CouplingDef {
  /// "one_way" (rigid fixed targets), "explicit" (one exchange per step, the wall predicted),
  /// "implicit" (Gauss-Seidel iterations with Aitken relaxation) or "iqn_ils" (with IQN-ILS)
  std::string scheme = "one_way";
  double omega = 0.5;        ///< implicit, iqn_ils: relaxation of the first iteration, in (0, 1]
  double tolerance = 1.0e-6; ///< implicit, iqn_ils: relative interface residual, in (0, 1)
  int max_iterations = 20;   ///< implicit, iqn_ils: coupling iterations per step, >= 1
  int reuse = 5;             ///< iqn_ils: past steps whose columns are reused, >= 0
};

struct CaseDef {
  std::string name = "case";   ///< [case] name
  std::string description;     ///< [case] description, for people
  std::string source;          ///< the case file's path, or "<default>"
  fluid::FluidDef fluid;       ///< [fluid] and [solver]
  bool scaling_velocity_auto = true;  ///< [fluid] scaling_velocity = "auto": the impact speed
  std::vector<BodyDef> bodies;
  std::vector<TargetDef> targets;
  std::vector<ProbeDef> probes;
  bool domain_auto = true;     ///< [domain] box = "auto": bodies and targets, grown on each side
  TimeDef time;
  OutputDef output;
  CouplingDef coupling;
};

}  // namespace gannet::cases
