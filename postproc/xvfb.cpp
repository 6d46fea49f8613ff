// ScopedDisplay: a private Xvfb when there is no usable X display (xvfb.hpp).

#include "postproc/xvfb.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <thread>
#include <vector>

namespace gannet::postproc {

namespace {

/// True when the X socket of local display `n` accepts a connection.
bool socket_accepts(int n) {
  const std::string path = fmt::format("/tmp/.X11-unix/X{}", n);
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return false;
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strncpy(addr.sun_path, path.c_str(), sizeof(addr.sun_path) - 1);
  const bool ok = ::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) == 0;
  ::close(fd);
  return ok;
}

/// The display number of a local DISPLAY (":N", ":N.S", "unix:N"), or -1 for any other form.
int local_display_number(const std::string& display) {
  std::string rest;
  if (display.rfind(':', 0) == 0) {
    rest = display.substr(1);
  } else if (display.rfind("unix:", 0) == 0) {
    rest = display.substr(5);
  } else {
    return -1;
  }
  if (rest.empty() || !std::isdigit(static_cast<unsigned char>(rest[0]))) return -1;
  return std::atoi(rest.c_str());
}

}  // namespace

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

ScopedDisplay::ScopedDisplay() {
  if (const char* d = std::getenv("DISPLAY"); d != nullptr) {
    previous_ = d;
    had_previous_ = true;
  }
  if (had_previous_ && !previous_.empty()) {
    const int n = local_display_number(previous_);
    if (n < 0 || socket_accepts(n)) {
      display_ = previous_;
      return;
    }
    std::cerr << fmt::format(
        "gannet: DISPLAY={} does not accept connections; starting a private Xvfb instead\n",
        previous_);
  }

  const std::string xvfb = find_on_path("Xvfb");
  if (xvfb.empty()) {
    throw std::runtime_error(
        "rendering needs an X display: DISPLAY is not set and Xvfb is not installed. "
        "Install it with: apt-get install xvfb xauth");
  }

  for (int n = 91; n < 91 + 200; ++n) {
    const std::string socket_path = fmt::format("/tmp/.X11-unix/X{}", n);
    const std::string lock_path = fmt::format("/tmp/.X{}-lock", n);
    std::error_code ec;
    if (std::filesystem::exists(socket_path, ec) || std::filesystem::exists(lock_path, ec))
      continue;

    const std::string name = fmt::format(":{}", n);
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error(fmt::format("cannot start Xvfb: fork: {}", std::strerror(errno)));
    if (pid == 0) {
      // The child: quiet, no stdin, its own process group so a terminal's ^C reaches us first.
      const int devnull = ::open("/dev/null", O_RDWR);
      if (devnull >= 0) {
        ::dup2(devnull, 0);
        ::dup2(devnull, 1);
        ::dup2(devnull, 2);
      }
      ::setpgid(0, 0);
      std::vector<const char*> argv{xvfb.c_str(), name.c_str(), "-screen", "0", "1280x1024x24",
                                    "-nolisten", "tcp", nullptr};
      ::execv(xvfb.c_str(), const_cast<char* const*>(argv.data()));
      ::_exit(127);
    }

    // Wait up to 5 s for the socket to accept connections, or for the child to give up.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    bool exited = false;
    while (std::chrono::steady_clock::now() < deadline) {
      int status = 0;
      if (::waitpid(pid, &status, WNOHANG) == pid) {
        exited = true;
        break;
      }
      if (socket_accepts(n)) {
        pid_ = pid;
        display_ = name;
        ::setenv("DISPLAY", name.c_str(), 1);
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (!exited) {  // alive but silent for 5 s: stop it and report
      ::kill(pid, SIGTERM);
      ::waitpid(pid, nullptr, 0);
      throw std::runtime_error(fmt::format(
          "Xvfb {} did not accept connections within 5 s (is /tmp/.X11-unix writable?)", name));
    }
    // It exited at once: most likely another server took :N meanwhile; try the next number.
  }
  throw std::runtime_error("cannot start Xvfb: no free display number in :91 to :290");
}

ScopedDisplay::~ScopedDisplay() {
  if (pid_ > 0) {
    ::kill(pid_, SIGTERM);
    int status = 0;
    for (int i = 0; i < 100; ++i) {  // up to 2 s, then insist
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, &status, 0);
    }
    if (had_previous_) {
      ::setenv("DISPLAY", previous_.c_str(), 1);
    } else {
      ::unsetenv("DISPLAY");
    }
  }
}

}  // namespace gannet::postproc
