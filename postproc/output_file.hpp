#pragma once
// Internal to postproc: the checks and atomic writes shared by every writer.

#include <filesystem>
#include <functional>
#include <string>

namespace gannet::postproc::detail {

/// Throws std::runtime_error naming `path` when the folder that should hold it does not exist.
void require_folder_of(const std::filesystem::path& path);

/// Writes `content` to `path` atomically; throws std::runtime_error naming `path` on failure.
void write_text(const std::filesystem::path& path, const std::string& content);

/// Calls `write(tmp)`, which writes the file at tmp or throws, then renames tmp onto `path`.
/// A failed write leaves no temporary behind; std::runtime_error names `path`.
void write_with(const std::filesystem::path& path,
                const std::function<void(const std::filesystem::path& tmp)>& write);

}  // namespace gannet::postproc::detail
