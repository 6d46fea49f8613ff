#pragma once
// A text file that grows by whole lines: the outputs that a killed run must keep up to its last
// step (history.csv, fragments.csv). Each append is one write(2) of whole lines, so a run
// stopped by a signal leaves whole rows; it keeps its size and a hash of its content, which a
// checkpoint records, so that a resumed run can cut what was written after the checkpoint and
// check that what stays is what it wrote.

#include <cstdint>
#include <filesystem>
#include <string_view>

namespace gannet {

class AppendFile {
 public:
  AppendFile() = default;
  ~AppendFile();
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;

  /// Creates `path` (or empties it) and writes `header`. Throws EnvironmentError.
  void create(const std::filesystem::path& path, std::string_view header);
  /// Opens `path` to go on from its first `size` bytes, which must hash to `hash` (as size()
  /// and hash() gave them then), and cuts what follows. Throws InputError when the file is
  /// missing, shorter, or its first `size` bytes differ; EnvironmentError when it cannot be cut.
  void resume(const std::filesystem::path& path, std::uint64_t size, std::uint64_t hash);
  /// Appends `text` (whole lines) in one write. Throws EnvironmentError naming the file.
  void append(std::string_view text);
  /// Makes what was appended durable (fdatasync). Throws EnvironmentError.
  void sync();

  /// Bytes in the file: what create/resume and every append put there.
  std::uint64_t size() const { return size_; }
  /// The FNV-1a hash of those bytes (common/serial.hpp).
  std::uint64_t hash() const { return hash_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  void close();
  int fd_ = -1;
  std::filesystem::path path_;
  std::uint64_t size_ = 0;
  std::uint64_t hash_ = 0;
};

}  // namespace gannet
