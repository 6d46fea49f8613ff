// Tests of the gannet command line (cases/main.cpp): its exit codes (0 success,
// 2 bad input, 3 numerical failure) and its help. Every run here stops within a few steps.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "support/support.hpp"

namespace {

namespace fs = std::filesystem;

using gannet::test::contains;
using Result = gannet::test::CommandResult;

class Cli : public gannet::test::TempDirTest {
 protected:
  /// Runs `gannet ARGS` (ARGS quoted for the shell by the caller) in the test's folder.
  Result gannet(const std::string& args) const {
    return gannet::test::run_shell(
        fmt::format("cd '{}' && '{}' {}", dir_.string(), GANNET_BINARY, args), dir_ / "output.txt");
  }
};

TEST_F(Cli, MissingCaseFileExitsWith2AndNamesIt) {
  // A case file that does not exist: exit 2, and the message names it.
  const Result r = gannet("run no_such_case.toml");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.output, "gannet: error: no_such_case.toml"));
}

TEST_F(Cli, BadCaseExitsWith2AndNamesFileLineKey) {
  // A negative density at line 3: exit 2, with file, line and key.
  write(
      "[fluid]\nspacing = 1.0e-3\ndensity = -5.0\n\n[[body]]\nname = \"b\"\n"
      "shape = \"rectangle\"\ncenter = [0, 0]\nsize = [0.01, 0.01]\n",
      "bad.toml");
  const Result r = gannet("run bad.toml");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.output, "bad.toml:3: 'fluid.density'"));
}

TEST_F(Cli, BadSetExitsWith2) {
  // A --set naming a body that does not exist (the default case's body is 'bird'): exit 2.
  const Result r = gannet("run --set 'body.jet.velocity=[0,-100]'");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.output, "no body named 'jet'"));
}

TEST_F(Cli, UnwritableOutExitsWith2) {
  // A folder under a regular file cannot be created. The default case is valid, so this fails
  // at the output check, before anything runs.
  write("not a folder\n", "somefile");
  const Result r = gannet(fmt::format("run --out '{}'", (dir_ / "somefile" / "out").string()));
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.output, "somefile/out"));
  EXPECT_TRUE(contains(r.output, "--out"));
}

TEST_F(Cli, UnknownOptionExitsWith2) {
  // A command-line parse error is bad input too: exit 2.
  const Result r = gannet("run --no-such-option");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.output, "gannet: error:"));
}

TEST_F(Cli, NoSubcommandExitsWith2) {
  // `gannet` alone asks for a subcommand: exit 2.
  EXPECT_EQ(gannet("").code, 2);
}

TEST_F(Cli, HelpExitsWith0) {
  // `gannet --help` lists the subcommands and exits 0.
  const Result r = gannet("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_TRUE(contains(r.output, "run"));
}

TEST_F(Cli, VersionExitsWith0) {
  // `gannet --version` prints the version and the git commit, and exits 0.
  const Result r = gannet("--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_TRUE(contains(r.output, "gannet "));
  EXPECT_TRUE(contains(r.output, ", commit "));
}

TEST_F(Cli, RunHelpDocumentsOptionsAndExitCodes) {
  // `gannet run --help` documents every option, the exit codes and a --set example.
  const Result r = gannet("run --help");
  EXPECT_EQ(r.code, 0);
  for (const char* part :
       {"--set", "--out", "CASE.toml", "Exit codes", "body.jet.velocity=[0,-100]"})
    EXPECT_TRUE(contains(r.output, part));
}

}  // namespace

// A step that no smaller time step cures (exit code 3): with one Picard iteration
// allowed and an unreachable tolerance, the jet's impact step fails at every dt. gannet writes
// the last good state, says what diverged, where and when, and exits 3.
TEST_F(Cli, NumericalFailureWritesTheLastGoodStateAndExits3) {
  const Result r = gannet(
      "run --set solver.picard_max_iterations=1 --set solver.picard_tolerance=1e-12 "
      "--set time.max_retries=1 --set output.progress=false --out run");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_TRUE(contains(r.output, "numerical failure"));
  EXPECT_TRUE(contains(r.output, "Picard iterations did not converge"));
  EXPECT_TRUE(contains(r.output, "near ("));     // where
  EXPECT_TRUE(contains(r.output, "from t = "));  // when
  // The last good state: the history up to the failed step, and its VTK frame.
  std::ifstream history(dir_ / "run" / "history.csv");
  std::string line;
  int rows = -1;
  while (std::getline(history, line)) {
    EXPECT_EQ(line.find("nan"), std::string::npos);
    ++rows;
  }
  EXPECT_GE(rows, 2);
  EXPECT_TRUE(fs::exists(dir_ / "run" / "fluid.pvd"));
  EXPECT_TRUE(fs::exists(dir_ / "run" / "case.resolved.toml"));
}
