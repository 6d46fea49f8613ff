#include "common/atomic_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "common/error.hpp"

namespace gannet {

namespace {

std::filesystem::path temporary_beside(const std::filesystem::path& path) {
  return path.parent_path() / fmt::format(".{}.tmp{}", path.filename().string(), ::getpid());
}

/// Writes all of `content` to a new file at `tmp`, fsync'ed when `sync`. Throws EnvironmentError
/// naming `path` (the file the caller means) on failure; the temporary is then removed.
void write_whole(const std::filesystem::path& tmp, const std::filesystem::path& path,
                 const std::string& content, bool sync) {
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw_write_error(path, errno);
  auto fail = [&](int err) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw_write_error(path, err);
  };
  for (std::size_t done = 0; done < content.size();) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(errno);
    }
    done += static_cast<std::size_t>(n);
  }
  if (sync && ::fsync(fd) != 0) fail(errno);
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw_write_error(path, err);
  }
}

void rename_onto(const std::filesystem::path& tmp, const std::filesystem::path& path) {
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw_write_error(path, err);
  }
}

}  // namespace

void throw_write_error(const std::filesystem::path& path, int err) {
  std::string hint;
  if (err == ENOSPC || err == EDQUOT)
    hint = ". Free space on that disk (or raise the quota), or choose another --out";
  else if (err == EROFS || err == EACCES || err == EPERM)
    hint = ". Choose a folder that you can write, with --out DIR";
  else if (err == EFBIG)
    hint = ". The file size limit (ulimit -f) was reached: raise it";
  throw EnvironmentError(
      fmt::format("cannot write '{}': {}{}", path.string(), std::strerror(err), hint));
}

bool is_atomic_temporary(const std::string& name) {
  const std::size_t tmp = name.rfind(".tmp");
  return name.size() > 5 && name[0] == '.' && tmp != std::string::npos && tmp > 1 &&
         name.find_first_not_of("0123456789", tmp + 4) == std::string::npos;
}

void write_atomically_with(const std::filesystem::path& path,
                           const std::function<void(const std::filesystem::path&)>& write) {
  const auto tmp = temporary_beside(path);
  try {
    write(tmp);
  } catch (...) {
    std::error_code ignored;  // the writer's error is the one to report
    std::filesystem::remove(tmp, ignored);
    throw;
  }
  rename_onto(tmp, path);
}

void write_file_atomically(const std::filesystem::path& path, const std::string& content) {
  const auto tmp = temporary_beside(path);
  write_whole(tmp, path, content, false);
  rename_onto(tmp, path);
}

void write_file_durably(const std::filesystem::path& path, const std::string& content) {
  const auto tmp = temporary_beside(path);
  write_whole(tmp, path, content, true);
  rename_onto(tmp, path);
  // The rename itself is durable once the folder's entry is on the disk.
  const std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : ".";
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw_write_error(path, errno);
  const int rc = ::fsync(fd), err = errno;
  ::close(fd);
  if (rc != 0 && err != EINVAL) throw_write_error(path, err);  // EINVAL: no fsync on this folder
}

}  // namespace gannet
