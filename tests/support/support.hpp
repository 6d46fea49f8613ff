#pragma once
// What many tests need: case text with a line replaced, a "contains" assertion that prints both
// sides, a temporary folder per test, running a command with its output captured.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

namespace gannet::test {

namespace fs = std::filesystem;

/// Every *.toml of the folder `cases`, sorted: the parameters of the tests run on every case.
/// Strings, not fs::path, which GoogleTest cannot print.
std::vector<std::string> case_files(const fs::path& cases);
/// A test name from a case file's name: .../jet_plate.toml -> jet_plate.
std::string case_test_name(const ::testing::TestParamInfo<std::string>& info);

/// `text` with its line n (1-based) replaced by `line` (which may hold several lines).
std::string with_line(const std::string& text, int n, const std::string& line);
/// `text` without its lines first to last (1-based, both included).
std::string without_lines(const std::string& text, int first, int last);
/// Success when `text` holds `part`; otherwise a failure that prints both.
::testing::AssertionResult contains(const std::string& text, const std::string& part);
/// |a - b| / |b| (|b| floored at 1e-300).
double rel_diff(double a, double b);
/// The whole file as text ("" when it cannot be read).
std::string read_text(const fs::path& path);
/// `text` cut at each `separator`.
std::vector<std::string> split(const std::string& text, char separator);

/// A test with its own folder under the system's temporary folder, named after the test. The
/// folder is removed when the test passes and kept when it fails, to be looked at.
class TempDirTest : public ::testing::Test {
 protected:
  void SetUp() override;
  void TearDown() override;
  /// Writes `text` into the test's folder as `name`; returns its path.
  fs::path write(const std::string& text, const std::string& name = "case.toml") const;
  fs::path dir_;
};

/// What a command printed (standard output and error together) and its exit code.
struct CommandResult {
  int code = -1;  ///< the exit code; -1 when the command did not exit normally
  std::string output;
};
/// Runs `command` through /bin/sh, its output captured into `log`.
CommandResult run_shell(const std::string& command, const fs::path& log);

}  // namespace gannet::test
