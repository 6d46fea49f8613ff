#include "cases/run_folder.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "common/atomic_file.hpp"
#include "common/error.hpp"

namespace gannet::cases {

namespace fs = std::filesystem;

namespace {

constexpr const char* kLockName = ".gannet.lock";
constexpr const char* kResolvedHeader = "# gannet case ";

/// The sub-folders gannet writes into; each is removed when a clearing leaves it empty.
const std::vector<std::string> kFolders{"vtk", "profiles", "render", "checkpoints"};

}  // namespace

bool is_gannet_output(const fs::path& relative) {
  static const std::regex pattern(
      "(case\\.resolved\\.toml|history\\.csv|fragments\\.csv|fluid\\.pvd|targets\\.pvd|"
      "\\.gannet_write_test|"
      "vtk/fluid_[0-9]{6,}\\.vtu|vtk/targets_[0-9]{6,}\\.vtp|"
      "profiles/[A-Za-z0-9_-]+_[0-9]{8,}\\.csv|"
      "render/frame_[0-9]{5,}\\.png|render/view\\.json|render/animation\\.(mp4|gif)|"
      "checkpoints/step_[0-9]{9,}\\.ckpt)");
  const std::string name = relative.generic_string();
  if (std::regex_match(name, pattern)) return true;
  // A temporary of an atomic write that a kill left behind, beside any of those.
  return is_atomic_temporary(relative.filename().string());
}

bool is_run_folder(const fs::path& dir) {
  std::ifstream in(dir / "case.resolved.toml");
  std::string first;
  return in && std::getline(in, first) && first.rfind(kResolvedHeader, 0) == 0;
}

void prepare_run_folder(const fs::path& dir) {
  const SourceLocation where{"--out " + dir.string(), 0};
  const std::string fix = "Choose a folder that you can write, with --out DIR";
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw InputError(where, "",
                     fmt::format("cannot create the output folder '{}': {}", dir.string(),
                                 ec ? ec.message() : "a file of that name exists"),
                     fix);
  const fs::path probe = dir / ".gannet_write_test";
  { std::ofstream(probe) << "gannet\n"; }
  const bool written = fs::file_size(probe, ec) > 0 && !ec;
  fs::remove(probe, ec);
  if (!written)
    throw InputError(where, "", fmt::format("cannot write in the output folder '{}'", dir.string()),
                     fix);

  // What an earlier run wrote: the files of gannet's names, at the top and in its sub-folders.
  std::vector<fs::path> outputs;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const fs::path name = entry.path().filename();
    if (entry.is_directory(ec)) {
      if (std::find(kFolders.begin(), kFolders.end(), name.string()) == kFolders.end()) continue;
      for (const auto& inner : fs::directory_iterator(entry.path(), ec))
        if (inner.is_regular_file(ec) && is_gannet_output(name / inner.path().filename()))
          outputs.push_back(name / inner.path().filename());
    } else if (is_gannet_output(name)) {
      outputs.push_back(name);
    }
  }
  if (outputs.empty()) return;
  if (!is_run_folder(dir))
    throw InputError(where, "",
                     fmt::format("'{}' holds '{}', which is not the output of a gannet run (it "
                                 "has no case.resolved.toml written by gannet), and the run "
                                 "would overwrite it",
                                 dir.string(), outputs.front().generic_string()),
                     "Choose a new or empty folder with --out DIR, or move the file away");
  for (const fs::path& f : outputs) {
    fs::remove(dir / f, ec);
    if (ec)
      throw EnvironmentError(fmt::format("cannot remove '{}' of the earlier run: {}",
                                         (dir / f).string(), ec.message()));
  }
  for (const std::string& folder : kFolders)
    if (fs::is_directory(dir / folder, ec) && fs::is_empty(dir / folder, ec))
      fs::remove(dir / folder, ec);
}

RunFolderLock::RunFolderLock(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw InputError({"--out " + dir.string(), 0}, "",
                     fmt::format("cannot create the output folder '{}': {}", dir.string(),
                                 ec ? ec.message() : "a file of that name exists"),
                     "Choose a folder that you can write, with --out DIR");
  const fs::path path = dir / kLockName;
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw InputError({"--out " + dir.string(), 0}, "",
                     fmt::format("cannot open '{}': {}", path.string(), std::strerror(errno)),
                     "Choose a folder that you can write, with --out DIR");
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    char pid[32] = {};
    const ssize_t n = ::pread(fd_, pid, sizeof(pid) - 1, 0);
    ::close(fd_);
    fd_ = -1;
    std::string holder = n > 0 ? std::string(pid, static_cast<std::size_t>(n)) : "";
    while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
    throw InputError({"--out " + dir.string(), 0}, "",
                     fmt::format("another gannet{} is running into '{}'",
                                 holder.empty() ? "" : " (process " + holder + ")", dir.string()),
                     "Wait for it to end, or choose another folder with --out DIR");
  }
  const std::string pid = fmt::format("{}\n", ::getpid());
  if (::ftruncate(fd_, 0) == 0) {
    [[maybe_unused]] const ssize_t n = ::pwrite(fd_, pid.data(), pid.size(), 0);
  }
}

RunFolderLock::~RunFolderLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the flock
}

}  // namespace gannet::cases
