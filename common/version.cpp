#include "common/version.hpp"

#include <fmt/format.h>

#include <system_error>

#include "common/commit.hpp"  // generated at every build by cmake/commit.cmake

namespace gannet {

const char* version() {
  return GANNET_VERSION;
}

const char* git_commit() {
  return build::kGitCommit;
}

bool git_local_changes() {
  return build::kGitLocalChanges;
}

std::string version_line() {
  return fmt::format("gannet {}, commit {}{}", version(), git_commit(),
                     git_local_changes() ? ", with local changes" : "");
}

std::filesystem::path data_dir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return "share/gannet";
  return (exe.parent_path().parent_path() / "share" / "gannet").lexically_normal();
}

}  // namespace gannet
