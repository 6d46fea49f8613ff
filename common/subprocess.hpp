#pragma once
// Child processes, written once: start a program with argv, its standard streams inherited,
// from or to /dev/null, a file or a pipe; wait for it, poll it, signal it. Every failure throws
// a SubprocessError with the errno text. Used by gannet validate (its runs and plot scripts),
// render (ffmpeg, convert) and the private Xvfb.

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace gannet {

/// A child process could not be started, waited for or read: what() is "PROGRAM: STEP: errno
/// text", or "PROGRAM: errno text" when the program itself could not be started (its file or a
/// redirection's file is missing or not executable).
class SubprocessError : public std::runtime_error {
 public:
  SubprocessError(const std::string& what, int error_number)
      : std::runtime_error(what), error_number_(error_number) {}
  /// The errno of the failure.
  int error_number() const { return error_number_; }

 private:
  int error_number_;
};

/// Where one standard stream of a child goes.
struct Redirect {
  enum class Kind {
    inherit,    ///< this process's own stream
    null,       ///< /dev/null
    file,       ///< `path`: read for stdin; created, and replaced or appended to, for stdout/stderr
    pipe,       ///< a pipe to this process: Child::pipe_fd
    to_stdout,  ///< stderr only: wherever stdout goes
  };
  Kind kind = Kind::inherit;
  std::filesystem::path path;  ///< for Kind::file
  bool append = false;         ///< for Kind::file as stdout/stderr: append rather than replace

  static Redirect inherit() { return {}; }
  static Redirect null() { return {Kind::null, {}, false}; }
  static Redirect file(std::filesystem::path p, bool append = false) {
    return {Kind::file, std::move(p), append};
  }
  static Redirect pipe() { return {Kind::pipe, {}, false}; }
  static Redirect to_stdout() { return {Kind::to_stdout, {}, false}; }
};

/// How to start a child.
struct SpawnOptions {
  Redirect in;   ///< its standard input
  Redirect out;  ///< its standard output
  Redirect err;  ///< its standard error
  /// A process group of its own, so that a terminal's ^C reaches this process, not the child.
  bool own_process_group = false;
};

/// How a child ended.
struct ExitStatus {
  int exit_code = -1;  ///< its exit status, -1 when it did not exit normally
  int signal = 0;      ///< the signal that killed it, 0 if none
  bool ok() const { return exit_code == 0; }
  /// "exit 0", "exit 3", "killed by signal 11 (Segmentation fault)" or "did not exit normally".
  std::string describe() const;
};

/// A started child process. Move-only; destroying one that has not been waited for kills it
/// (SIGKILL) and reaps it, so that no child outlives its handle unnoticed.
class Child {
 public:
  Child(Child&& other) noexcept;
  Child& operator=(Child&& other) noexcept;
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child();

  pid_t pid() const { return pid_; }
  /// argv[0], as given to spawn.
  const std::string& program() const { return program_; }
  /// False once wait() or poll() has seen it end.
  bool running() const { return pid_ > 0 && !status_; }

  /// This process's end of the pipe of standard stream `fd` (0, 1 or 2): the write end for 0,
  /// the read end for 1 and 2; -1 when that stream is not a pipe or has been closed.
  int pipe_fd(int fd) const;
  /// Closes this process's end of the pipe of stream `fd` (for stdin: the child sees end of file).
  void close_pipe(int fd);

  /// Waits for the child to end (retrying on EINTR). Throws SubprocessError when waitpid fails,
  /// and forgets the child then: it is not, or no longer, this process's to wait for or signal.
  ExitStatus wait();
  /// Its status when it has ended, nullopt while it runs; never blocks. Throws SubprocessError
  /// when waitpid fails, as wait() does.
  std::optional<ExitStatus> poll();
  /// Sends `signal` to the child while it runs (no-op once it has been reaped). Throws
  /// SubprocessError when kill fails.
  void kill(int signal);

 private:
  friend Child spawn(const std::vector<std::string>& argv, const SpawnOptions& options);
  Child() = default;
  void take(Child& other) noexcept;  // moves other's child into this, which holds none
  void end() noexcept;               // closes the pipes; kills and reaps a running child
  void close_pipes() noexcept;
  [[noreturn]] void forget_and_fail(int error);

  std::string program_;
  pid_t pid_ = -1;
  std::optional<ExitStatus> status_;
  int pipes_[3] = {-1, -1, -1};
};

/// Starts `argv[0] argv[1...]` (argv[0] looked up on PATH when it has no '/'), with this
/// process's environment and the redirections of `options`. @pre argv is not empty.
/// Throws SubprocessError when it cannot be started (missing program, unopenable file, no pipe).
Child spawn(const std::vector<std::string>& argv, const SpawnOptions& options = {});

/// What read_pipe read.
struct PipeRead {
  std::string text;          ///< the bytes read
  bool end_of_file = false;  ///< the other end was closed (the child exited or closed it)
  bool timed_out = false;    ///< `timeout` passed first
};

/// Reads from the pipe `fd` until end of file, until the byte `until` has been read (when it is
/// not '\0'), or until `timeout` passes (nullopt: no limit). Throws SubprocessError naming
/// `what` when poll or read fails.
PipeRead read_pipe(int fd, const std::string& what,
                   std::optional<std::chrono::milliseconds> timeout = std::nullopt,
                   char until = '\0');

/// The full path of `program` found on PATH (or /usr/local/bin:/usr/bin:/bin when PATH is not
/// set), or empty when it is not there.
std::string find_on_path(const std::string& program);

}  // namespace gannet
