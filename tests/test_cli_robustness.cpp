// The gannet program against what shared machines and clusters feed it: typos that used to run
// for ever or allocate until killed (each must end within 10 s with exit 2), input that used to
// run into nonsense or an internal error, a full disk and a missing Xvfb (exit 4), damaged
// frames for render, and an output folder that holds an older run. One test per defect of the
// issue "Runs that survive"; every refusal runs under `timeout 10` and every short run under
// `timeout 120` (room for the ASan build), so a hang fails the test (timeout's exit 124) instead
// of stalling the suite.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "support/support.hpp"

namespace {

namespace fs = std::filesystem;
using gannet::test::contains;
using gannet::test::read_text;
using Result = gannet::test::CommandResult;

const std::string kCases = std::string(GANNET_SOURCE_DIR) + "/cases/";

class Robustness : public gannet::test::TempDirTest {
 protected:
  /// `gannet ARGS` in the test's folder, stopped after `seconds`.
  Result gannet(const std::string& args, const std::string& log = "gannet.log",
                int seconds = 120) const {
    return gannet::test::run_shell(
        fmt::format("cd '{}' && timeout {} '{}' {}", dir_.string(), seconds, GANNET_BINARY, args),
        dir_ / log);
  }
  /// Expects exit 2 within 10 s, the message holding each of `parts`.
  void expect_refused(const std::string& args, const std::vector<std::string>& parts) const {
    const Result r = gannet(args, "refused.log", 10);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.output;
    for (const std::string& p : parts) EXPECT_TRUE(contains(r.output, p)) << args;
  }
};

// ---- 2. No hang, no crash, bounded memory ----

TEST_F(Robustness, HangsOfTheIssueEndWithin10SecondsWithExit2) {
  const std::string jet = "run '" + kCases + "jet_plate.toml' ";
  expect_refused(jet + "--set output.vtk_interval=1e-20", {"output.vtk_interval", "frames"});
  expect_refused(jet + "--set output.vtk_interval=1e-300", {"output.vtk_interval", "frames"});
  expect_refused(jet + "--set 'body.jet.velocity=[0.0,-1e-300]'",
                 {"time.end", "simulated time", "speed"});
  expect_refused(jet + "--set fluid.spacing=1e-300", {"node_spacing", "wall nodes"});
  expect_refused(jet + "--set time.max_retries=1000000", {"time.max_retries", "at most 30"});
  expect_refused(jet + "--set time.end=1e308", {"time.end", "1e+308"});
  expect_refused(jet + "--set 'body.jet.center=[1e308, 0.051]'", {"domain.box", "spans"});
}

TEST_F(Robustness, ARunThatCannotFitIsRefusedWithTheEstimateAndTheMachinesMemory) {
  // The size is estimated before anything is allocated: 1e9 beam elements and the jet at
  // h = 1.4 um (1e9 particles) used to grow to 14.6 GB or end in std::bad_alloc.
  expect_refused("run '" + kCases + "bird_panel.toml' --set target.panel.elements=1000000000",
                 {"target.panel.elements", "100000"});
  expect_refused(
      "run '" + kCases + "bird_panel.toml' --set target.panel.elements=50000",
      {"target.panel", "dense IDA Jacobian", "available on this machine", "--allow-large"});
  expect_refused("run '" + kCases + "jet_plate.toml' --set fluid.spacing=1.4e-6",
                 {"fluid.spacing", "particles", "TB of memory", "available on this machine"});
}

TEST_F(Robustness, AllowLargeRunsWhatTheSizeCheckRefusesAndAFrameAtEveryStepEnds) {
  // --allow-large lets a frame interval far under the step through: a frame at every step
  // (the schedule no longer adds 1e-20 to 1e-3 for ever), 4 steps, 5 frames.
  const Result r = gannet("run '" + kCases +
                          "jet_plate.toml' --set output.vtk_interval=1e-20 --set time.end=1.3e-4 "
                          "--set output.progress=false --allow-large --out run");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir_ / "run" / "vtk" / "fluid_000004.vtu"));
  EXPECT_FALSE(fs::exists(dir_ / "run" / "vtk" / "fluid_000005.vtu"));
}

// ---- 3. Silent nonsense and wrong exit codes ----

/// A jet with a second body and a second plate, each placed by the test.
std::string two_of_each(const std::string& second_body, const std::string& second_plate) {
  return fmt::format(R"([fluid]
spacing = 1.0e-3
[[body]]
name = "a"
shape = "rectangle"
center = [0.0, 0.051]
size = [0.02, 0.1]
velocity = [0.0, -10.0]
[[body]]
name = "b"
shape = "rectangle"
center = {}
size = [0.02, 0.05]
velocity = [0.0, -10.0]
[[target]]
name = "plate"
type = "rigid_plate"
start = [-0.1, 0.0]
end = [0.1, 0.0]
[[target]]
name = "other"
type = "rigid_plate"
{}
)",
                     second_body, second_plate);
}

TEST_F(Robustness, OverlappingBodiesAndCrossingTargetsAreRefused) {
  // Two bodies that overlap (3192 particles became 2516 in one step: fluid lost); two plates
  // that cross; a beam lying on a rigid plate.
  write(two_of_each("[0.005, 0.06]", "start = [0.2, -0.05]\nend = [0.3, -0.05]"), "bodies.toml");
  expect_refused("run bodies.toml", {"bodies.toml:9", "'body.b'", "overlaps body 'a'"});
  write(two_of_each("[0.05, 0.06]", "start = [0.06, -0.05]\nend = [0.09, 0.05]"), "cross.toml");
  expect_refused("run cross.toml", {"'target.other'", "crosses or lies on target 'plate'"});
  write(read_text(kCases + "bird_panel.toml") +
            "\n[[target]]\nname = \"support\"\ntype = \"rigid_plate\"\n"
            "start = [-0.5, -0.00635]\nend = [0.5, -0.00635]\n",
        "beam_on_plate.toml");
  expect_refused("run beam_on_plate.toml", {"'target.support'", "target 'panel'"});
}

TEST_F(Robustness, ASelfIntersectingLeadingEdgeAndAFarMonitorAreRefused) {
  expect_refused(
      "run '" + kCases +
          "bird_leading_edge.toml' --set 'target.edge.straight=[[-0.1,-0.05],[0.1,-0.05]]'",
      {"target.edge.straight", "crosses itself"});
  std::string panel = read_text(kCases + "bird_panel.toml");
  const std::string at = "at = [0.0, -0.003175]       # m";
  ASSERT_NE(panel.find(at), std::string::npos);
  panel.replace(panel.find(at), at.size(), "at = [7.0, 0.0]");
  write(panel, "monitor.toml");
  expect_refused("run monitor.toml",
                 {"'target.panel.monitor.center.at'", "from target 'panel'", "2 spacings"});
}

TEST_F(Robustness, ALineProbeAfterTheEndIsAWarning) {
  // A time after an end shortened by --set is what the README's own examples do: a warning.
  const Result r = gannet("run '" + kCases +
                          "jet_plate.toml' --set time.end=1e-4 --set output.progress=false "
                          "--out run");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "warning: line probe 'wall'"));
  EXPECT_TRUE(contains(r.output, "will not be written"));
}

TEST_F(Robustness, AStepThatPutEveryParticleOnTheWallFails) {
  // 1e5 m/s with dt = 1e-4 s: every particle crossed the plate and was put back on it (area
  // 2.3e-35 from 2e-3 m^2). The step is not accepted; no smaller step cures it: exit 3.
  const Result r = gannet("run '" + kCases +
                          "jet_plate.toml' --set 'body.jet.velocity=[0,-1e5]' --set time.dt=1e-4 "
                          "--set output.progress=false --out run");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_TRUE(contains(r.output, "numerical failure"));
  EXPECT_TRUE(contains(r.output, "destroyed fluid"));
}

TEST_F(Robustness, InputThatWasAnInternalErrorIsBadInput) {
  // Exit 1 "internal error" before: a speed of 1e308 m/s, a probe named a,b, a target name with
  // a line break. Names must be what the CSV and VTK outputs can hold.
  const std::string jet = "run '" + kCases + "jet_plate.toml' ";
  expect_refused(jet + "--set 'body.jet.velocity=[0,1e308]'", {"body.jet.velocity", "speed"});
  expect_refused(jet + "--set 'probe.center.name=\"a,b\"'", {"probe[0].name", "'a,b'"});
  expect_refused(jet + "--set 'target.plate.name=\"pl\\nate\"'", {"target[0].name", "pl\\x0aate"});
  expect_refused(jet + "--set 'probe.wall.name=\"../../x\"'", {"probe[1].name"});
}

// ---- Environment failures: exit 4 ----

TEST_F(Robustness, AFullDiskIsAnEnvironmentFailure) {
  // A 256 kB tmpfs in a mount namespace of the test's own: the run fills it with frames.
  const fs::path disk = dir_ / "disk";
  fs::create_directories(disk);
  const Result probe = gannet::test::run_shell(
      fmt::format("unshare -m sh -c 'mount -t tmpfs -o size=4k tmpfs {}'", disk.string()),
      dir_ / "probe.log");
  if (probe.code != 0) GTEST_SKIP() << "cannot mount a tmpfs here: " << probe.output;
  const Result r = gannet::test::run_shell(
      fmt::format("unshare -m sh -c 'mount -t tmpfs -o size=256k tmpfs {0} && timeout 120 {1} run "
                  "{2}jet_plate.toml --set output.vtk_interval=3.4e-5 --set output.progress=false "
                  "--out {0}/run'",
                  disk.string(), GANNET_BINARY, kCases),
      dir_ / "full.log");
  EXPECT_EQ(r.code, 4) << r.output;
  EXPECT_TRUE(contains(r.output, "gannet: environment: cannot write"));
  EXPECT_TRUE(contains(r.output, "No space left on device"));
}

TEST_F(Robustness, AFileSizeLimitIsAnEnvironmentFailure) {
  // ulimit -f, its SIGXFSZ ignored: the write fails with EFBIG, exit 4.
  const Result r = gannet::test::run_shell(
      fmt::format("trap '' XFSZ; ulimit -f 64; cd '{}' && timeout 120 '{}' run '{}jet_plate.toml' "
                  "--set output.vtk_interval=3.4e-5 --set output.progress=false --out run",
                  dir_.string(), GANNET_BINARY, kCases),
      dir_ / "limit.log");
  EXPECT_EQ(r.code, 4) << r.output;
  EXPECT_TRUE(contains(r.output, "File too large"));
}

TEST_F(Robustness, NoXvfbIsAnEnvironmentFailure) {
  ASSERT_EQ(gannet("run '" + kCases +
                   "jet_plate.toml' --set time.end=1e-4 --set output.vtk_interval=3.4e-5 "
                   "--set output.progress=false --out run")
                .code,
            0);
  const Result r = gannet::test::run_shell(
      fmt::format("cd '{}' && timeout 120 env -u DISPLAY PATH=/nonexistent '{}' render run",
                  dir_.string(), GANNET_BINARY),
      dir_ / "render.log");
  EXPECT_EQ(r.code, 4) << r.output;
  EXPECT_TRUE(contains(r.output, "apt-get install xvfb"));
}

// ---- render ----

TEST_F(Robustness, RenderRefusesAnEmptyOrCutFrameAndAFile) {
  ASSERT_EQ(gannet("run '" + kCases +
                   "jet_plate.toml' --set time.end=1e-4 --set output.vtk_interval=3.4e-5 "
                   "--set output.progress=false --out run")
                .code,
            0);
  const fs::path frame = dir_ / "run" / "vtk" / "fluid_000001.vtu";
  const std::string whole = read_text(frame);
  for (const std::size_t size : {std::size_t{0}, whole.size() / 3, whole.size() - 20}) {
    write(whole.substr(0, size), "run/vtk/fluid_000001.vtu");
    const Result r = gannet("render run");
    EXPECT_EQ(r.code, 2) << size << " bytes\n" << r.output;
    EXPECT_TRUE(contains(r.output, "fluid_000001.vtu")) << r.output;
    EXPECT_FALSE(contains(r.output, "vtkXML")) << "a raw VTK error: " << r.output;
  }
  const Result file = gannet("render run/history.csv");
  EXPECT_EQ(file.code, 2) << file.output;
  EXPECT_TRUE(contains(file.output, "is a file, not a run folder"));
}

// ---- Messages ----

TEST_F(Robustness, MessagesSayWhatIsWrong) {
  write("", "empty.toml");
  expect_refused("run empty.toml", {"the case file is empty"});
  expect_refused("render run --every 0", {"--every: must be an integer >= 1, not '0'"});
  expect_refused("validate --jobs 0", {"--jobs: must be an integer >= 1, not '0'"});
  expect_refused("frobnicate", {"unknown command 'frobnicate'"});
  fs::create_symlink("loop_b", dir_ / "loop_a");
  fs::create_symlink("loop_a", dir_ / "loop_b");
  expect_refused("run loop_a", {"Too many levels of symbolic links"});
  const Result help = gannet("run --help");
  EXPECT_TRUE(contains(help.output, "the hemispherical bird at 100 m/s on the rigid leading edge"));
  EXPECT_FALSE(contains(help.output, "a water jet on a rigid plate"));
}

TEST_F(Robustness, TheJetCasesHeaderExampleRuns) {
  // The example in cases/jet_plate.toml's header, as written there, shortened.
  const std::string text = read_text(kCases + "jet_plate.toml");
  const std::size_t at = text.find("#   gannet run ");
  ASSERT_NE(at, std::string::npos);
  const std::string example = text.substr(at + 11, text.find('\n', at) - at - 11);
  const Result r = gannet::test::run_shell(
      fmt::format("cd '{}' && timeout 120 '{}' {} --set time.end=1e-4 --set output.progress=false "
                  "--out '{}'",
                  GANNET_SOURCE_DIR, GANNET_BINARY, example.substr(example.find("run")),
                  (dir_ / "run").string()),
      dir_ / "example.log");
  EXPECT_EQ(r.code, 0) << example << "\n" << r.output;
}

TEST_F(Robustness, OnANumericalFailureTheFailureComesFirst) {
  // The FGMRES fallback notice used to be the first line of an exit 3; the fluid no longer
  // prints, and the run counts the fallbacks after the failure.
  const Result r = gannet(
      "run --set solver.picard_max_iterations=1 --set solver.picard_tolerance=1e-12 "
      "--set time.max_retries=1 --set output.progress=false --set output.render=false --out run");
  ASSERT_EQ(r.code, 3) << r.output;
  EXPECT_EQ(r.output.rfind("gannet: numerical failure:", 0), 0u) << r.output;
  EXPECT_FALSE(contains(r.output, "FGMRES did not solve"));
}

// ---- A run owns its folder ----

TEST_F(Robustness, ARunClearsWhatAnOlderRunWroteThereAndOnlyThat) {
  // The older run: 4 frames, a profile, a render; the newer: 2 frames and no profile. The
  // older frames, profile and render are gone; a file of the user's stays.
  const std::string jet = "run '" + kCases + "jet_plate.toml' --set output.progress=false ";
  ASSERT_EQ(gannet(jet + "--set time.end=1e-4 --set output.vtk_interval=3.4e-5 "
                         "--set 'probe.wall.times=[5e-5]' --out run")
                .code,
            0);
  ASSERT_TRUE(fs::exists(dir_ / "run" / "vtk" / "fluid_000003.vtu"));
  ASSERT_TRUE(fs::exists(dir_ / "run" / "profiles" / "wall_00000050.csv"));
  fs::create_directories(dir_ / "run" / "render");
  write("png", "run/render/frame_00007.png");
  write("mine", "run/notes.txt");
  ASSERT_EQ(gannet(jet + "--set time.end=6e-5 --out run").code, 0);
  EXPECT_TRUE(fs::exists(dir_ / "run" / "vtk" / "fluid_000001.vtu"));
  EXPECT_FALSE(fs::exists(dir_ / "run" / "vtk" / "fluid_000002.vtu"));
  EXPECT_FALSE(fs::exists(dir_ / "run" / "vtk" / "fluid_000003.vtu"));
  EXPECT_FALSE(fs::exists(dir_ / "run" / "profiles" / "wall_00000050.csv"));
  EXPECT_FALSE(fs::exists(dir_ / "run" / "render"));
  EXPECT_EQ(read_text(dir_ / "run" / "notes.txt"), "mine");
}

TEST_F(Robustness, AFolderThatIsNotARunButHoldsAGannetNameIsRefused) {
  fs::create_directories(dir_ / "data");
  write("my own history\n", "data/history.csv");
  expect_refused("run '" + kCases + "jet_plate.toml' --out data",
                 {"'data' holds 'history.csv'", "not the output of a gannet run"});
  EXPECT_EQ(read_text(dir_ / "data" / "history.csv"), "my own history\n");
}

TEST_F(Robustness, TwoRunsIntoOneFolderAtOnceAreRefused) {
  const std::string script = fmt::format(
      "cd '{0}' && ('{1}' run '{2}jet_plate.toml' --set output.progress=false --out run & "
      "pid=$!; while [ ! -s run/history.csv ]; do sleep 0.02; done; "
      "timeout 10 '{1}' run '{2}jet_plate.toml' --out run; code=$?; kill $pid; wait $pid; "
      "exit $code)",
      dir_.string(), GANNET_BINARY, kCases);
  const Result r = gannet::test::run_shell(script, dir_ / "two.log");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "another gannet (process "));
}

}  // namespace
