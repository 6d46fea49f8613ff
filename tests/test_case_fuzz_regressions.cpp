// The inputs the case-reader fuzzer (scripts/fuzz) found to crash gannet or to end in anything
// but an InputError, each a file of tests/data/fuzz/ (--set lines, then a case), now fixed: each
// must be refused as bad input or accepted, and an accepted case must read back as itself
// (fuzz/case_input.hpp, the fuzzer's own check). Also run here: the fuzzer's seeds, cases/*.toml.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "fuzz/case_input.hpp"
#include "support/support.hpp"

namespace {

namespace fs = std::filesystem;

std::vector<std::string> files_in(const fs::path& dir) {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(CaseFuzzRegressions, EveryFoundInputIsBadInputOrAGoodCase) {
  const std::vector<std::string> files =
      files_in(fs::path(GANNET_SOURCE_DIR) / "tests" / "data" / "fuzz");
  EXPECT_FALSE(files.empty()) << "no input in tests/data/fuzz";
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    EXPECT_NO_THROW(gannet::fuzz::check_case_input(gannet::test::read_text(f)));
  }
}

TEST(CaseFuzzRegressions, TheSeedsAreGoodCases) {
  std::vector<std::string> files = files_in(fs::path(GANNET_SOURCE_DIR) / "fuzz" / "seeds");
  for (const std::string& f : files_in(fs::path(GANNET_SOURCE_DIR) / "cases"))
    if (fs::path(f).extension() == ".toml") files.push_back(f);
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    bool accepted = false;
    EXPECT_NO_THROW(accepted = gannet::fuzz::check_case_input(gannet::test::read_text(f)));
    EXPECT_TRUE(accepted);
  }
}

}  // namespace
