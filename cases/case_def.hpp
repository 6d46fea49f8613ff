#pragma once
// CaseDef: a case file as plain data. The reader (case_reader.hpp) fills it
// from TOML and validates every value once; the scenario builder turns it into a simulation.
// "auto" values are std::nullopt until resolve_case() fills them in.

#include <any>
#include <optional>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "common/vec2.hpp"
#include "fluid/fluid_def.hpp"

namespace gannet::cases {

/// A fluid body: the particles seeded at t = 0.
struct BodyDef {
  std::string name;  ///< unique among bodies; addressed by --set body.<name>.<key>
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

/// A target: what the fluid hits. Its parameters are its type's own definition struct, read
/// by the type's registration (cases/target_registry.hpp, cases/targets/).
struct TargetDef {
  std::string name;  ///< unique among targets; history columns <name>.<key>
  std::string type;  ///< a registered type: "rigid_plate", "rigid_leading_edge", "rigid_body", ...
  std::any def;      ///< the type's definition, e.g. structure::RigidPlateDef; see as()
  SourceLocation where;  ///< where the [[target]] table starts

  /// The definition as its type's struct. @pre Def is the type's struct (else std::bad_any_cast).
  template <class Def>
  const Def& as() const {
    return std::any_cast<const Def&>(def);
  }
  /// Whether the target moves (so it needs a two-way coupling scheme).
  bool moves() const;
};

/// A probe on a target's wall.
struct ProbeDef {
  std::string name;  ///< unique; history column <name>.p (point), <name>.x and <name>.y (front)
  /// "point" (pressure at the wall node nearest `at`), "line" (pressure along the target at
  /// `times`) or "front" (the end of the wet run of wall nodes from the node nearest `at`)
  std::string type = "point";
  std::string target;         ///< name of the target it reads
  Vec2 at{0.0, 0.0};          ///< point and front probes: where, m
  std::vector<double> times;  ///< line probe: output times, s (each >= 0)
  SourceLocation where;
};

struct TimeDef {
  std::optional<double> dt;   ///< time step, s; nullopt = "auto": h / (3 u0)
  std::optional<double> end;  ///< end time, s; nullopt = "auto": first contact + 1.2 H/u0
  int max_retries = 4;        ///< halvings of dt tried on a failed step before exit 3
  int hold_steps = 4;         ///< accepted steps at a reduced dt before it doubles back
};

/// "auto" checkpoints: one every this many nominal time steps. A checkpoint costs about as much
/// as a step or less (docs/design.md, "Checkpoints"), so under 1% of a run.
inline constexpr double kCheckpointSteps = 200.0;

struct OutputDef {
  double vtk_interval = 0.0;  ///< s between fluid.pvd/targets.pvd frames; 0 = first and last only
  /// Simulated time between checkpoints, s; 0: none but on SIGTERM or SIGINT and at the end;
  /// nullopt = "auto": kCheckpointSteps nominal time steps.
  std::optional<double> checkpoint_interval;
  bool progress = true;  ///< print a progress line to stderr
  bool render = false;   ///< render the frames (render/frame_*.png, animation) after the run
  std::string render_field = "pressure";  ///< "pressure", "velocity" or "fragment"
  int render_every = 1;                   ///< render every N-th VTK frame (>= 1)
};

/// [coupling]: how the fluid and the targets exchange data within a step.
struct CouplingDef {
  /// "one_way" (rigid fixed targets), "explicit" (one exchange per step, the wall predicted),
  /// "implicit" (Gauss-Seidel iterations with Aitken relaxation) or "iqn_ils" (with IQN-ILS)
  std::string scheme = "one_way";
  double omega = 0.5;         ///< implicit, iqn_ils: relaxation of the first iteration, in (0, 1]
  double tolerance = 1.0e-6;  ///< implicit, iqn_ils: relative interface residual, in (0, 1)
  int max_iterations = 20;    ///< implicit, iqn_ils: coupling iterations per step, >= 1
  int reuse = 5;              ///< iqn_ils: past steps whose columns are reused, >= 0
};

struct CaseDef {
  std::string name = "case";          ///< [case] name
  std::string description;            ///< [case] description, for people
  std::string source;                 ///< the case file's path, or "<default>"
  fluid::FluidDef fluid;              ///< [fluid] and [solver]
  bool scaling_velocity_auto = true;  ///< [fluid] scaling_velocity = "auto": the impact speed
  std::vector<BodyDef> bodies;
  std::vector<TargetDef> targets;
  std::vector<ProbeDef> probes;
  bool domain_auto = true;  ///< [domain] box = "auto": bodies and targets, grown on each side
  TimeDef time;
  OutputDef output;
  CouplingDef coupling;

  /// The --set PATH=VALUE applied to the case file, in order (case.resolved.toml lists them).
  std::vector<std::string> overrides;
};

}  // namespace gannet::cases
