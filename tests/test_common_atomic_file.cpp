// Tests of common/atomic_file.hpp: a failed write leaves neither a temporary file nor a changed
// target behind.

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/atomic_file.hpp"
#include "support/support.hpp"

namespace {

namespace fs = std::filesystem;

class AtomicFile : public gannet::test::TempDirTest {
 protected:
  /// The names of the files in the test's folder, sorted, comma-separated.
  std::string listing() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_))
      names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return fmt::format("{}", fmt::join(names, ","));
  }

  static std::string read(const fs::path& p) {
    std::ostringstream text;
    text << std::ifstream(p).rdbuf();
    return text.str();
  }
};

TEST_F(AtomicFile, WritesTheContent) {
  gannet::write_file_atomically(dir_ / "a.txt", "first\n");
  gannet::write_file_atomically(dir_ / "a.txt", "second\n");
  EXPECT_EQ(read(dir_ / "a.txt"), "second\n");
  EXPECT_EQ(listing(), "a.txt");
}

TEST_F(AtomicFile, ThrowingWriterLeavesNoTemporaryAndKeepsTheOldFile) {
  gannet::write_file_atomically(dir_ / "a.txt", "old\n");
  EXPECT_THROW(gannet::write_atomically_with(dir_ / "a.txt",
                                             [](const fs::path& tmp) {
                                               std::ofstream(tmp) << "half a file";
                                               throw std::runtime_error("writer failed");
                                             }),
               std::runtime_error);
  EXPECT_EQ(listing(), "a.txt");  // the temporary is gone
  EXPECT_EQ(read(dir_ / "a.txt"), "old\n");
}

TEST_F(AtomicFile, FailedRenameLeavesNoTemporary) {
  fs::create_directories(dir_ / "a.txt" / "occupied");  // a non-empty folder: rename fails
  EXPECT_THROW(gannet::write_file_atomically(dir_ / "a.txt", "new\n"), std::runtime_error);
  EXPECT_EQ(listing(), "a.txt");
}

}  // namespace
