#pragma once
// Output files are written atomically: to a temporary name beside the target, then renamed, so a
// crash never leaves a half-written result and never destroys the previous one.

#include <filesystem>
#include <functional>
#include <string>

namespace gannet {

/// Writes `content` to `path` atomically. Throws std::runtime_error naming the path on failure.
void write_file_atomically(const std::filesystem::path& path, const std::string& content);

/// Calls `write(tmp)` to produce the file at a temporary path, then renames it onto `path`.
/// For writers (VTK) that insist on opening the file themselves. When `write` throws or the
/// rename fails, the temporary file is removed, `path` is left as it was, and the error goes on.
void write_atomically_with(const std::filesystem::path& path,
                           const std::function<void(const std::filesystem::path& tmp)>& write);

}  // namespace gannet
