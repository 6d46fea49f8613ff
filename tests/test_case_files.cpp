// Every case file is also a test: each cases/*.toml runs for about 10 time
// steps through the gannet command, and must exit 0 and write sound output. The case files are
// found at run time, so a new case is tested without touching this file.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "cases/case_reader.hpp"
#include "support/support.hpp"

namespace {

namespace fs = std::filesystem;

/// The time steps each smoke run takes: end = kSteps * dt of the case.
constexpr int kSteps = 10;
/// Data rows that history.csv must have at least (one per step, plus t = 0).
constexpr int kMinRows = 5;
constexpr const char* kHistoryHeader =
    "step,t,dt,particles,elements,fragments,area,kinetic_energy,picard_iterations";

using gannet::test::read_text;
using gannet::test::split;

TEST(CaseFiles, ThereAreCaseFiles) {
  EXPECT_FALSE(gannet::test::case_files(fs::path(GANNET_SOURCE_DIR) / "cases").empty())
      << "no *.toml in " << GANNET_SOURCE_DIR << "/cases";
}

class CaseFile : public gannet::test::TempDirTest,
                 public ::testing::WithParamInterface<std::string> {};

TEST_P(CaseFile, RunsTenStepsWithSoundOutput) {
  const fs::path file(GetParam());
  // The case's own time step, as gannet resolves it ("auto" is h / (3 u0)).
  const gannet::cases::CaseDef def =
      gannet::cases::resolve_case(gannet::cases::read_case_file(file, {}));
  ASSERT_TRUE(def.time.dt.has_value());
  const double end = kSteps * *def.time.dt;

  const fs::path out = dir_ / "out";
  const std::string command =
      fmt::format("'{}' run '{}' --set 'time.end={}' --set output.progress=false --out '{}'",
                  GANNET_BINARY, file.string(), end, out.string());
  const gannet::test::CommandResult r = gannet::test::run_shell(command, dir_ / "gannet.log");
  ASSERT_EQ(r.code, 0) << command << "\n" << r.output;

  for (const char* name : {"case.resolved.toml", "history.csv", "fluid.pvd", "fragments.csv"})
    EXPECT_TRUE(fs::is_regular_file(out / name)) << name << " is missing from " << out;

  const std::vector<std::string> lines = split(read_text(out / "history.csv"), '\n');
  ASSERT_FALSE(lines.empty()) << "history.csv is empty";
  EXPECT_EQ(lines[0].rfind(kHistoryHeader, 0), 0u) << "history.csv header: " << lines[0];
  const std::size_t columns = split(lines[0], ',').size();
  int rows = 0;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    if (lines[i].empty()) continue;
    ++rows;
    const std::vector<std::string> cells = split(lines[i], ',');
    ASSERT_EQ(cells.size(), columns) << "history.csv line " << i + 1 << ": " << lines[i];
    for (std::size_t j = 0; j < cells.size(); ++j) {
      // A finite number, all of the cell: no nan, inf or empty value.
      std::string lower = cells[j];
      for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      char* rest = nullptr;
      const double v = std::strtod(cells[j].c_str(), &rest);
      const bool finite = !cells[j].empty() && *rest == '\0' && std::isfinite(v) &&
                          lower.find("nan") == std::string::npos &&
                          lower.find("inf") == std::string::npos;
      ASSERT_TRUE(finite) << "history.csv line " << i + 1 << ", column " << j + 1 << ": '"
                          << cells[j] << "' is not a finite number";
    }
  }
  EXPECT_GE(rows, kMinRows) << "history.csv has " << rows << " data rows for " << kSteps
                            << " steps";
}

INSTANTIATE_TEST_SUITE_P(Cases, CaseFile,
                         ::testing::ValuesIn(gannet::test::case_files(fs::path(GANNET_SOURCE_DIR) /
                                                                      "cases")),
                         gannet::test::case_test_name);

}  // namespace
