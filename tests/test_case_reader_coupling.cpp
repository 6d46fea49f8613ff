// The [coupling] table of a case file (cases/case_reader.hpp): its defaults, every scheme, the
// round trip through case.resolved.toml, the scenario builder's coupling::CouplingDef, and bad
// values, each an InputError that names the file, the line and the key, what is wrong and how
// to fix it.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "cases/case_reader.hpp"
#include "cases/scenario.hpp"
#include "support/case_errors.hpp"

namespace gannet::cases {
namespace {

namespace fs = std::filesystem;

// A valid case with a [coupling] table; the bad ones replace one of its lines.
const char* const kCase = R"(# line 1
[fluid]
spacing = 1.0e-3

[time]
dt = 1.0e-4
end = 1.0e-3

[coupling]
scheme = "implicit"
omega = 0.5
tolerance = 1.0e-6
max_iterations = 20
reuse = 5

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
)";
constexpr int kCouplingLine = 9, kSchemeLine = 10, kOmegaLine = 11, kToleranceLine = 12,
              kIterationsLine = 13, kReuseLine = 14;

std::string with_line(int n, const std::string& text) {
  return test::with_line(kCase, n, text);
}

/// kCase without its [coupling] table.
std::string without_coupling() {
  return test::without_lines(kCase, kCouplingLine, kReuseLine);
}

using test::contains;

class CaseReaderCoupling : public test::TempDirTest {
 protected:
  CaseDef read(const std::string& text, const std::vector<std::string>& overrides = {}) {
    return resolve_case(read_case_file(path_ = write(text), overrides));
  }

  /// The message of the InputError that reading `text` throws ("" if none).
  std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
    return test::case_error(path_ = write(text), overrides);
  }

  /// The message names the case file at `line`, the dotted key, and says how to fix it.
  void expect_located(const std::string& m, int line, const std::string& key) const {
    EXPECT_TRUE(test::located(m, path_, line, key));
    EXPECT_TRUE(contains(m, "Set "));
  }

  fs::path path_;
};

TEST_F(CaseReaderCoupling, DefaultsWithoutTheTable) {
  // No [coupling]: one_way, omega 0.5, tolerance 1e-6, 20 iterations, 5 reused steps.
  const CaseDef def = read(without_coupling());
  EXPECT_EQ(def.coupling.scheme, "one_way");
  EXPECT_EQ(def.coupling.omega, 0.5);
  EXPECT_EQ(def.coupling.tolerance, 1e-6);
  EXPECT_EQ(def.coupling.max_iterations, 20);
  EXPECT_EQ(def.coupling.reuse, 5);
  const auto sim = build_simulation(def);
  EXPECT_EQ(sim->def().scheme, coupling::Scheme::one_way);
}

TEST_F(CaseReaderCoupling, EverySchemeReadsAndReachesTheSimulation) {
  // Each scheme name maps to its coupling::Scheme; the other keys reach coupling::CouplingDef.
  const std::vector<std::pair<std::string, coupling::Scheme>> schemes = {
      {"one_way", coupling::Scheme::one_way},
      {"explicit", coupling::Scheme::explicit_staggered},
      {"implicit", coupling::Scheme::implicit_aitken},
      {"iqn_ils", coupling::Scheme::iqn_ils}};
  for (const auto& [name, scheme] : schemes) {
    SCOPED_TRACE(name);
    const std::string text = with_line(kSchemeLine, fmt::format("scheme = \"{}\"", name));
    const CaseDef def = read(text, {"coupling.omega=0.25", "coupling.tolerance=1e-5",
                                    "coupling.max_iterations=7", "coupling.reuse=0"});
    EXPECT_EQ(def.coupling.scheme, name);
    const auto sim = build_simulation(def);
    EXPECT_EQ(sim->def().scheme, scheme);
    EXPECT_EQ(coupling::scheme_name(scheme), name);
    EXPECT_EQ(sim->def().omega, 0.25);
    EXPECT_EQ(sim->def().tolerance, 1e-5);
    EXPECT_EQ(sim->def().max_iterations, 7);
    EXPECT_EQ(sim->def().reuse, 0);
  }
}

TEST_F(CaseReaderCoupling, BoundsThatAreAllowed) {
  // omega = 1 (no relaxation) is allowed, and so is reuse = 0 and max_iterations = 1.
  const CaseDef def =
      read(kCase, {"coupling.omega=1", "coupling.reuse=0", "coupling.max_iterations=1"});
  EXPECT_EQ(def.coupling.omega, 1.0);
  EXPECT_EQ(def.coupling.reuse, 0);
  EXPECT_EQ(def.coupling.max_iterations, 1);
}

TEST_F(CaseReaderCoupling, ToTomlRoundTripsTheTable) {
  // case.resolved.toml writes every [coupling] key; reading it back gives the same values.
  const CaseDef def = read(
      kCase, {"coupling.scheme=\"iqn_ils\"", "coupling.omega=0.30000000000000004",
              "coupling.tolerance=1.2345e-7", "coupling.max_iterations=33", "coupling.reuse=8"});
  const std::string text = to_toml(def);
  SCOPED_TRACE(text);
  const CaseDef back = read_case_string(text, "<to_toml>", {});
  EXPECT_EQ(back.coupling.scheme, "iqn_ils");
  EXPECT_EQ(back.coupling.omega, 0.30000000000000004);
  EXPECT_EQ(back.coupling.tolerance, 1.2345e-7);
  EXPECT_EQ(back.coupling.max_iterations, 33);
  EXPECT_EQ(back.coupling.reuse, 8);
}

TEST_F(CaseReaderCoupling, UnknownSchemeIsAnError) {
  const std::string m = error_of(with_line(kSchemeLine, "scheme = \"gauss_seidel\""));
  expect_located(m, kSchemeLine, "coupling.scheme");
  EXPECT_TRUE(contains(
      m, "must be \"one_way\", \"explicit\", \"implicit\" or \"iqn_ils\", not 'gauss_seidel'"));
  EXPECT_TRUE(contains(m, "Set e.g. scheme = \"one_way\""));
}

TEST_F(CaseReaderCoupling, SchemeOfTheWrongTypeIsAnError) {
  const std::string m = error_of(with_line(kSchemeLine, "scheme = 2"));
  expect_located(m, kSchemeLine, "coupling.scheme");
}

TEST_F(CaseReaderCoupling, OmegaOutsideZeroOneIsAnError) {
  // omega must be in (0, 1]: 0, a negative value and 1.5 are each rejected at their line.
  for (const char* value : {"0.0", "-0.5", "1.5"}) {
    SCOPED_TRACE(value);
    const std::string m = error_of(with_line(kOmegaLine, fmt::format("omega = {}", value)));
    expect_located(m, kOmegaLine, "coupling.omega");
    EXPECT_TRUE(contains(m, fmt::format("must be a number in (0, 1], not {}", value)));
    EXPECT_TRUE(contains(m, "e.g. omega = 0.5"));
  }
}

TEST_F(CaseReaderCoupling, ToleranceNotPositiveIsAnError) {
  // The relative residual tolerance must be in (0, 1).
  for (const char* value : {"0.0", "-0.5", "1.0"}) {
    SCOPED_TRACE(value);
    const std::string m = error_of(with_line(kToleranceLine, fmt::format("tolerance = {}", value)));
    expect_located(m, kToleranceLine, "coupling.tolerance");
    EXPECT_TRUE(contains(m, fmt::format("must be a number in (0, 1), not {}", value)));
  }
}

TEST_F(CaseReaderCoupling, MaxIterationsBelowOneIsAnError) {
  for (const char* value : {"0", "-3", "2.5"}) {
    SCOPED_TRACE(value);
    const std::string m =
        error_of(with_line(kIterationsLine, fmt::format("max_iterations = {}", value)));
    expect_located(m, kIterationsLine, "coupling.max_iterations");
    EXPECT_TRUE(contains(m, fmt::format("must be an integer >= 1, not {}", value)));
  }
}

TEST_F(CaseReaderCoupling, NegativeReuseIsAnError) {
  const std::string m = error_of(with_line(kReuseLine, "reuse = -1"));
  expect_located(m, kReuseLine, "coupling.reuse");
  EXPECT_TRUE(contains(m, "must be an integer >= 0, not -1"));
}

TEST_F(CaseReaderCoupling, UnknownKeyIsAnError) {
  // A misspelt key lists the table's keys.
  const std::string m = error_of(with_line(kReuseLine, "reused = 5"));
  EXPECT_TRUE(contains(m, fmt::format("{}:{}:", path_.string(), kReuseLine)));
  EXPECT_TRUE(
      contains(m, "the keys of [coupling] are: scheme, omega, tolerance, max_iterations, reuse"));
}

TEST_F(CaseReaderCoupling, BadSetValueIsLocatedAtTheOption) {
  // --set coupling.omega=2 is located at the option, not in the file.
  const std::string m = error_of(kCase, {"coupling.omega=2"});
  EXPECT_TRUE(contains(m, "--set coupling.omega=2: 'coupling.omega'"));
  EXPECT_TRUE(contains(m, "must be a number in (0, 1], not 2"));
}

}  // namespace
}  // namespace gannet::cases
