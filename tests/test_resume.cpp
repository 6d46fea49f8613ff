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

std::vector<std::string> case_files() {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(fs::path(GANNET_SOURCE_DIR) / "cases"))
    if (e.is_regular_file() && e.path().extension() == ".toml") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

std::string test_name(const ::testing::TestParamInfo<std::string>& info) {
  std::string name = fs::path(info.param).stem().string();
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
}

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

INSTANTIATE_TEST_SUITE_P(Cases, Resume, ::testing::ValuesIn(case_files()), test_name);

}  // namespace
