#pragma once
// The plan of `gannet validate`: its runs, each a case file with --set overrides, resolved as
// `gannet run` will resolve it so that two studies asking for the same run share it; and each
// run's result read back (its history, its first contact) once it has finished.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cases/case_def.hpp"
#include "common/jobs.hpp"
#include "common/vec2.hpp"
#include "validation/metrics.hpp"

namespace gannet::validation {

// The case files validate runs (compiled in: validation/build.hpp), and what it reads of them.
constexpr const char* kJetCase = "jet_plate";
constexpr const char* kHemiCase = "bird_plate_hemi";
constexpr const char* kFlatCase = "bird_plate_flat";
constexpr const char* kGateCase = "gate_dam_break";
constexpr const char* kEdgeCase = "bird_leading_edge";
constexpr const char* kEdgeOffsetCase = "bird_leading_edge_offset";
constexpr const char* kDamCase = "dam_break";
constexpr const char* kPistonCase = "piston";
constexpr const char* kGateTipX = "gate.tip.ux";  ///< the gate tip's horizontal displacement, m
constexpr const char* kGateTipY = "gate.tip.uy";  ///< its vertical displacement, m
constexpr const char* kCouplingColumn = "coupling_iterations";
constexpr const char* kCenterColumn = "center.p";  ///< the centre probe's pressure, Pa
constexpr const char* kApexColumn = "apex.p";      ///< the leading edge's apex pressure, Pa
constexpr const char* kDamFrontX = "front.x";      ///< the dam break's surge front on the floor, m
constexpr const char* kWallProbe = "wall";

/// The cases, in the order their copies are written into the output folder's cases/.
const std::vector<std::string>& case_names();
/// The compiled-in text of case `name`, one of case_names().
const char* case_text(const std::string& name);

/// A run of the plan: a case with its overrides, resolved, its result read back.
struct Run {
  std::string name;                    ///< its folder under runs/
  std::string case_name;               ///< one of case_names()
  std::vector<std::string> overrides;  ///< --set PATH=VALUE
  cases::CaseDef def;                  ///< resolved, as the run will resolve it
  std::string key;                     ///< to_toml(def): the same key is the same run
  double u0 = 0.0;                     ///< the body's speed, m/s
  Vec2 direction{0.0, -1.0};           ///< its direction of motion
  double extent = 0.0;                 ///< its extent along it (H of the jet, L of a bird), m
  double width = 0.0;                  ///< its width across it (L of the jet), m
  double rho = 0.0;                    ///< density, kg/m^3
  double weight = 1.0;                 ///< estimated cost, for the ETA
  std::vector<double> profile_times;   ///< requested line-probe times, s
  std::string center;                  ///< the history column of its impact pressure, Pa
  std::string wall_condition;          ///< the fluid's, as the case file spells it
  /// A formulation run beside the default for comparison (the PSPG term left out at the free
  /// surface): its area drift is reported, not checked.
  bool comparison = false;

  std::filesystem::path dir, log;  ///< runs/<name>/ and its log
  JobResult result;
  std::optional<Table> history;  ///< history.csv, when the run exited 0 and it reads
  std::string problem;           ///< why there is no history, empty when there is one
  std::optional<double> t0;      ///< first contact, s

  double p_ref() const { return 0.5 * rho * u0 * u0; }  ///< ½ rho u0², Pa
  /// T = H/u0 or L/u0; for a body released at rest (the gate's water), the run's end time, s.
  double duration() const { return u0 > 0.0 ? extent / u0 : def.time.end.value(); }
  double spacing() const { return def.fluid.spacing; }  ///< h, m
};

/// The runs of every study, each run once.
class Plan {
 public:
  /// @param cases_dir the folder of the case files the runs read (the output folder's cases/).
  explicit Plan(std::filesystem::path cases_dir) : cases_dir_(std::move(cases_dir)) {}

  /// Adds the run, or finds the same resolved run already in the plan; its index.
  std::size_t add(const std::string& name, const std::string& case_name,
                  std::vector<std::string> overrides);

  /// The case `case_name` with `overrides`, read from its copy in cases/ and resolved.
  cases::CaseDef resolve(const std::string& case_name,
                         const std::vector<std::string>& overrides) const;

  /// The copy of case `case_name` that the runs read.
  std::filesystem::path case_file(const std::string& case_name) const {
    return cases_dir_ / (case_name + ".toml");
  }

  std::vector<Run> runs;

 private:
  std::filesystem::path cases_dir_;
};

/// A jet of cases/jet_plate.toml, as a run of the plan.
struct JetSpec {
  double u0 = 10.0;                                          ///< m/s
  int l_over_h = 20;                                         ///< h = L / l_over_h
  std::optional<double> dt = std::nullopt;                   ///< s; nullopt: "auto", h/(3 u0)
  std::optional<std::string> wall_condition = std::nullopt;  ///< nullopt: the case's
  bool long_jet = false;  ///< H = 10 L (REFERENCE: the plateau's jet) instead of the case's 5 L
};

/// The long jet's height, m: 10 L, its lower edge one spacing above the plate as in the case.
constexpr double kLongJetHeight = 0.2;

/// The jet `spec`. Its line probe writes profiles about T/2 after the first contact that the
/// geometry predicts (the gap over u0), a few steps either side, of which the profile study
/// takes the nearest.
std::size_t add_jet(Plan& plan, const JetSpec& spec);

/// A case with `overrides` (and output.vtk_interval=0, VTK files only at the first and last
/// steps, unless an override sets it), named after it and `suffix`; its index.
std::size_t add_case(Plan& plan, const std::string& case_name,
                     const std::vector<std::string>& overrides = {},
                     const std::string& suffix = "");

/// The --set overrides that mirror the bodies of `def` (x -> -x): their centres or tips, their
/// directions and velocities. The targets are left as they are: every target validate runs is
/// its own mirror image.
std::vector<std::string> mirror_overrides(const cases::CaseDef& def);

/// Reads a finished run back: its history and first contact, or why there are none.
void read_back(Run& run, const std::filesystem::path& out_dir);

/// True when the run has a history and a first contact to measure from.
bool usable(const Run& r);

/// The time mean of p / p_ref over [t0 + a T, t0 + b T]. @pre usable(r).
double mean_ratio(const Run& r, double a, double b);

}  // namespace gannet::validation
