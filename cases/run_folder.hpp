#pragma once
// A run owns its output folder (README, "The outputs"): a new run clears what an earlier gannet
// run wrote there, and only that; it refuses a folder that holds files of gannet's names that
// gannet did not write; and one lock keeps two runs from writing into the same folder at once.

#include <filesystem>

namespace gannet::cases {

/// Whether `name`, relative to a run folder (generic format, "vtk/fluid_000003.vtu"), is a file
/// that gannet writes there.
bool is_gannet_output(const std::filesystem::path& relative);

/// Whether `dir` holds the output of a gannet run: its case.resolved.toml, written by gannet.
bool is_run_folder(const std::filesystem::path& dir);

/// Makes `dir` ready for a new run: creates it, checks that a file can be written in it, and
/// removes every file an earlier run wrote there (is_gannet_output), and the sub-folders of
/// gannet's that this leaves empty; other files stay. Throws InputError (exit 2) when the folder
/// cannot be created or written, or when it is not a run folder but holds a file of a gannet
/// output's name, which gannet would overwrite.
void prepare_run_folder(const std::filesystem::path& dir);

/// An exclusive lock on a run folder (flock on its .gannet.lock), held while it lives.
class RunFolderLock {
 public:
  /// Creates `dir` if needed and takes the lock. Throws InputError when the folder cannot be
  /// created, or when another gannet holds the lock, naming its process id.
  explicit RunFolderLock(const std::filesystem::path& dir);
  ~RunFolderLock();
  RunFolderLock(const RunFolderLock&) = delete;
  RunFolderLock& operator=(const RunFolderLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace gannet::cases
