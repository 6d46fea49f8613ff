// Restart, longer (label slow): the coupled cases stopped deep in their run, where every piece of
// carried state is in use — the flap's Box2D body turning, the panel's IDA beam bent, the gate's
// IQN-ILS columns of 5 past steps — killed by SIGKILL after the last periodic checkpoint and
// resumed; history.csv, fragments.csv and every frame are byte for byte those of the run not
// stopped (tests/test_resume.cpp does the same on every case, over its first 12 steps).

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <tuple>

#include "support/support.hpp"

namespace {

namespace fs = std::filesystem;
using gannet::test::read_text;

struct LongRun {
  const char* file;
  double end;         ///< s
  double checkpoint;  ///< s between checkpoints
  int kill_after;     ///< step
};

class ResumeLong : public gannet::test::TempDirTest,
                   public ::testing::WithParamInterface<LongRun> {};

TEST_P(ResumeLong, KilledDeepInTheRunResumesToTheSameBytes) {
  const LongRun& c = GetParam();
  const std::string run = fmt::format(
      "'{}' run '{}/cases/{}' --set time.end={} --set output.checkpoint_interval={} "
      "--set output.vtk_interval={} --set output.progress=false --set output.render=false",
      GANNET_BINARY, GANNET_SOURCE_DIR, c.file, c.end, c.checkpoint, c.end / 8);
  const auto whole =
      gannet::test::run_shell(run + " --out '" + (dir_ / "whole").string() + "'", dir_ / "a.log");
  ASSERT_EQ(whole.code, 0) << whole.output;
  const fs::path killed = dir_ / "killed";
  const auto kill = gannet::test::run_shell(
      fmt::format("{} --out '{}' --kill-after {}", run, killed.string(), c.kill_after),
      dir_ / "b.log");
  ASSERT_EQ(kill.code, 137) << kill.output;
  const auto resumed = gannet::test::run_shell(
      fmt::format("'{}' run --resume '{}'", GANNET_BINARY, killed.string()), dir_ / "c.log");
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  for (const auto& e : fs::recursive_directory_iterator(dir_ / "whole")) {
    const std::string rel = fs::relative(e.path(), dir_ / "whole").generic_string();
    if (!e.is_regular_file() || rel.rfind("checkpoints/", 0) == 0 || rel[0] == '.') continue;
    EXPECT_TRUE(read_text(e.path()) == read_text(killed / rel)) << rel << " differs";
  }
}

INSTANTIATE_TEST_SUITE_P(Coupled, ResumeLong,
                         ::testing::Values(LongRun{"bird_flap.toml", 0.0012, 2e-4, 45},
                                           LongRun{"bird_panel.toml", 0.0008, 2e-4, 35},
                                           LongRun{"gate_dam_break.toml", 0.03, 0.005, 130}),
                         [](const ::testing::TestParamInfo<LongRun>& run) {
                           return fs::path(run.param.file).stem().string();
                         });

}  // namespace
