// The job runner of gannet validate and gannet sweep: real child processes, a few steps each.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "common/jobs.hpp"

namespace {

namespace fs = std::filesystem;
using namespace gannet;

TEST(Jobs, ProgressFromALogAndDurations) {
  EXPECT_DOUBLE_EQ(run_fraction_from_log("step      3  t = 1.0000e-04 / 4.0000e-04 s   20 ms/step"),
                   0.25);
  EXPECT_DOUBLE_EQ(
      run_fraction_from_log("step 1 t = 1e-4 / 4e-4 s\nstep 2  t = 3.0e-04 / 4.0e-04 s\n"), 0.75);
  EXPECT_DOUBLE_EQ(run_fraction_from_log("gannet: nothing yet"), 0.0);
  EXPECT_EQ(format_duration(4.26), "4.3 s");
  EXPECT_EQ(format_duration(42.4), "42 s");
  EXPECT_EQ(format_duration(185.0), "3 min 05 s");
  EXPECT_EQ(format_duration(3725.0), "1 h 02 min");
}

TEST(Jobs, RunsChildrenAndReportsTheirFailures) {
  const fs::path dir =
      fs::temp_directory_path() / fmt::format("gannet_test_jobs_{}", std::random_device{}());
  fs::create_directories(dir);
  // A run of the default jet for a few steps (t = 0.2 ms), one with a --set naming no body
  // (exit 2), and a program that does not exist.
  std::vector<Job> jobs{
      {"short",
       {"run", "--set", "time.end=2e-4", "--out", (dir / "short").string()},
       dir / "short.log",
       1.0},
      {"bad",
       {"run", "--set", "body.nope.velocity=[0,-1]", "--out", (dir / "bad").string()},
       dir / "bad.log",
       2.0}};
  const std::vector<JobResult> r = run_jobs(GANNET_BINARY, jobs, 2, nullptr, "test");
  ASSERT_EQ(r.size(), 2u);
  EXPECT_TRUE(r[0].ok()) << r[0].describe();
  EXPECT_EQ(r[0].describe(), "exit 0");
  EXPECT_GT(r[0].wall_s, 0.0);
  std::ifstream history(dir / "short" / "history.csv");
  std::string line, last;
  std::size_t rows = 0;
  for (std::getline(history, line); std::getline(history, line); ++rows) last = line;
  EXPECT_GE(rows, 5u);
  EXPECT_NEAR(std::stod(last.substr(last.find(',') + 1)), 2e-4, 1e-9) << last;
  EXPECT_EQ(r[1].exit_code, 2);
  EXPECT_FALSE(r[1].ok());
  std::ostringstream log;
  log << std::ifstream(dir / "bad.log").rdbuf();
  EXPECT_NE(log.str().find("no body named 'nope'"), std::string::npos) << log.str();

  const std::vector<JobResult> missing = run_jobs(
      (dir / "no_such_program").string(), {{"x", {}, dir / "x.log", 1.0}}, 1, nullptr, "test");
  EXPECT_FALSE(missing[0].ok());
  EXPECT_NE(missing[0].describe().find("not started"), std::string::npos) << missing[0].describe();
  fs::remove_all(dir);
}

TEST(Jobs, ACrashIsAResultNotAnError) {
  // A child killed by a signal: its signal is reported.
  const fs::path log = fs::temp_directory_path() /
                       fmt::format("gannet_test_jobs_crash_{}.log", std::random_device{}());
  const JobResult r = run_and_wait("/bin/sh", {"-c", "kill -SEGV $$"}, log);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.signal, 11);
  EXPECT_NE(r.describe().find("signal 11"), std::string::npos) << r.describe();
  fs::remove(log);
}

}  // namespace
