// gannet sweep: the --vary syntax, the cartesian product, and end to end a sweep of 6 short jet
// runs, with --jobs 2 and as Slurm array tasks run out of order, resumed after a failed and a
// missing point: each gives the same sweep.csv (but for the wall time).

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cases/sweep.hpp"
#include "common/error.hpp"
#include "support/support.hpp"

namespace {

namespace fs = std::filesystem;
using namespace gannet::cases;
using gannet::test::contains;
using gannet::test::read_text;
using gannet::test::run_shell;
using gannet::test::split;

TEST(SweepVary, SplitsAtTheCommasOutsideBracketsAndQuotes) {
  const SweepAxis a = parse_vary("body.bird.velocity=[0,-50], [0,-100],[0,-150]");
  EXPECT_EQ(a.path, "body.bird.velocity");
  EXPECT_EQ(a.values, (std::vector<std::string>{"[0,-50]", "[0,-100]", "[0,-150]"}));
  const SweepAxis b = parse_vary("fluid.wall_condition=\"no_slip\",\"free,slip\"");
  EXPECT_EQ(b.values, (std::vector<std::string>{"\"no_slip\"", "\"free,slip\""}));
  EXPECT_EQ(parse_vary("fluid.spacing=6e-3").values, std::vector<std::string>{"6e-3"});
  EXPECT_THROW(parse_vary("fluid.spacing"), gannet::InputError);
  EXPECT_THROW(parse_vary("=1,2"), gannet::InputError);
  EXPECT_THROW(parse_vary("fluid.spacing=1,,2"), gannet::InputError);
  EXPECT_THROW(parse_vary("body.jet.velocity=[0,-1"), gannet::InputError);
}

TEST(SweepVary, TheProductHasTheFirstAxisSlowest) {
  const auto points = sweep_points({{"a", {"1", "2"}}, {"b", {"x", "y", "z"}}});
  ASSERT_EQ(points.size(), 6u);
  EXPECT_EQ(points[0].name, "p00");
  EXPECT_EQ(points[5].name, "p05");
  EXPECT_EQ(points[1].values, (std::vector<std::string>{"1", "y"}));
  EXPECT_EQ(points[3].values, (std::vector<std::string>{"2", "x"}));
  EXPECT_EQ(sweep_points({{"a", std::vector<std::string>(120, "1")}})[7].name, "p007");
}

class SweepEndToEnd : public gannet::test::TempDirTest {
 protected:
  gannet::test::CommandResult gannet(const std::string& args, const std::string& env = "") {
    return run_shell(env + " " + GANNET_BINARY + " " + args, dir_ / "command.log");
  }
  /// The sweep: the jet of cases/jet_plate.toml at 6 speeds, 0.2 ms each (about 10 steps).
  std::string sweep_args(const fs::path& out) const {
    return std::string(GANNET_SOURCE_DIR) +
           "/cases/jet_plate.toml --set time.end=2e-4 --vary 'body.jet.velocity=[0,-5],[0,-10],"
           "[0,-15],[0,-20],[0,-25],[0,-30]' --out " +
           out.string();
  }
};

/// sweep.csv without its last column, wall_s: what must not depend on how the points ran.
std::string without_wall_time(const std::string& csv) {
  std::string out;
  for (const std::string& line : split(csv, '\n'))
    if (!line.empty()) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

TEST_F(SweepEndToEnd, JobsAndSlurmTasksInAnyOrderGiveTheSameTable) {
  const auto local = gannet("sweep " + sweep_args(dir_ / "local") + " --jobs 2");
  ASSERT_EQ(local.code, 0) << local.output;
  EXPECT_TRUE(contains(local.output, "6 done, 0 failed, 0 missing"));
  const std::string table = read_text(dir_ / "local" / "sweep.csv");
  const std::vector<std::string> rows = split(table, '\n');
  ASSERT_GE(rows.size(), 7u) << table;
  EXPECT_TRUE(contains(rows[0], "point,body.jet.velocity,status,exit_code,speed,"));
  EXPECT_TRUE(contains(rows[0], ",center.peak_p,center.peak_t,center.plateau_p,"));
  EXPECT_TRUE(contains(rows[0], ",plate.impulse_x,plate.impulse_y,momentum_balance,wall_s"));
  EXPECT_TRUE(contains(rows[1], "p00,\"[0,-5]\",done,0,5,"));
  EXPECT_TRUE(contains(rows[6], "p05,\"[0,-30]\",done,0,30,"));
  // The same command again is the same sweep: nothing left to run.
  const auto again = gannet("sweep " + sweep_args(dir_ / "local") + " --jobs 2");
  EXPECT_EQ(again.code, 0) << again.output;
  EXPECT_TRUE(contains(again.output, "0 to run"));

  // The same sweep as Slurm array tasks, out of order, then the gather step.
  const auto slurm = gannet("sweep " + sweep_args(dir_ / "slurm") + " --jobs 2 --slurm");
  ASSERT_EQ(slurm.code, 0) << slurm.output;
  const fs::path scripts = dir_ / "slurm" / "slurm";
  EXPECT_TRUE(contains(read_text(scripts / "array.sbatch"), "#SBATCH --array=0-5%2"));
  EXPECT_TRUE(contains(read_text(scripts / "submit.sh"), "--dependency=afterany:"));
  EXPECT_FALSE(fs::exists(dir_ / "slurm" / "p00" / "history.csv")) << "--slurm ran a point";
  for (const int task : {4, 1, 5, 0, 3, 2}) {
    const auto r = run_shell("SLURM_ARRAY_TASK_ID=" + std::to_string(task) + " bash " +
                                 (scripts / "array.sbatch").string(),
                             dir_ / "task.log");
    ASSERT_EQ(r.code, 0) << r.output;
  }
  const auto gather = run_shell("bash " + (scripts / "gather.sbatch").string(), dir_ / "g.log");
  ASSERT_EQ(gather.code, 0) << gather.output;
  EXPECT_EQ(without_wall_time(read_text(dir_ / "slurm" / "sweep.csv")), without_wall_time(table));

  // A failed point and a missing one: the gather says so, and resuming runs those two only.
  std::ofstream(dir_ / "slurm" / "p01" / "sweep_point.toml") << "exit_code = 3\nwall_s = 1.0\n";
  fs::remove(dir_ / "slurm" / "p04" / "sweep_point.toml");
  const auto partial = gannet("sweep " + (dir_ / "slurm").string() + " --gather");
  EXPECT_EQ(partial.code, 1) << partial.output;
  EXPECT_TRUE(contains(partial.output, "4 done, 1 failed, 1 missing"));
  const std::string partial_table = read_text(dir_ / "slurm" / "sweep.csv");
  EXPECT_TRUE(contains(partial_table, "\np01,\"[0,-10]\",failed,3,"));
  EXPECT_TRUE(contains(partial_table, "\np04,\"[0,-25]\",missing,,"));
  const auto resumed = gannet("sweep " + (dir_ / "slurm").string() + " --jobs 2");
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  EXPECT_TRUE(contains(resumed.output, "6 point(s)"));
  EXPECT_TRUE(contains(resumed.output, "2 to run"));
  EXPECT_EQ(without_wall_time(read_text(dir_ / "slurm" / "sweep.csv")), without_wall_time(table));
}

TEST_F(SweepEndToEnd, BadInputRunsNothing) {
  // A --vary that names no body: exit 2 before anything is written.
  const auto bad = gannet("sweep " + std::string(GANNET_SOURCE_DIR) +
                          "/cases/jet_plate.toml --vary 'body.nope.velocity=[0,-1]' --out " +
                          (dir_ / "bad").string());
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_FALSE(fs::exists(dir_ / "bad" / "sweep.toml"));
  // Another sweep into the folder of a first one: exit 2, the first one kept.
  ASSERT_EQ(gannet("sweep " + sweep_args(dir_ / "one") + " --slurm").code, 0);
  const auto other =
      gannet("sweep " + std::string(GANNET_SOURCE_DIR) +
             "/cases/jet_plate.toml --vary fluid.spacing=1e-3 --out " + (dir_ / "one").string());
  EXPECT_EQ(other.code, 2) << other.output;
  EXPECT_TRUE(contains(other.output, "holds another sweep"));
  // A task that is not a point, and a folder that holds no sweep.
  EXPECT_EQ(gannet("sweep " + (dir_ / "one").string() + " --task 6").code, 2);
  EXPECT_EQ(gannet("sweep " + dir_.string()).code, 2);
}

}  // namespace
