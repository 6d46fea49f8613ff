#pragma once
// Output files are written atomically: to a temporary name beside the target, then renamed, so a
// crash never leaves a half-written result and never destroys the previous one. A failure to
// write (a full disk, a read-only folder) is an EnvironmentError (common/error.hpp) that names
// the file and the system's reason.

#include <filesystem>
#include <functional>
#include <string>

namespace gannet {

/// Writes `content` to `path` atomically. Throws EnvironmentError naming the path on failure.
void write_file_atomically(const std::filesystem::path& path, const std::string& content);

/// Writes `content` to `path` atomically and durably: write, fsync, rename, fsync of the folder,
/// so that after a crash of the machine the file is either the old one or the whole new one.
/// Throws EnvironmentError naming the path on failure.
void write_file_durably(const std::filesystem::path& path, const std::string& content);

/// Calls `write(tmp)` to produce the file at a temporary path, then renames it onto `path`.
/// For writers (VTK) that insist on opening the file themselves. When `write` throws or the
/// rename fails, the temporary file is removed, `path` is left as it was, and the error goes on
/// (EnvironmentError for the rename).
void write_atomically_with(const std::filesystem::path& path,
                           const std::function<void(const std::filesystem::path& tmp)>& write);

/// "cannot write '<path>': <strerror(err)>", with a hint for a full disk or a read-only folder,
/// as an EnvironmentError.
[[noreturn]] void throw_write_error(const std::filesystem::path& path, int err);

/// Whether a temporary file of write_file_atomically's naming (".<name>.tmp<pid>") is `name`.
bool is_atomic_temporary(const std::string& name);

}  // namespace gannet
