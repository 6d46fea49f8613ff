#include "common/append_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <string>

#include "common/atomic_file.hpp"
#include "common/error.hpp"
#include "common/serial.hpp"

namespace gannet {

AppendFile::~AppendFile() {
  close();
}

void AppendFile::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void AppendFile::create(const std::filesystem::path& path, std::string_view header) {
  close();
  path_ = path;
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw_write_error(path, errno);
  size_ = 0;
  hash_ = serial::kFnvSeed;
  append(header);
}

void AppendFile::resume(const std::filesystem::path& path, std::uint64_t size, std::uint64_t hash) {
  close();
  path_ = path;
  const std::string fix =
      "Resume a run folder as the run left it, or run the case again without --resume";
  const int fd = ::open(path.c_str(), O_RDWR | O_APPEND | O_CLOEXEC);
  if (fd < 0)
    throw InputError({path.string(), 0}, "",
                     fmt::format("cannot open it to resume the run: {}", std::strerror(errno)),
                     fix);
  fd_ = fd;
  // The first `size` bytes, read back and hashed.
  std::uint64_t h = serial::kFnvSeed, done = 0;
  std::string buffer(1 << 16, '\0');
  while (done < size) {
    const std::size_t want =
        static_cast<std::size_t>(std::min<std::uint64_t>(buffer.size(), size - done));
    const ssize_t n = ::pread(fd_, buffer.data(), want, static_cast<off_t>(done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0)
      throw InputError({path.string(), 0}, "",
                       fmt::format("is shorter ({} bytes) than when the checkpoint was written "
                                   "({} bytes)",
                                   done, size),
                       fix);
    h = serial::fnv1a(std::string_view(buffer.data(), static_cast<std::size_t>(n)), h);
    done += static_cast<std::uint64_t>(n);
  }
  if (h != hash)
    throw InputError({path.string(), 0}, "",
                     "has changed since the checkpoint was written: its first rows are not the "
                     "ones this run wrote",
                     fix);
  if (::ftruncate(fd_, static_cast<off_t>(size)) != 0) throw_write_error(path, errno);
  size_ = size;
  hash_ = hash;
}

void AppendFile::append(std::string_view text) {
  if (fd_ < 0) throw std::logic_error("AppendFile::append before create or resume");
  for (std::size_t done = 0; done < text.size();) {
    const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      // Cut a partial line, so that the file stays whole rows (size_ is what is whole).
      [[maybe_unused]] const int cut = ::ftruncate(fd_, static_cast<off_t>(size_));
      throw_write_error(path_, err);
    }
    done += static_cast<std::size_t>(n);
  }
  size_ += text.size();
  hash_ = serial::fnv1a(text, hash_);
}

void AppendFile::sync() {
  if (fd_ >= 0 && ::fdatasync(fd_) != 0) throw_write_error(path_, errno);
}

}  // namespace gannet
