// Tests of the moving targets in case files: [[target]] type = "rigid_body" and
// "elastic_beam" with their [[target.monitor]] tables. Valid cases build a Simulation with the
// right target and round-trip through to_toml; each bad input is an InputError naming the file,
// the line and the dotted key; `gannet run` writes the targets' report keys into history.csv.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "cases/case_reader.hpp"
#include "cases/scenario.hpp"
#include "structure/elastic_beam.hpp"
#include "structure/rigid_body.hpp"
#include "support/case_errors.hpp"

namespace gannet::cases {
namespace {

namespace fs = std::filesystem;

// A water jet on a hinged flap; the bad cases replace one of its lines, so line numbers are known.
const char* const kFlap = R"(# line 1
[fluid]
spacing = 2.0e-3
gravity = [0.0, -9.81]

[coupling]
scheme = "implicit"

[[body]]
name = "jet"
shape = "rectangle"
center = [0.0, 0.03]
size = [0.02, 0.04]
velocity = [0.0, -10.0]

[[target]]
name = "flap"
type = "rigid_body"
mount = "hinged"
shape = "rectangle"
center = [0.0, -0.005]
size = [0.1, 0.01]
density = 2700.0
hinge = [-0.05, -0.005]
rotational_stiffness = 1.0e4

[[target.monitor]]
name = "tip"
at = [0.05, -0.005]
)";
constexpr int kSchemeLine = 7, kMountLine = 19, kSizeLine = 22, kDensityLine = 23, kHingeLine = 24,
              kStiffnessLine = 25, kMonitorNameLine = 28, kMonitorAtLine = 29;

// A water jet on a clamped beam.
const char* const kBeam = R"(# line 1
[fluid]
spacing = 2.0e-3

[coupling]
scheme = "iqn_ils"

[[body]]
name = "jet"
shape = "rectangle"
center = [0.0, 0.03]
size = [0.02, 0.04]
velocity = [0.0, -10.0]

[[target]]
name = "panel"
type = "elastic_beam"
start = [-0.1, -0.002]
end = [0.1, -0.002]
thickness = 0.004
density = 2700.0
youngs_modulus = 69.0e9
poisson_ratio = 0.3
plane_strain = true
elements = 10
start_condition = "clamped"
end_condition = "clamped"
rayleigh_beta = 1.0e-5

[[target.monitor]]
name = "center"
at = [0.0, -0.002]
)";
constexpr int kBeamStartLine = 18, kThicknessLine = 20, kPoissonLine = 23, kElementsLine = 25,
              kEndConditionLine = 27;

using test::contains;
using test::with_line;

class CaseTargets : public test::TempDirTest {
 protected:
  CaseDef read(const std::string& text) {
    return resolve_case(read_case_file(path_ = write(text), {}));
  }

  /// The message of the InputError that reading and resolving `text` throws ("" if none).
  std::string error_of(const std::string& text) { return test::case_error(path_ = write(text)); }

  /// Checks that reading `text` fails at `line` of the file, naming `key` and `part`.
  void expect_error(const std::string& text, int line, const std::string& key,
                    const std::string& part) {
    const std::string m = error_of(text);
    EXPECT_TRUE(test::located(m, path_, line, key));
    EXPECT_TRUE(contains(m, part));
  }

  fs::path path_;
};

// ---- Valid cases ----

TEST_F(CaseTargets, RigidBodyCaseBuildsAHingedFlap) {
  const CaseDef def = read(kFlap);
  ASSERT_EQ(def.targets.size(), 1u);
  const TargetDef& t = def.targets[0];
  EXPECT_EQ(t.type, "rigid_body");
  const auto& body = t.as<structure::RigidBodyDef>();
  EXPECT_EQ(body.mount, "hinged");
  EXPECT_EQ(body.gravity.y, -9.81);  // the default: the fluid's gravity
  ASSERT_EQ(body.monitors.size(), 1u);
  EXPECT_EQ(body.monitors[0].name, "tip");

  const auto sim = build_simulation(def);
  ASSERT_EQ(sim->targets().size(), 1u);
  const auto* flap = dynamic_cast<const structure::RigidBody*>(sim->targets()[0].get());
  ASSERT_NE(flap, nullptr) << "the target is not a structure::RigidBody";
  // 2700 kg/m^3 x 0.1 m x 0.01 m = 2.7 kg/m, exactly up to rounding.
  EXPECT_NEAR(flap->mass(), 2.7, 1e-12 * 2.7);
  std::vector<std::string> keys;
  for (const auto& r : flap->report()) keys.push_back(r.key);
  EXPECT_EQ(keys,
            (std::vector<std::string>{"fx", "fy", "angle", "tip.ux", "tip.uy", "kinetic_energy"}));
}

TEST_F(CaseTargets, ElasticBeamCaseBuildsAClampedBeam) {
  const CaseDef def = read(kBeam);
  const TargetDef& t = def.targets.at(0);
  EXPECT_EQ(t.type, "elastic_beam");
  const auto sim = build_simulation(def);
  const auto* beam = dynamic_cast<const structure::ElasticBeam*>(sim->targets().at(0).get());
  ASSERT_NE(beam, nullptr) << "the target is not a structure::ElasticBeam";
  EXPECT_EQ(beam->def().start_condition, structure::BeamEnd::clamped);
  EXPECT_EQ(beam->def().end_condition, structure::BeamEnd::clamped);
  EXPECT_EQ(beam->def().elements, 10);
  EXPECT_TRUE(beam->def().plane_strain);
  EXPECT_EQ(beam->def().node_spacing, 2.0e-3);  // default: the fluid spacing
  EXPECT_EQ(beam->def().gravity.y, 0.0);        // default: the fluid's gravity, none here
  // EI = E/(1 - nu^2) t^3/12 in plane strain.
  const double ei = 69.0e9 / (1.0 - 0.09) * std::pow(0.004, 3) / 12.0;
  EXPECT_NEAR(beam->bending_stiffness(), ei, 1e-12 * ei);
  EXPECT_DOUBLE_EQ(beam->length(), 0.2);
}

/// to_toml without its first line, which names the source.
std::string body_of(const CaseDef& def) {
  const std::string s = to_toml(def);
  return s.substr(s.find('\n'));
}

TEST_F(CaseTargets, ToTomlRoundTripsMovingTargets) {
  for (const char* text : {kFlap, kBeam}) {
    const CaseDef def = read(text);
    const CaseDef back = resolve_case(read_case_string(to_toml(def), "<resolved>", {}));
    EXPECT_EQ(body_of(back), body_of(def));
  }
  // A springs mount and a polygon too.
  const std::string springs = with_line(
      with_line(
          with_line(with_line(kFlap, kMountLine, "mount = \"springs\""), kHingeLine, "ky = 1.0e5"),
          kStiffnessLine, "lock_x = true"),
      kSizeLine, "size = [0.1, 0.01]");
  const CaseDef def = read(springs);
  EXPECT_EQ(def.targets[0].as<structure::RigidBodyDef>().mount, "springs");
  EXPECT_EQ(body_of(resolve_case(read_case_string(to_toml(def), "<resolved>", {}))), body_of(def));
  EXPECT_NO_THROW(build_simulation(def));
}

// ---- Bad input: the key and the line ----

TEST_F(CaseTargets, OneWayWithAMovingTargetIsAnError) {
  expect_error(with_line(kFlap, kSchemeLine, "scheme = \"one_way\""), kSchemeLine,
               "coupling.scheme", "a moving target needs explicit, implicit or iqn_ils");
}

TEST_F(CaseTargets, UnknownMountIsAnError) {
  expect_error(with_line(kFlap, kMountLine, "mount = \"glued\""), kMountLine, "target.flap.mount",
               "\"hinged\", \"springs\" or \"free\"");
}

TEST_F(CaseTargets, NegativeStiffnessIsAnError) {
  expect_error(with_line(kFlap, kStiffnessLine, "rotational_stiffness = -1.0"), kStiffnessLine,
               "target.flap.rotational_stiffness", "a number >= 0");
}

TEST_F(CaseTargets, WrongTypeIsAnError) {
  expect_error(with_line(kFlap, kDensityLine, "density = \"heavy\""), kDensityLine,
               "target.flap.density", "a positive number");
}

TEST_F(CaseTargets, KeyOfAnotherMountIsAnError) {
  expect_error(with_line(kFlap, kStiffnessLine, "kx = 1.0e5"), kStiffnessLine, "target.flap.kx",
               "is not used by a rigid_body of mount \"hinged\"");
}

TEST_F(CaseTargets, KeyOfAnotherTypeIsAnError) {
  expect_error(with_line(kFlap, kStiffnessLine, "thickness = 0.01"), kStiffnessLine,
               "target.flap.thickness", "is not used by a rigid_body target");
  expect_error(with_line(kBeam, kElementsLine, "hinge = [0.0, 0.0]"), kElementsLine,
               "target.panel.hinge", "is not used by a elastic_beam target");
}

TEST_F(CaseTargets, MissingHingeIsAnError) {
  // Reported at the [[target]] header, line 16.
  expect_error(with_line(kFlap, kHingeLine, ""), 16, "target.flap.hinge", "is required");
}

TEST_F(CaseTargets, DuplicateMonitorNamesAreAnError) {
  const std::string text =
      std::string(kFlap) + "\n[[target.monitor]]\nname = \"tip\"\nat = [0.0, 0.0]\n";
  expect_error(text, 32, "target.flap.monitor.tip.name", "names two monitors");
}

TEST_F(CaseTargets, BadMonitorIsAnError) {
  expect_error(with_line(kFlap, kMonitorAtLine, "at = 0.05"), kMonitorAtLine,
               "target.flap.monitor.tip.at", "an array of 2 numbers");
  expect_error(with_line(kFlap, kMonitorNameLine, "name = \"a.b\""), kMonitorNameLine,
               "target.flap.monitor[0].name", "letters, digits, '_' or '-'");
  expect_error(with_line(kFlap, kMonitorAtLine, "where = [0.0, 0.0]"), kMonitorAtLine, "where",
               "unknown key 'where'");
}

TEST_F(CaseTargets, BeamValuesOutOfRangeAreErrors) {
  expect_error(with_line(kBeam, kPoissonLine, "poisson_ratio = 0.5"), kPoissonLine,
               "target.panel.poisson_ratio", "(-1, 0.5)");
  expect_error(with_line(kBeam, kThicknessLine, "thickness = 0.5"), kThicknessLine,
               "target.panel.thickness", "below the beam's length");
  expect_error(with_line(kBeam, kElementsLine, "elements = 0"), kElementsLine,
               "target.panel.elements", "an integer >= 1");
  expect_error(with_line(kBeam, kEndConditionLine, "end_condition = \"welded\""), kEndConditionLine,
               "target.panel.end_condition", "\"clamped\", \"pinned\" or \"free\"");
  expect_error(with_line(kBeam, kBeamStartLine, "start = [0.1, -0.002]"), 19, "target.panel.end",
               "the same point as start");
}

TEST_F(CaseTargets, SelfCrossingPolygonIsAnErrorAtOutline) {
  const std::string text =
      with_line(with_line(with_line(kFlap, 20, "shape = \"polygon\""), 21,
                          "outline = [[-0.05, 0.0], [0.05, -0.01], [0.05, 0.0], [-0.05, -0.01]]"),
                kSizeLine, "");
  expect_error(text, 21, "target.flap.outline", "crosses itself");
}

// ---- history.csv: gannet run writes every report key ----

TEST_F(CaseTargets, RunWritesTheRigidBodyColumns) {
  const fs::path file = write(kFlap);
  const fs::path out = dir_ / "out", log = dir_ / "gannet.log";
  // dt = h/(3 u0) = 66.7 us: 5 steps.
  const test::CommandResult r = test::run_shell(
      fmt::format("'{}' run '{}' --set time.end=3.3e-4 --set output.progress=false --out '{}'",
                  GANNET_BINARY, file.string(), out.string()),
      log);
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string history = test::read_text(out / "history.csv");
  const std::string header = history.substr(0, history.find('\n'));
  for (const char* column : {",flap.fx,", ",flap.fy,", ",flap.angle,", ",flap.tip.ux,",
                             ",flap.tip.uy,", ",flap.kinetic_energy,"})
    EXPECT_TRUE(contains(header, column));
  // And case.resolved.toml reads back.
  EXPECT_NO_THROW(resolve_case(read_case_file(out / "case.resolved.toml", {})));
}

}  // namespace
}  // namespace gannet::cases
