// Restart (README, "Restart"): for every case in cases/, a run stopped by SIGTERM after a few
// steps (a checkpoint at the end of the step, exit 143) and one killed by SIGKILL (no checkpoint
// of its own: it goes on from the periodic one before) are resumed with --resume, and their
// history.csv, fragments.csv, .pvd series and every VTK frame are byte for byte those of the run
// that was not stopped. The case files are found at run time, so a new case is tested too.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>
#include <vector>

#include "cases/case_reader.hpp"
#include "support/support.hpp"

namespace {

namespace fs = std::filesystem;
using gannet::test::read_text;
using Result = gannet::test::CommandResult;

/// The steps of each run: the birds reach their targets at step 8, so the stop and the kill fall
/// in the impact; long enough for frames after both, short enough for the default test run.
constexpr int kSteps = 12;
constexpr int kStopAfter = 9;
constexpr int kKillAfter = 11;  // the periodic checkpoints are at t = 2 dt, 4 dt, ..., 10 dt

/// Every file of a run folder that must match, relative to it: the CSVs, the .pvd series, the
/// frames and the profiles.
std::vector<std::string> compared_files(const fs::path& run) {
  std::vector<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(run)) {
    const std::string rel = fs::relative(e.path(), run).generic_string();
    if (!e.is_regular_file() || rel.rfind("checkpoints/", 0) == 0 || rel[0] == '.' ||
        rel == "case.resolved.toml")
      continue;
    files.push_back(rel);
  }
  std::sort(files.begin(), files.end());
  return files;
}

class Resume : public gannet::test::TempDirTest, public ::testing::WithParamInterface<std::string> {
 protected:
  Result gannet(const std::string& args, const std::string& log) const {
    return gannet::test::run_shell(fmt::format("'{}' {}", GANNET_BINARY, args), dir_ / log);
  }
  /// The same files, byte for byte, in runs a and b.
  void expect_same_output(const fs::path& a, const fs::path& b) const {
    const std::vector<std::string> files = compared_files(a);
    EXPECT_EQ(files, compared_files(b));
    EXPECT_NE(std::find(files.begin(), files.end(), "history.csv"), files.end());
    for (const std::string& f : files) {
      const std::string ta = read_text(a / f), tb = read_text(b / f);
      EXPECT_FALSE(ta.empty()) << a / f << " is empty";
      EXPECT_TRUE(ta == tb) << f << " differs between " << a << " and " << b;
    }
  }
};

TEST_P(Resume, AStoppedAndAKilledRunResumeToTheSameBytes) {
  const fs::path file(GetParam());
  const gannet::cases::CaseDef def =
      gannet::cases::resolve_case(gannet::cases::read_case_file(file, {}));
  const double dt = *def.time.dt;
  // A frame and a checkpoint every second step, no render; the line probes' times inside.
  std::string sets = fmt::format(
      "--set 'time.end={}' --set 'output.vtk_interval={}' --set 'output.checkpoint_interval={}' "
      "--set output.progress=false --set output.render=false",
      kSteps * dt, 2 * dt, 2 * dt);
  for (const auto& p : def.probes)
    if (p.type == "line")
      sets += fmt::format(" --set 'probe.{}.times=[{}, {}]'", p.name, 5.5 * dt, 10.5 * dt);
  const std::string run = fmt::format("run '{}' {}", file.string(), sets);

  const Result whole =
      gannet(fmt::format("{} --out '{}'", run, (dir_ / "whole").string()), "a.log");
  ASSERT_EQ(whole.code, 0) << whole.output;

  const fs::path stopped = dir_ / "stopped";
  const Result stop = gannet(
      fmt::format("{} --out '{}' --stop-after {}", run, stopped.string(), kStopAfter), "b.log");
  ASSERT_EQ(stop.code, 143) << stop.output;
  EXPECT_TRUE(gannet::test::contains(stop.output, "gannet run --resume"));
  const Result resumed = gannet(fmt::format("run --resume '{}'", stopped.string()), "c.log");
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  EXPECT_TRUE(
      gannet::test::contains(resumed.output, fmt::format("resumes at step {}", kStopAfter)));
  expect_same_output(dir_ / "whole", stopped);

  const fs::path killed = dir_ / "killed";
  const Result kill = gannet(
      fmt::format("{} --out '{}' --kill-after {}", run, killed.string(), kKillAfter), "d.log");
  ASSERT_EQ(kill.code, 128 + 9) << kill.output;
  const Result again = gannet(fmt::format("run --resume '{}'", killed.string()), "e.log");
  ASSERT_EQ(again.code, 0) << again.output;
  // From the last periodic checkpoint before the kill (at step 10 unless a retry shifted it).
  const std::size_t at = again.output.find("resumes at step ");
  ASSERT_NE(at, std::string::npos) << again.output;
  const long from = std::stol(again.output.substr(at + 16));
  EXPECT_GT(from, 0);
  EXPECT_LT(from, kKillAfter);
  expect_same_output(dir_ / "whole", killed);

  // A complete run has nothing left to do.
  const Result done = gannet(fmt::format("run --resume '{}'", killed.string()), "f.log");
  EXPECT_EQ(done.code, 0) << done.output;
  EXPECT_TRUE(gannet::test::contains(done.output, "is complete"));
}

INSTANTIATE_TEST_SUITE_P(Cases, Resume,
                         ::testing::ValuesIn(gannet::test::case_files(fs::path(GANNET_SOURCE_DIR) /
                                                                      "cases")),
                         gannet::test::case_test_name);

}  // namespace

namespace {

/// The jet of cases/jet_plate.toml for `steps` steps, a checkpoint every 4 and a frame every 5.
std::string jet_run(int steps) {
  const double dt = 1e-3 / 30.0;  // h / (3 u0)
  return fmt::format(
      "run '{}/cases/jet_plate.toml' --set 'time.end={}' --set 'output.vtk_interval={}' "
      "--set 'output.checkpoint_interval={}' --set output.progress=false",
      GANNET_SOURCE_DIR, steps * dt, 5 * dt, 4 * dt);
}

class ResumeJet : public Resume {};

TEST_F(ResumeJet, RealSigtermAndSigintStopAtTheEndOfAStepAndResumeToTheSameBytes) {
  // The signals themselves, sent by the shell once the run has written 10 rows: exit 143 after
  // SIGTERM, 130 after SIGINT, each with a checkpoint of the step it was in; both resume to the
  // output of the run not stopped.
  const std::string run = jet_run(30);
  ASSERT_EQ(gannet(fmt::format("{} --out '{}'", run, (dir_ / "whole").string()), "a.log").code, 0);
  for (const auto& [signal, code] : {std::pair{"TERM", 143}, std::pair{"INT", 130}}) {
    const fs::path out = dir_ / signal;
    // A background job of sh starts with SIGINT ignored, which gannet keeps: env restores it.
    const std::string script = fmt::format(
        "(env --default-signal=INT '{}' {} --out '{}' & pid=$!; "
        "while [ \"$(cat '{}/history.csv' 2>/dev/null | wc -l)\" -lt 11 ]; do sleep 0.02; done; "
        "kill -{} $pid; wait $pid)",
        GANNET_BINARY, run, out.string(), out.string(), signal);
    const Result stopped = gannet::test::run_shell(script, dir_ / fmt::format("{}.log", signal));
    ASSERT_EQ(stopped.code, code) << stopped.output;
    EXPECT_TRUE(gannet::test::contains(stopped.output, fmt::format("stopped by SIG{}", signal)));
    const Result resumed = gannet(fmt::format("run --resume '{}'", out.string()), "b.log");
    ASSERT_EQ(resumed.code, 0) << resumed.output;
    expect_same_output(dir_ / "whole", out);
  }
}

TEST_F(ResumeJet, ADamagedCheckpointGivesWayToTheOneBefore) {
  // The newest checkpoint cut short, as a crash of the machine mid-write could leave it (the
  // rename makes that all but impossible; a disk can still fail): a warning, and the run goes on
  // from the one before, to the same bytes.
  const std::string run = jet_run(14);
  ASSERT_EQ(gannet(fmt::format("{} --out '{}'", run, (dir_ / "whole").string()), "a.log").code, 0);
  const fs::path out = dir_ / "cut";
  ASSERT_EQ(gannet(fmt::format("{} --out '{}' --kill-after 10", run, out.string()), "b.log").code,
            137);
  const fs::path newest = out / "checkpoints" / "step_000000008.ckpt";
  ASSERT_TRUE(fs::exists(newest));
  ASSERT_TRUE(fs::exists(out / "checkpoints" / "step_000000004.ckpt"));
  fs::resize_file(newest, fs::file_size(newest) / 2);
  const Result resumed = gannet(fmt::format("run --resume '{}'", out.string()), "c.log");
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  EXPECT_TRUE(gannet::test::contains(resumed.output, "is damaged"));
  EXPECT_TRUE(gannet::test::contains(resumed.output, "resumes at step 4"));
  expect_same_output(dir_ / "whole", out);
}

TEST_F(ResumeJet, OnlyTwoCheckpointsAreKept) {
  // Checkpoints at steps 4, 8 and 12, and the end at 14: the last two stay.
  const fs::path out = dir_ / "run";
  ASSERT_EQ(gannet(fmt::format("{} --out '{}'", jet_run(14), out.string()), "a.log").code, 0);
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(out / "checkpoints"))
    names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"step_000000012.ckpt", "step_000000014.ckpt"}));
}

TEST_F(ResumeJet, ARunFolderChangedSinceTheCheckpointIsRefused) {
  // Exit 2 when history.csv no longer starts with the rows the run wrote, when
  // case.resolved.toml was edited, for a folder that is not a run, and for a run killed before
  // its first checkpoint; --resume takes no case, --set or --out.
  const std::string run = jet_run(14);
  const fs::path out = dir_ / "run";
  ASSERT_EQ(gannet(fmt::format("{} --out '{}' --kill-after 6", run, out.string()), "a.log").code,
            137);
  const std::string history = read_text(out / "history.csv");
  std::string changed = history;
  changed[changed.find('\n') + 1] = '9';  // row 0's step
  gannet::test::TempDirTest::write(changed, "run/history.csv");
  Result r = gannet(fmt::format("run --resume '{}'", out.string()), "b.log");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(gannet::test::contains(r.output, "history.csv"));
  EXPECT_TRUE(gannet::test::contains(r.output, "has changed since the checkpoint"));
  gannet::test::TempDirTest::write(history, "run/history.csv");

  const std::string resolved = read_text(out / "case.resolved.toml");
  gannet::test::TempDirTest::write(resolved + "# edited\n", "run/case.resolved.toml");
  r = gannet(fmt::format("run --resume '{}'", out.string()), "c.log");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(gannet::test::contains(r.output, "case.resolved.toml"));
  gannet::test::TempDirTest::write(resolved, "run/case.resolved.toml");
  r = gannet(fmt::format("run --resume '{}'", out.string()), "d.log");
  EXPECT_EQ(r.code, 0) << r.output;

  fs::create_directories(dir_ / "empty");
  r = gannet(fmt::format("run --resume '{}'", (dir_ / "empty").string()), "e.log");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(gannet::test::contains(r.output, "is not the output folder of a gannet run"));

  const fs::path early = dir_ / "early";
  ASSERT_EQ(gannet(fmt::format("{} --out '{}' --kill-after 2", run, early.string()), "f.log").code,
            137);
  r = gannet(fmt::format("run --resume '{}'", early.string()), "g.log");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(gannet::test::contains(r.output, "no checkpoint to resume from"));

  r = gannet(fmt::format("run --resume '{}' --set time.end=1", out.string()), "h.log");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(gannet::test::contains(r.output, "--resume"));
}

}  // namespace
