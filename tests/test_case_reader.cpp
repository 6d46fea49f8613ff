// Tests of the case reader (cases/case_reader.hpp): every kind of bad input gives an InputError
// that names the file, the line and the dotted key; the "auto" values follow the formulas of
// docs/design.md and the paper; to_toml round-trips exactly.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "cases/case_reader.hpp"
#include "cases/default_case.hpp"
#include "cases/target_registry.hpp"
#include "structure/rigid_leading_edge.hpp"
#include "structure/rigid_plate.hpp"
#include "support/case_errors.hpp"

namespace gannet::cases {
namespace {

/// cases/jet_plate.toml from the source tree: the case most of these tests vary.
const std::string& jet_text() {
  static const std::string text = [] {
    std::ifstream in(std::filesystem::path(GANNET_SOURCE_DIR) / "cases" / "jet_plate.toml");
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }();
  return text;
}

namespace fs = std::filesystem;

// A valid case; the bad ones below replace one of its lines, so line numbers are known.
const char* const kValid = R"(# line 1
[case]
name = "t"

[fluid]
density = 1000.0
viscosity = 1.0e-3
spacing = 1.0e-3
wall_condition = "no_slip"

[time]
dt = "auto"
end = "auto"

[domain]
box = "auto"

[[body]]
name = "jet"
shape = "rectangle"
center = [0.0, 0.051]
size = [0.020, 0.100]
velocity = [0.0, -10.0]

[[target]]
name = "plate"
type = "rigid_plate"
start = [-0.1, 0.0]
end = [0.1, 0.0]

[[probe]]
name = "center"
target = "plate"
at = [0.0, 0.0]
)";
// Lines of kValid used below.
constexpr int kFluidLine = 5, kDensityLine = 6, kViscosityLine = 7, kSpacingLine = 8, kWallLine = 9,
              kDtLine = 12, kEndLine = 13, kBoxLine = 16, kBodyLine = 18, kCenterLine = 21,
              kSizeLine = 22, kProbeTargetLine = 33;

/// kValid with line `n` (1-based) replaced by `text`.
std::string with_line(int n, const std::string& text) {
  return test::with_line(kValid, n, text);
}

using test::contains;
using test::rel_diff;

class CaseReader : public test::TempDirTest {
 protected:
  /// The message of the InputError that reading and resolving `text` throws ("" if none).
  std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
    path_ = write(text);
    return test::case_error(path_, overrides);
  }

  /// Checks that `message` names the case file at `line` and the dotted `key`.
  void expect_located(const std::string& message, int line, const std::string& key) const {
    EXPECT_TRUE(test::located(message, path_, line, key));
  }

  fs::path path_;
};

// ---- Bad input: each gives an InputError naming the file, line and key. ----

TEST_F(CaseReader, SyntaxErrorNamesFileAndLine) {
  // A TOML syntax error is reported with toml++'s description at its line.
  const std::string m = error_of(with_line(kViscosityLine, "viscosity = = 1.0"));
  EXPECT_TRUE(contains(m, fmt::format("{}:{}:", path_.string(), kViscosityLine)));
  EXPECT_TRUE(contains(m, "TOML syntax error"));
}

TEST_F(CaseReader, InitialContactDistanceDefaultsToTheContactDistanceAndStaysBelowAlpha) {
  const CaseDef def = resolve_case(read_case_string(kValid, "t", {"fluid.contact_distance=0.3"}));
  EXPECT_EQ(def.fluid.initial_contact_distance, 0.3);
  const CaseDef set = resolve_case(read_case_string(
      kValid, "t", {"fluid.contact_distance=0.4", "fluid.initial_contact_distance=0.7"}));
  EXPECT_EQ(set.fluid.contact_distance, 0.4);
  EXPECT_EQ(set.fluid.initial_contact_distance, 0.7);
  const std::string m = error_of(with_line(kWallLine, "initial_contact_distance = 1.5"));
  expect_located(m, kWallLine, "fluid.initial_contact_distance");
  EXPECT_TRUE(contains(m, "below alpha = 1.2")) << m;
}

TEST_F(CaseReader, UnknownKeyIsAnError) {
  // A key that is not in the schema, in a known table.
  const std::string m = error_of(with_line(4, "colour = \"blue\""));
  expect_located(m, 4, "case.colour");
  EXPECT_TRUE(contains(m, "the keys of [case] are: name, description"));
}

TEST_F(CaseReader, UnknownTableIsAnError) {
  // A table that is not in the schema.
  const std::string m = error_of(with_line(14, "[mesh]"));
  expect_located(m, 14, "mesh");
  EXPECT_TRUE(contains(m, "unknown table [mesh]"));
}

TEST_F(CaseReader, StringForNumberIsAnError) {
  // Wrong type: a string where a number is expected; the message shows the value.
  const std::string m = error_of(with_line(kDensityLine, "density = \"heavy\""));
  expect_located(m, kDensityLine, "fluid.density");
  EXPECT_TRUE(contains(m, "heavy"));
}

TEST_F(CaseReader, MissingSpacingIsAnError) {
  // fluid.spacing is required; the error points at the [fluid] table.
  const std::string m = error_of(with_line(kSpacingLine, ""));
  expect_located(m, kFluidLine, "fluid.spacing");
  EXPECT_TRUE(contains(m, "required"));
}

TEST_F(CaseReader, MissingFluidTableIsAnError) {
  // Without [fluid] there is no spacing; there is no line to point at.
  std::string text = kValid;
  text.replace(text.find("[fluid]"), 7, "");
  text.replace(text.find("density"), 7, "# density");
  text.replace(text.find("viscosity"), 9, "# viscosity");
  text.replace(text.find("spacing"), 7, "# spacing");
  text.replace(text.find("wall_condition"), 14, "# wall_condition");
  const std::string m = error_of(text);
  EXPECT_TRUE(contains(m, fmt::format("{}: 'fluid.spacing'", path_.string())));
}

TEST_F(CaseReader, NegativeDensityIsAnError) {
  // The message gives the offending value and the unit, as in the spec's example.
  const std::string m = error_of(with_line(kDensityLine, "density = -5"));
  expect_located(m, kDensityLine, "fluid.density");
  EXPECT_TRUE(contains(m, "must be a positive number in kg/m^3, not -5"));
}

TEST_F(CaseReader, ZeroViscosityIsAnError) {
  // Viscosity must be > 0: zero is rejected at its line.
  const std::string m = error_of(with_line(kViscosityLine, "viscosity = 0.0"));
  expect_located(m, kViscosityLine, "fluid.viscosity");
}

TEST_F(CaseReader, NegativeSpacingIsAnError) {
  // The particle spacing h must be > 0.
  const std::string m = error_of(with_line(kSpacingLine, "spacing = -1.0e-3"));
  expect_located(m, kSpacingLine, "fluid.spacing");
}

TEST_F(CaseReader, MassCorrectionOutOfRangeIsAnError) {
  // The mass correction restores a fraction of the area error per step: in [0, 1].
  const std::string m = error_of(with_line(kWallLine, "mass_correction = 1.5"));
  expect_located(m, kWallLine, "fluid.mass_correction");
  EXPECT_TRUE(contains(m, "must be a number in [0, 1], not 1.5"));
}

TEST_F(CaseReader, TheWeaklyCompressibleModelsKeysAreChecked) {
  EXPECT_TRUE(contains(error_of(with_line(kWallLine, "model = \"compressible\"")),
                       "must be \"incompressible\" or \"weakly_compressible\""));
  const std::string m = error_of(with_line(kWallLine, "tait_exponent = 0.5"));
  expect_located(m, kWallLine, "fluid.tait_exponent");
  expect_located(error_of(with_line(kWallLine, "sound_speed = -1.0")), kWallLine,
                 "fluid.sound_speed");
}

TEST_F(CaseReader, TheWeaklyCompressibleModelsDefaultsResolveTheShock) {
  // The mass correction (of the area at rest), Tezduyar's tau (bounded by dt), and "auto" dt at
  // half a spacing per step of the shock, c0 + 2 u0: h = 1 mm, u0 = 10 m/s (kValid's jet).
  const CaseDef def =
      resolve_case(read_case_string(kValid, "t", {"fluid.model=\"weakly_compressible\""}));
  EXPECT_EQ(def.fluid.model, fluid::FluidModel::weakly_compressible);
  EXPECT_EQ(def.fluid.mass_correction, 0.2);
  EXPECT_EQ(def.fluid.pspg_tau, fluid::PspgTau::tezduyar);
  const double u0 = norm(def.bodies.front().velocity);
  EXPECT_DOUBLE_EQ(*def.time.dt, 0.5 * 1e-3 / (1483.0 + 2.0 * u0));
  // It writes back, and reads back as itself.
  const std::string text = to_toml(def);
  EXPECT_TRUE(contains(text, "model = \"weakly_compressible\""));
  EXPECT_EQ(to_toml(resolve_case(read_case_string(text, "t", {}))), text);
  // The incompressible default is unchanged.
  const CaseDef plain = resolve_case(read_case_string(kValid, "t", {}));
  EXPECT_EQ(plain.fluid.model, fluid::FluidModel::incompressible);
  EXPECT_EQ(plain.fluid.pspg_tau, fluid::PspgTau::paper);
  EXPECT_DOUBLE_EQ(*plain.time.dt, 1e-3 / (3.0 * u0));
}

TEST_F(CaseReader, ZeroDtIsAnError) {
  // An explicit time step must be > 0.
  const std::string m = error_of(with_line(kDtLine, "dt = 0.0"));
  expect_located(m, kDtLine, "time.dt");
}

TEST_F(CaseReader, NegativeEndIsAnError) {
  // An explicit end time must be > 0.
  const std::string m = error_of(with_line(kEndLine, "end = -1.0"));
  expect_located(m, kEndLine, "time.end");
}

TEST_F(CaseReader, BodyCloseToTargetIsAnError) {
  // The jet's lower edge 0.1 mm above the plate: closer than half a spacing (0.5 mm).
  const std::string m = error_of(with_line(kCenterLine, "center = [0.0, 0.0501]"));
  expect_located(m, kBodyLine, "body.jet");
  EXPECT_TRUE(contains(m, "overlaps target 'plate'"));
}

TEST_F(CaseReader, BodyCrossingTargetIsAnError) {
  // The plate passes through the middle of the jet.
  const std::string m = error_of(with_line(kCenterLine, "center = [0.0, 0.0]"));
  expect_located(m, kBodyLine, "body.jet");
  EXPECT_TRUE(contains(m, "overlaps target 'plate'"));
}

TEST_F(CaseReader, EmptyBodyIsAnError) {
  // A side of 0.5 mm holds no particle at h = 1 mm.
  const std::string m = error_of(with_line(kSizeLine, "size = [0.0005, 0.100]"));
  expect_located(m, kBodyLine, "body.jet");
  EXPECT_TRUE(contains(m, "empty"));
}

TEST_F(CaseReader, SetPathNotInSchemaIsAnError) {
  // A --set path outside the schema, or without "=", is an error naming the option.
  std::string m = error_of(kValid, {"fluid.colour=1"});
  EXPECT_TRUE(contains(m, "--set fluid.colour=1: 'fluid.colour'"));
  EXPECT_TRUE(contains(m, "the keys of [fluid] are: density"));
  m = error_of(kValid, {"mesh.size=1"});
  EXPECT_TRUE(contains(m, "--set mesh.size=1: 'mesh.size'"));
  m = error_of(kValid, {"fluid.spacing"});
  EXPECT_TRUE(contains(m, "--set fluid.spacing: "));
  EXPECT_TRUE(contains(m, "PATH=VALUE"));
}

TEST_F(CaseReader, SetMalformedValueIsAnError) {
  // A --set value that is not TOML.
  const std::string m = error_of(kValid, {"fluid.spacing=5e-4x"});
  EXPECT_TRUE(contains(m, "--set fluid.spacing=5e-4x: 'fluid.spacing'"));
  EXPECT_TRUE(contains(m, "not valid TOML"));
}

TEST_F(CaseReader, SetMissingBodyIsAnError) {
  // An array of tables is addressed by name; a wrong name lists the names there are.
  const std::string m = error_of(kValid, {"body.bird.velocity=[0,-100]"});
  EXPECT_TRUE(contains(m, "--set body.bird.velocity=[0,-100]: 'body.bird.velocity'"));
  EXPECT_TRUE(contains(m, "no body named 'bird'"));
  EXPECT_TRUE(contains(m, "jet"));
}

TEST_F(CaseReader, SetBadValueIsLocatedAtTheOption) {
  // A well-formed override whose value is invalid is reported at --set, not in the file.
  const std::string m = error_of(kValid, {"fluid.density=-1"});
  EXPECT_TRUE(contains(m, "--set fluid.density=-1: 'fluid.density'"));
}

TEST_F(CaseReader, DuplicateBodyNamesAreAnError) {
  // Two [[body]] named "jet": the second is reported, with the line of the first.
  const std::string text = std::string(kValid) +
                           "\n[[body]]\nname = \"jet\"\nshape = \"rectangle\"\n"
                           "center = [0.0, 0.2]\nsize = [0.01, 0.01]\n";
  const int second_name_line = 37;
  const std::string m = error_of(text);
  expect_located(m, second_name_line, "body.jet.name");
  EXPECT_TRUE(contains(m, fmt::format("the other at line {}", kBodyLine)));
}

TEST_F(CaseReader, ProbeOnMissingTargetIsAnError) {
  // A probe must name an existing target; the message lists the targets.
  const std::string m = error_of(with_line(kProbeTargetLine, "target = \"wall\""));
  expect_located(m, kProbeTargetLine, "probe.center.target");
  EXPECT_TRUE(contains(m, "the targets are: plate"));
}

TEST_F(CaseReader, UnknownWallConditionIsAnError) {
  // wall_condition takes one of three words; the message lists them.
  const std::string m = error_of(with_line(kWallLine, "wall_condition = \"sticky\""));
  expect_located(m, kWallLine, "fluid.wall_condition");
  EXPECT_TRUE(contains(m, "\"no_slip\", \"no_slip_nodal\" or \"free_slip\""));
}

TEST_F(CaseReader, UnknownLinearSolverIsAnError) {
  // linear_solver takes one of two words; the message, located at the --set option, lists them.
  const std::string m = error_of(jet_text(), {"solver.linear_solver=\"pardiso\""});
  EXPECT_TRUE(contains(m, "'solver.linear_solver'"));
  EXPECT_TRUE(contains(m, "\"umfpack\" or \"fgmres\""));
}

TEST_F(CaseReader, PspgSurfaceIsThePapersUnlessConservativeIsAsked) {
  // Where the PSPG term acts: by default in every element (the paper's); "conservative" leaves
  // it out at the free surface, and writes back as itself; another word is an error that lists
  // the two.
  EXPECT_EQ(resolve_case(read_case_string(kValid, "t", {})).fluid.pspg_surface,
            fluid::PspgSurface::paper);
  const CaseDef conservative =
      resolve_case(read_case_string(kValid, "t", {"solver.pspg_surface=\"conservative\""}));
  EXPECT_EQ(conservative.fluid.pspg_surface, fluid::PspgSurface::conservative);
  EXPECT_TRUE(contains(to_toml(conservative), "pspg_surface = \"conservative\""));
  const std::string m = error_of(jet_text(), {"solver.pspg_surface=\"none\""});
  EXPECT_TRUE(contains(m, "'solver.pspg_surface'"));
  EXPECT_TRUE(contains(m, "\"conservative\" or \"paper\""));
}

TEST_F(CaseReader, InvertedBoxIsAnError) {
  // An explicit domain box needs xmin < xmax and ymin < ymax.
  const std::string m = error_of(with_line(kBoxLine, "box = [[0.1, 0.0], [-0.1, 0.2]]"));
  expect_located(m, kBoxLine, "domain.box");
  EXPECT_TRUE(contains(m, "xmin < xmax"));
}

TEST_F(CaseReader, BodyOutsideBoxIsAnError) {
  // An explicit box that cuts through the jet (its top is at y = 0.101 m).
  const std::string m = error_of(with_line(kBoxLine, "box = [[-0.2, -0.1], [0.2, 0.1]]"));
  expect_located(m, kBodyLine, "body.jet");
  EXPECT_TRUE(contains(m, "outside the domain box"));
}

TEST_F(CaseReader, ProbeFarFromTargetIsAnError) {
  // 5 mm above the plate: farther than 2 spacings.
  const int at_line = kProbeTargetLine + 1;
  const std::string m = error_of(with_line(at_line, "at = [0.0, 0.005]"));
  expect_located(m, kProbeTargetLine - 2, "probe.center.at");
}

// kValid's probe as a front probe: `type` after its target, so that `at` is a line further down.
std::string front_probe(const std::string& at_line = "at = [0.0, 0.0]") {
  return test::with_line(with_line(kProbeTargetLine, "target = \"plate\"\ntype = \"front\""),
                         kProbeTargetLine + 2, at_line);
}

TEST_F(CaseReader, FrontProbeTakesAPoint) {
  // A front probe is read with its `at`, as a point probe, and has no times.
  const CaseDef def = resolve_case(read_case_string(front_probe("at = [0.01, 0.0]"), "t", {}));
  ASSERT_EQ(def.probes.size(), 1u);
  EXPECT_EQ(def.probes[0].type, "front");
  EXPECT_EQ(def.probes[0].at.x, 0.01);
  EXPECT_TRUE(def.probes[0].times.empty());
}

TEST_F(CaseReader, FrontProbeWithTimesIsAnError) {
  // `times` belongs to a line probe: located at the key, and the message says which type takes
  // which key.
  const int times_line = kProbeTargetLine + 2;
  const std::string m =
      error_of(test::with_line(front_probe(), times_line, "at = [0.0, 0.0]\ntimes = [0.001]"));
  expect_located(m, times_line + 1, "probe.center.times");
  EXPECT_TRUE(contains(m, "is not used by a front probe"));
  EXPECT_TRUE(contains(m, "a point or front probe takes `at`"));
}

TEST_F(CaseReader, FrontProbeWithoutAtIsAnError) {
  // `at` is required, as for a point probe.
  const std::string m =
      error_of(test::without_lines(front_probe(), kProbeTargetLine + 2, kProbeTargetLine + 2));
  EXPECT_TRUE(contains(m, "'probe.center.at'"));
  EXPECT_TRUE(contains(m, "is required but missing"));
}

TEST_F(CaseReader, FrontProbeFarFromTargetIsAnError) {
  // As a point probe: `at` within 2 spacings of the target.
  const std::string m = error_of(front_probe("at = [0.0, 0.005]"));
  expect_located(m, kProbeTargetLine - 2, "probe.center.at");
  EXPECT_TRUE(contains(m, "farther than 2 spacings"));
}

TEST_F(CaseReader, UnknownProbeTypeListsTheTypes) {
  // The message lists the three types.
  const std::string m =
      error_of(test::with_line(front_probe(), kProbeTargetLine + 1, "type = \"edge\""));
  expect_located(m, kProbeTargetLine + 1, "probe.center.type");
  EXPECT_TRUE(contains(m, "\"point\", \"line\" or \"front\""));
}

TEST_F(CaseReader, FrontProbeRoundTripsExactly) {
  // to_toml writes a front probe's type and `at`, and reads back the same probe.
  const CaseDef raw = read_case_string(front_probe("at = [0.030000000000000002, 1e-20]"), "t", {});
  for (const CaseDef& def : {raw, resolve_case(raw)}) {
    const std::string text = to_toml(def);
    SCOPED_TRACE(text);
    EXPECT_TRUE(contains(text, "type = \"front\""));
    EXPECT_FALSE(contains(text, "times ="));
    const CaseDef again = read_case_string(text, "<to_toml>", {});
    ASSERT_EQ(again.probes.size(), 1u);
    EXPECT_EQ(again.probes[0].type, "front");
    EXPECT_EQ(again.probes[0].at.x, def.probes[0].at.x);
    EXPECT_EQ(again.probes[0].at.y, def.probes[0].at.y);
  }
}

TEST_F(CaseReader, MissingFileIsAnError) {
  // A case file that does not exist is bad input, named in the message.
  path_ = dir_ / "no_such_case.toml";
  try {
    read_case_file(path_, {});
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), path_.string()));
  }
}

TEST_F(CaseReader, StillAutoWithoutMotionIsAnError) {
  // dt = "auto" needs a moving body.
  const std::string m = error_of(kValid, {"body.jet.velocity=[0, 0]"});
  EXPECT_TRUE(contains(m, "'fluid.scaling_velocity'"));
  const std::string m2 = error_of(kValid, {"body.jet.velocity=[0, 0]", "fluid.scaling_velocity=1"});
  EXPECT_TRUE(contains(m2, "'time.dt'"));
}

// ---- Good input ----

TEST_F(CaseReader, JetCaseResolves) {
  // Reference: dt = h/(3 u0) (Cerquaglia et al. 2017, sec. 3) with h = 1 mm, u0 = 10 m/s;
  // end = (gap + 1.2 H)/u0 with the 1 mm clearance and H = 0.1 m. Tolerance: round-off, 1e-12.
  const CaseDef def = resolve_case(read_case_string(jet_text(), "jet_plate.toml", {}));
  EXPECT_EQ(def.name, "jet_plate");
  EXPECT_LT(rel_diff(*def.time.dt, 1.0e-3 / 30.0), 1e-12);
  EXPECT_LT(rel_diff(*def.time.end, (0.001 + 1.2 * 0.1) / 10.0), 1e-12);
  EXPECT_EQ(def.fluid.scaling_velocity, 10.0);
  EXPECT_FALSE(def.scaling_velocity_auto);
  EXPECT_FALSE(def.domain_auto);
  // The bounding box [-0.1, 0.1] x [0, 0.101] m, grown by its width 0.2 m on each side.
  EXPECT_LT(rel_diff(def.fluid.domain.lo.x, -0.3), 1e-12);
  EXPECT_LT(rel_diff(def.fluid.domain.hi.y, 0.301), 1e-12);
  ASSERT_EQ(def.targets.size(), 1u);
  EXPECT_EQ(def.targets[0].as<structure::RigidPlateDef>().node_spacing, 1.0e-3);
  ASSERT_EQ(def.probes.size(), 2u);
  EXPECT_EQ(def.probes[1].type, "line");
  EXPECT_EQ(def.probes[1].times, std::vector<double>{0.0051});
  EXPECT_EQ(def.fluid.wall_condition, fluid::WallCondition::no_slip);
  EXPECT_EQ(def.output.vtk_interval, 5.0e-4);
}

TEST_F(CaseReader, DefaultCaseFileMatchesCompiledIn) {
  // cases/bird_leading_edge.toml, read from the source tree, is the compiled-in default case.
  const CaseDef from_file =
      read_case_file(fs::path(GANNET_SOURCE_DIR) / "cases" / "bird_leading_edge.toml", {});
  EXPECT_EQ(from_file.name, "bird_leading_edge");
  EXPECT_TRUE(from_file.output.render);
  const CaseDef built_in = read_case_string(kDefaultCaseText, "<default>", {});
  EXPECT_EQ(to_toml(from_file).substr(to_toml(from_file).find('\n')),
            to_toml(built_in).substr(to_toml(built_in).find('\n')));
}

TEST_F(CaseReader, TheResolvedCaseRecordsTheVersionCommitAndOverrides) {
  const std::vector<std::string> overrides{"body.jet.velocity=[0,-100]", "time.end=0.002"};
  const CaseDef def = resolve_case(read_case_string(jet_text(), "jet_plate.toml", overrides));
  EXPECT_EQ(def.overrides, overrides);
  const std::string comment = provenance_comment(def);
  EXPECT_EQ(comment.rfind("# Run by gannet ", 0), 0u) << comment;
  EXPECT_NE(comment.find(", commit "), std::string::npos) << comment;
  EXPECT_NE(comment.find("\n# --set body.jet.velocity=[0,-100]\n# --set time.end=0.002\n"),
            std::string::npos)
      << comment;
  // Comments: case.resolved.toml still reads back as the same case.
  const CaseDef back = read_case_string(comment + to_toml(def), "case.resolved.toml", {});
  EXPECT_EQ(to_toml(back).substr(to_toml(back).find('\n')),
            to_toml(def).substr(to_toml(def).find('\n')));
}

TEST_F(CaseReader, VelocityOverrideChangesDtAndEnd) {
  // At 100 m/s: dt = h/(3*100), end = (0.001 + 0.12)/100 (same references as above).
  const CaseDef def =
      resolve_case(read_case_string(jet_text(), "jet_plate.toml", {"body.jet.velocity=[0,-100]"}));
  EXPECT_LT(rel_diff(*def.time.dt, 1.0e-3 / 300.0), 1e-12);
  EXPECT_LT(rel_diff(*def.time.end, (0.001 + 1.2 * 0.1) / 100.0), 1e-12);
  EXPECT_EQ(def.fluid.scaling_velocity, 100.0);
}

TEST_F(CaseReader, OverridesAddKeysAndApplyInOrder) {
  // time.end is absent from this file ([time] has no end) and is set by --set; the last wins.
  const std::string text = with_line(kEndLine, "");
  const CaseDef def = resolve_case(read_case_file(
      write(text),
      {"time.end=0.5", "time.end=0.02", "fluid.spacing=5e-4", "probe.center.at=[0.0, 0.0]"}));
  EXPECT_EQ(*def.time.end, 0.02);
  EXPECT_EQ(def.fluid.spacing, 5e-4);
  // A table absent from the file: [output] takes its values from --set.
  const CaseDef def2 = read_case_file(write(kValid), {"output.vtk_interval=1e-3"});
  EXPECT_EQ(def2.output.vtk_interval, 1e-3);
}

TEST_F(CaseReader, IntegersAreAcceptedForFloats) {
  // TOML integers where floats are expected, in the file and in --set.
  std::string text = with_line(kDensityLine, "density = 1000");
  const CaseDef def = read_case_file(write(text), {"fluid.gravity=[0, -10]", "time.dt=1"});
  EXPECT_EQ(def.fluid.density, 1000.0);
  EXPECT_EQ(def.fluid.gravity.y, -10.0);
  EXPECT_EQ(*def.time.dt, 1.0);
}

TEST_F(CaseReader, NameDefaultsToFileStem) {
  // Without [case] name, a file case is named by its stem, a text case "default".
  const std::string text = with_line(3, "");
  EXPECT_EQ(read_case_file(write(text, "my_jet.toml"), {}).name, "my_jet");
  EXPECT_EQ(read_case_string(text, "<text>", {}).name, "default");
}

/// A target's keys as its registration writes them.
std::string target_text(const TargetDef& t) {
  TomlWriter w;
  find_target_type(t.type)->write(t.def, w);
  return w.text();
}

void expect_same(const CaseDef& a, const CaseDef& b) {
  auto same_vec = [](Vec2 u, Vec2 v) { return u.x == v.x && u.y == v.y; };
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.description, b.description);
  const fluid::FluidDef &f = a.fluid, &g = b.fluid;
  EXPECT_EQ(f.density, g.density);
  EXPECT_EQ(f.viscosity, g.viscosity);
  EXPECT_TRUE(same_vec(f.gravity, g.gravity));
  EXPECT_EQ(f.spacing, g.spacing);
  EXPECT_EQ(f.alpha, g.alpha);
  EXPECT_EQ(f.omega, g.omega);
  EXPECT_EQ(f.gamma, g.gamma);
  EXPECT_EQ(f.contact_distance, g.contact_distance);
  EXPECT_EQ(f.initial_contact_distance, g.initial_contact_distance);
  EXPECT_EQ(f.mass_correction, g.mass_correction);
  EXPECT_EQ(a.scaling_velocity_auto, b.scaling_velocity_auto);
  EXPECT_EQ(f.scaling_velocity, g.scaling_velocity);
  EXPECT_EQ(f.wall_condition, g.wall_condition);
  EXPECT_EQ(f.picard_tolerance, g.picard_tolerance);
  EXPECT_EQ(f.picard_max_iterations, g.picard_max_iterations);
  EXPECT_EQ(f.linear_solver, g.linear_solver);
  EXPECT_EQ(a.domain_auto, b.domain_auto);
  if (!a.domain_auto) {
    EXPECT_TRUE(same_vec(f.domain.lo, g.domain.lo) && same_vec(f.domain.hi, g.domain.hi));
  }
  EXPECT_EQ(a.time.dt, b.time.dt);
  EXPECT_EQ(a.time.end, b.time.end);
  EXPECT_EQ(a.time.max_retries, b.time.max_retries);
  EXPECT_EQ(a.time.hold_steps, b.time.hold_steps);
  EXPECT_EQ(a.coupling.scheme, b.coupling.scheme);
  EXPECT_EQ(a.output.vtk_interval, b.output.vtk_interval);
  EXPECT_EQ(a.output.progress, b.output.progress);
  ASSERT_EQ(a.bodies.size(), b.bodies.size());
  for (std::size_t i = 0; i < a.bodies.size(); ++i) {
    EXPECT_EQ(a.bodies[i].name, b.bodies[i].name);
    EXPECT_EQ(a.bodies[i].shape, b.bodies[i].shape);
    EXPECT_TRUE(same_vec(a.bodies[i].center, b.bodies[i].center));
    EXPECT_TRUE(same_vec(a.bodies[i].size, b.bodies[i].size));
    EXPECT_TRUE(same_vec(a.bodies[i].velocity, b.bodies[i].velocity));
  }
  ASSERT_EQ(a.targets.size(), b.targets.size());
  for (std::size_t i = 0; i < a.targets.size(); ++i) {
    EXPECT_EQ(a.targets[i].name, b.targets[i].name);
    EXPECT_EQ(a.targets[i].type, b.targets[i].type);
    // Every field of the type's definition, as its registration writes it (shortest round-trip
    // numbers, so equal text is equal values).
    EXPECT_EQ(target_text(a.targets[i]), target_text(b.targets[i]));
  }
  ASSERT_EQ(a.probes.size(), b.probes.size());
  for (std::size_t i = 0; i < a.probes.size(); ++i) {
    EXPECT_EQ(a.probes[i].name, b.probes[i].name);
    EXPECT_EQ(a.probes[i].type, b.probes[i].type);
    EXPECT_EQ(a.probes[i].target, b.probes[i].target);
    EXPECT_TRUE(same_vec(a.probes[i].at, b.probes[i].at));
    EXPECT_EQ(a.probes[i].times, b.probes[i].times);
  }
}

TEST_F(CaseReader, ToTomlRoundTripsExactly) {
  // Exact equality of every double: to_toml writes the shortest form that reads back the same.
  const std::vector<std::string> awkward = {"case.name=\"a \\\"quoted\\\" name\\twith a tab\"",
                                            "fluid.viscosity=1.2345678901234567e-3",
                                            "fluid.gravity=[0.1, -9.80665]",
                                            "fluid.spacing=0.30000000000000004e-3",
                                            "fluid.wall_condition=\"free_slip\"",
                                            "solver.linear_solver=\"fgmres\"",
                                            "body.jet.center=[1e-20, 0.05100000000000001]",
                                            "output.progress=false",
                                            "target.plate.node_spacing=7e-4"};
  const CaseDef raw = read_case_string(jet_text(), "jet_plate.toml", awkward);
  const CaseDef resolved = resolve_case(raw);
  for (const CaseDef* def : {&raw, &resolved}) {
    const std::string text = to_toml(*def);
    SCOPED_TRACE(text);
    expect_same(read_case_string(text, "<to_toml>", {}), *def);
  }
  EXPECT_EQ(raw.name, "a \"quoted\" name\twith a tab");
  EXPECT_FALSE(raw.description.empty());  // the default case's description survives the trip
}

TEST_F(CaseReader, ToTomlRoundTripsLeadingEdge) {
  // The rigid_leading_edge keys (nose, degree, straight, node_spacing) read back exactly.
  const CaseDef raw =
      read_case_file(fs::path(GANNET_SOURCE_DIR) / "cases" / "bird_leading_edge.toml",
                     {"target.edge.nose=[[-0.04000000000000001, -0.1], [1e-20, 0.1], [0.04, -0.1]]",
                      "target.edge.node_spacing=7e-3"});
  const CaseDef resolved = resolve_case(raw);
  for (const CaseDef* def : {&raw, &resolved}) {
    const std::string text = to_toml(*def);
    SCOPED_TRACE(text);
    EXPECT_TRUE(contains(text, "type = \"rigid_leading_edge\""));
    EXPECT_TRUE(contains(text, "degree = 2"));
    expect_same(read_case_string(text, "<to_toml>", {}), *def);
  }
}

// A leading-edge case; the bad ones below replace one of its lines.
const char* const kEdge = R"(# line 1
[fluid]
spacing = 6.0e-3

[[body]]
name = "bird"
shape = "bird_hemi"
tip = [0.0, 0.015]
radius = 0.06
length = 0.18
velocity = [0.0, -100.0]

[[target]]
name = "edge"
type = "rigid_leading_edge"
nose = [[-0.040, -0.100], [0.0, 0.100], [0.040, -0.100]]
degree = 2
straight = [[0.0, -0.300]]

[[probe]]
name = "apex"
target = "edge"
at = [0.0, 0.0]
)";
constexpr int kEdgeTipLine = 8, kEdgeTargetLine = 13, kEdgeNoseLine = 16, kEdgeDegreeLine = 17,
              kEdgeStraightLine = 18, kEdgeAtLine = 23, kEdgeProbeLine = 20;

std::string edge_with_line(int n, const std::string& text) {
  return test::with_line(kEdge, n, text);
}

TEST_F(CaseReader, LeadingEdgeCaseReadsAndResolves) {
  // cases/bird_leading_edge.toml: the pseudo leading edge of docs/validation.md, in m; dt = h/(3
  // u0) with h = 6 mm, u0 = 100 m/s; the explicit end 4 ms. Tolerance: round-off, 1e-12.
  const CaseDef def = resolve_case(
      read_case_file(fs::path(GANNET_SOURCE_DIR) / "cases" / "bird_leading_edge.toml", {}));
  ASSERT_EQ(def.targets.size(), 1u);
  const TargetDef& t = def.targets[0];
  EXPECT_EQ(t.name, "edge");
  EXPECT_EQ(t.type, "rigid_leading_edge");
  const auto& edge = t.as<structure::RigidLeadingEdgeDef>();
  EXPECT_EQ(edge.degree, 2);
  ASSERT_EQ(edge.nose_control_points.size(), 3u);
  EXPECT_EQ(edge.nose_control_points[0].x, -0.040);
  EXPECT_EQ(edge.nose_control_points[1].y, 0.100);
  EXPECT_EQ(edge.nose_control_points[2].x, 0.040);
  ASSERT_EQ(edge.straight_points.size(), 1u);
  EXPECT_EQ(edge.straight_points[0].y, -0.300);
  EXPECT_EQ(edge.node_spacing, 6.0e-3);
  EXPECT_LT(rel_diff(*def.time.dt, 6.0e-3 / 300.0), 1e-12);
  EXPECT_EQ(*def.time.end, 0.004);
  // The auto domain holds the whole outline, down to D = (0, -0.3) m.
  EXPECT_LT(def.fluid.domain.lo.y, -0.3);
  ASSERT_EQ(def.probes.size(), 1u);
  EXPECT_EQ(def.probes[0].target, "edge");
  // The off-axis variant resolves too, with its bird 20 mm sideways.
  const CaseDef offset = resolve_case(
      read_case_file(fs::path(GANNET_SOURCE_DIR) / "cases" / "bird_leading_edge_offset.toml", {}));
  EXPECT_EQ(offset.bodies[0].tip.x, 0.02);
}

TEST_F(CaseReader, LeadingEdgeAutoEndUsesTheOutline) {
  // end = "auto": (gap + 1.2 L)/u0, the gap 15 mm from the tip to the apex (the outline's
  // nearest node, the apex being a wall node). Tolerance: 1e-9 relative.
  const CaseDef def = resolve_case(read_case_string(kEdge, "<edge>", {}));
  EXPECT_LT(rel_diff(*def.time.end, (0.015 + 1.2 * 0.18) / 100.0), 1e-9);
}

TEST_F(CaseReader, LeadingEdgeTwoPointNoseIsAnError) {
  // A quadratic B-spline needs 3 control points.
  const std::string m =
      error_of(edge_with_line(kEdgeNoseLine, "nose = [[-0.040, -0.100], [0.040, -0.100]]"));
  expect_located(m, kEdgeNoseLine, "target.edge.nose");
  EXPECT_TRUE(contains(m, "degree + 1 = 3"));
}

TEST_F(CaseReader, LeadingEdgeBadPointIsAnError) {
  // Each point is a 2-array of numbers; the error points at the offending point.
  const std::string m =
      error_of(edge_with_line(kEdgeStraightLine, "straight = [[0.0, -0.300, 1.0]]"));
  expect_located(m, kEdgeStraightLine, "target.edge.straight");
  EXPECT_TRUE(contains(m, "point 1 must be an array of 2 numbers"));
  const std::string n =
      error_of(edge_with_line(kEdgeNoseLine, "nose = [[-0.04, -0.1], \"B\", [0.04, -0.1]]"));
  expect_located(n, kEdgeNoseLine, "target.edge.nose");
}

TEST_F(CaseReader, LeadingEdgeDegreeZeroIsAnError) {
  const std::string m = error_of(edge_with_line(kEdgeDegreeLine, "degree = 0"));
  expect_located(m, kEdgeDegreeLine, "target.edge.degree");
}

TEST_F(CaseReader, LeadingEdgeWithoutApexIsAnError) {
  // A straight nose has no point with a horizontal tangent: the leading edge's check() names
  // the field, and the reader puts it at the nose's line.
  const std::string m = error_of(
      edge_with_line(kEdgeNoseLine, "nose = [[-0.040, -0.100], [0.0, -0.050], [0.040, 0.0]]"));
  expect_located(m, kEdgeNoseLine, "target.edge.nose");
  EXPECT_TRUE(contains(m, "no apex"));
}

TEST_F(CaseReader, LeadingEdgeTinyNodeSpacingIsAnError) {
  // Below 2 b2_linearSlop at Box2D's scale: an InputError at node_spacing's line, the one after
  // straight's.
  const std::string m = error_of(
      edge_with_line(kEdgeStraightLine, "straight = [[0.0, -0.300]]\nnode_spacing = 1e-9"));
  expect_located(m, kEdgeStraightLine + 1, "target.edge.node_spacing");
}

TEST_F(CaseReader, LeadingEdgeKeysOfAPlateAreAnError) {
  const std::string m = error_of(edge_with_line(kEdgeDegreeLine, "start = [0.0, 0.0]"));
  expect_located(m, kEdgeDegreeLine, "target.edge.start");
}

TEST_F(CaseReader, LeadingEdgeProbeFarFromOutlineIsAnError) {
  // 30 mm off the apex: farther than 2 spacings (12 mm) from every wall segment.
  const std::string m = error_of(edge_with_line(kEdgeAtLine, "at = [0.0, 0.030]"));
  expect_located(m, kEdgeProbeLine, "probe.apex.at");
  // On the flank, 1 mm off it: accepted.
  EXPECT_NO_THROW(resolve_case(
      read_case_string(edge_with_line(kEdgeAtLine, "at = [0.02, -0.024]"), "<edge>", {})));
}

TEST_F(CaseReader, BodyOverlappingLeadingEdgeIsAnError) {
  // The tip 2 mm below the apex: the bird crosses the outline.
  const std::string m = error_of(edge_with_line(kEdgeTipLine, "tip = [0.0, -0.002]"));
  expect_located(m, 5, "body.bird");
  EXPECT_TRUE(contains(m, "overlaps target 'edge'"));
  // Wholly inside the outline: also an overlap.
  const std::string n = error_of(
      kEdge, {"body.bird.tip=[0.0, -0.100]", "body.bird.radius=0.006", "body.bird.length=0.018"});
  EXPECT_TRUE(contains(n, "overlaps target 'edge'"));
}

TEST_F(CaseReader, ResolveIsIdempotent) {
  // Resolving a resolved case changes nothing.
  const CaseDef once = resolve_case(read_case_string(jet_text(), "jet_plate.toml", {}));
  expect_same(resolve_case(once), once);
}

}  // namespace
}  // namespace gannet::cases
