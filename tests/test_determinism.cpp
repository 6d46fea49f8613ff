// Determinism: a run depends on its case alone. Every case in cases/, run for a few steps, writes
// history.csv and fragments.csv byte for byte the same when it runs again, and when the threads
// of the linear algebra under UMFPACK (OpenBLAS, and the OpenMP of SuiteSparse) are one instead
// of two; so does each two-way coupling scheme on cases/bird_flap.toml (one_way, which a moving
// target refuses, is the scheme of the fixed-target cases). The case files are found at run
// time, so a new case is tested too.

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

/// The steps of a case's runs: the birds reach their targets at step 8, so the impact is in.
constexpr int kSteps = 12;
/// The steps of a scheme's runs: the bird meets the flap at step 8, then 12 coupled steps, past
/// the 5 that iqn_ils reuses.
constexpr int kCoupledSteps = 20;

class Determinism : public gannet::test::TempDirTest,
                    public ::testing::WithParamInterface<std::string> {
 protected:
  /// Runs `gannet run ARGS` into the test's folder `out` with `threads` threads for OpenBLAS and
  /// OpenMP, no VTK frames but the first and the last, no render.
  void run(const std::string& args, int threads, const std::string& out) const {
    const std::string command = fmt::format(
        "OMP_NUM_THREADS={0} OPENBLAS_NUM_THREADS={0} '{1}' run {2} --set output.vtk_interval=0 "
        "--set output.render=false --set output.progress=false --out '{3}'",
        threads, GANNET_BINARY, args, (dir_ / out).string());
    const gannet::test::CommandResult r = gannet::test::run_shell(command, dir_ / (out + ".log"));
    ASSERT_EQ(r.code, 0) << command << "\n" << r.output;
  }
  /// history.csv and fragments.csv of runs a and b, byte for byte.
  void expect_same(const std::string& a, const std::string& b) const {
    for (const char* file : {"history.csv", "fragments.csv"}) {
      const std::string ta = read_text(dir_ / a / file), tb = read_text(dir_ / b / file);
      EXPECT_NE(ta.find('\n'), ta.rfind('\n')) << a << "/" << file << " has no rows";
      EXPECT_TRUE(ta == tb) << file << " differs between " << a << " and " << b;
    }
  }
  /// Three runs of `args`: two with two threads, one with one; all the same.
  void expect_deterministic(const std::string& args) const {
    run(args, 2, "a");
    run(args, 2, "b");
    run(args, 1, "one_thread");
    expect_same("a", "b");
    expect_same("a", "one_thread");
  }
};

TEST_P(Determinism, ACaseRunsToTheSameBytesAgainAndWithOneThread) {
  const fs::path file(GetParam());
  const gannet::cases::CaseDef def =
      gannet::cases::resolve_case(gannet::cases::read_case_file(file, {}));
  expect_deterministic(
      fmt::format("'{}' --set 'time.end={}'", file.string(), kSteps * *def.time.dt));
}

INSTANTIATE_TEST_SUITE_P(Cases, Determinism,
                         ::testing::ValuesIn(gannet::test::case_files(fs::path(GANNET_SOURCE_DIR) /
                                                                      "cases")),
                         gannet::test::case_test_name);

class SchemeDeterminism : public Determinism {};

TEST_P(SchemeDeterminism, TheFlapRunsToTheSameBytesAgainAndWithOneThread) {
  const fs::path file = fs::path(GANNET_SOURCE_DIR) / "cases" / "bird_flap.toml";
  const gannet::cases::CaseDef def =
      gannet::cases::resolve_case(gannet::cases::read_case_file(file, {}));
  expect_deterministic(fmt::format("'{}' --set 'coupling.scheme=\"{}\"' --set 'time.end={}'",
                                   file.string(), GetParam(), kCoupledSteps * *def.time.dt));
}

INSTANTIATE_TEST_SUITE_P(Schemes, SchemeDeterminism,
                         ::testing::Values("explicit", "implicit", "iqn_ils"),
                         [](const ::testing::TestParamInfo<std::string>& scheme) {
                           return scheme.param;
                         });

}  // namespace
