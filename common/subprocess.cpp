// Child processes (subprocess.hpp), with posix_spawn: no fork of a process that may hold VTK's
// or BLAS's threads, and a failed exec or open is reported to the parent as an errno.

#include "common/subprocess.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <utility>

extern char** environ;

namespace gannet {

namespace {

using Clock = std::chrono::steady_clock;

[[noreturn]] void fail(const std::string& program, const std::string& step, int error) {
  throw SubprocessError(step.empty()
                            ? fmt::format("{}: {}", program, std::strerror(error))
                            : fmt::format("{}: {}: {}", program, step, std::strerror(error)),
                        error);
}

ExitStatus status_of(int status) {
  ExitStatus s;
  if (WIFEXITED(status)) s.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) s.signal = WTERMSIG(status);
  return s;
}

void close_fd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

/// posix_spawn's file actions and attributes, destroyed on every path out of spawn.
struct SpawnSetup {
  posix_spawn_file_actions_t actions;
  posix_spawnattr_t attr;
  bool has_actions = false, has_attr = false;
  int parent_end[3] = {-1, -1, -1};  // handed to the Child on success
  int child_end[3] = {-1, -1, -1};   // closed in this process after the spawn
  std::vector<std::string> paths;    // the redirections' file names, alive until the spawn

  ~SpawnSetup() {
    if (has_actions) posix_spawn_file_actions_destroy(&actions);
    if (has_attr) posix_spawnattr_destroy(&attr);
    for (int& fd : parent_end) close_fd(fd);
    for (int& fd : child_end) close_fd(fd);
  }
};

/// Adds the file actions that point stream `fd` of the child at `r`.
void redirect(SpawnSetup& s, int fd, const Redirect& r, const std::string& program) {
  int rc = 0;
  switch (r.kind) {
    case Redirect::Kind::inherit:
      return;
    case Redirect::Kind::null:
      rc = posix_spawn_file_actions_addopen(&s.actions, fd, "/dev/null",
                                            fd == 0 ? O_RDONLY : O_WRONLY, 0);
      break;
    case Redirect::Kind::file: {
      s.paths.push_back(r.path.string());
      const int flags = fd == 0 ? O_RDONLY : O_WRONLY | O_CREAT | (r.append ? O_APPEND : O_TRUNC);
      rc = posix_spawn_file_actions_addopen(&s.actions, fd, s.paths.back().c_str(), flags, 0644);
      break;
    }
    case Redirect::Kind::pipe: {
      int ends[2];
      if (::pipe2(ends, O_CLOEXEC) != 0) fail(program, "pipe", errno);
      // ends[0] reads, ends[1] writes: the child reads its stdin, writes its stdout and stderr.
      s.child_end[fd] = fd == 0 ? ends[0] : ends[1];
      s.parent_end[fd] = fd == 0 ? ends[1] : ends[0];
      // dup2 clears close-on-exec on the child's copy, even when the numbers are equal.
      rc = posix_spawn_file_actions_adddup2(&s.actions, s.child_end[fd], fd);
      break;
    }
    case Redirect::Kind::to_stdout:
      if (fd != 2) throw std::invalid_argument("Redirect::to_stdout() is for stderr only");
      rc = posix_spawn_file_actions_adddup2(&s.actions, 1, 2);
      break;
  }
  if (rc != 0) fail(program, "posix_spawn_file_actions", rc);
}

}  // namespace

std::string ExitStatus::describe() const {
  if (signal != 0) return fmt::format("killed by signal {} ({})", signal, ::strsignal(signal));
  if (exit_code < 0) return "did not exit normally";
  return fmt::format("exit {}", exit_code);
}

Child::Child(Child&& other) noexcept {
  take(other);
}

Child& Child::operator=(Child&& other) noexcept {
  if (this != &other) {
    end();
    take(other);
  }
  return *this;
}

Child::~Child() {
  end();
}

void Child::take(Child& other) noexcept {
  program_ = std::move(other.program_);
  pid_ = std::exchange(other.pid_, -1);
  status_ = std::exchange(other.status_, std::nullopt);
  for (int k = 0; k < 3; ++k) pipes_[k] = std::exchange(other.pipes_[k], -1);
}

void Child::end() noexcept {
  close_pipes();
  if (running()) {
    ::kill(pid_, SIGKILL);
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
  }
  pid_ = -1;
  status_.reset();
}

void Child::close_pipes() noexcept {
  for (int& fd : pipes_) close_fd(fd);
}

int Child::pipe_fd(int fd) const {
  return fd >= 0 && fd < 3 ? pipes_[fd] : -1;
}

void Child::close_pipe(int fd) {
  if (fd >= 0 && fd < 3) close_fd(pipes_[fd]);
}

void Child::forget_and_fail(int error) {
  // waitpid failed (ECHILD: it is not, or no longer, our child): its pid is not ours to signal.
  pid_ = -1;
  fail(program_, "waitpid", error);
}

ExitStatus Child::wait() {
  if (status_) return *status_;
  if (pid_ <= 0) fail(program_, "waitpid", ECHILD);  // moved from, or forgotten
  int status = 0;
  pid_t got = -1;
  do got = ::waitpid(pid_, &status, 0);
  while (got < 0 && errno == EINTR);
  if (got != pid_) forget_and_fail(errno);
  status_ = status_of(status);
  return *status_;
}

std::optional<ExitStatus> Child::poll() {
  if (status_) return status_;
  if (pid_ <= 0) fail(program_, "waitpid", ECHILD);  // moved from, or forgotten
  int status = 0;
  const pid_t got = ::waitpid(pid_, &status, WNOHANG);
  if (got == 0 || (got < 0 && errno == EINTR)) return std::nullopt;
  if (got != pid_) forget_and_fail(errno);
  status_ = status_of(status);
  return status_;
}

void Child::kill(int signal) {
  if (!running()) return;
  if (::kill(pid_, signal) != 0) fail(program_, fmt::format("kill {}", signal), errno);
}

Child spawn(const std::vector<std::string>& argv, const SpawnOptions& options) {
  if (argv.empty()) throw std::invalid_argument("spawn: argv is empty");
  const std::string& program = argv.front();
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);

  SpawnSetup s;
  if (const int rc = posix_spawn_file_actions_init(&s.actions); rc != 0)
    fail(program, "posix_spawn_file_actions_init", rc);
  s.has_actions = true;
  if (const int rc = posix_spawnattr_init(&s.attr); rc != 0)
    fail(program, "posix_spawnattr_init", rc);
  s.has_attr = true;
  if (options.own_process_group) {
    int rc = posix_spawnattr_setflags(&s.attr, POSIX_SPAWN_SETPGROUP);
    if (rc == 0) rc = posix_spawnattr_setpgroup(&s.attr, 0);
    if (rc != 0) fail(program, "posix_spawnattr", rc);
  }
  redirect(s, 0, options.in, program);
  redirect(s, 1, options.out, program);
  redirect(s, 2, options.err, program);

  pid_t pid = -1;
  const bool search = program.find('/') == std::string::npos;
  const int rc =
      search ? posix_spawnp(&pid, program.c_str(), &s.actions, &s.attr, args.data(), environ)
             : posix_spawn(&pid, program.c_str(), &s.actions, &s.attr, args.data(), environ);
  if (rc != 0) fail(program, "", rc);

  Child child;
  child.program_ = program;
  child.pid_ = pid;
  for (int k = 0; k < 3; ++k) child.pipes_[k] = std::exchange(s.parent_end[k], -1);
  return child;
}

PipeRead read_pipe(int fd, const std::string& what,
                   std::optional<std::chrono::milliseconds> timeout, char until) {
  PipeRead r;
  const Clock::time_point deadline = timeout ? Clock::now() + *timeout : Clock::time_point::max();
  char buffer[4096];
  while (true) {
    int wait_ms = -1;
    if (timeout) {
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
      if (left.count() <= 0) {
        r.timed_out = true;
        return r;
      }
      wait_ms = static_cast<int>(std::min<long long>(left.count(), 1000 * 1000));
    }
    pollfd p{fd, POLLIN, 0};
    const int ready = ::poll(&p, 1, wait_ms);
    if (ready < 0) {
      if (errno == EINTR) continue;
      fail(what, "poll", errno);
    }
    if (ready == 0) continue;  // the deadline is checked above
    // One byte at a time up to `until`, so that nothing after it is taken from the pipe.
    const ssize_t n = ::read(fd, buffer, until != '\0' ? 1 : sizeof buffer);
    if (n < 0) {
      if (errno == EINTR || errno == EAGAIN) continue;
      fail(what, "read", errno);
    }
    if (n == 0) {
      r.end_of_file = true;
      return r;
    }
    r.text.append(buffer, static_cast<std::size_t>(n));
    if (until != '\0' && r.text.back() == until) return r;
  }
}

std::string find_on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/local/bin:/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string dir = dirs.substr(start, end - start);
    const std::string candidate = (dir.empty() ? std::string(".") : dir) + "/" + program;
    if (::access(candidate.c_str(), X_OK) == 0 && !std::filesystem::is_directory(candidate))
      return candidate;
    start = end + 1;
  }
  return {};
}

}  // namespace gannet
