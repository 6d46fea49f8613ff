// ScopedDisplay: a private Xvfb when there is no usable X display (xvfb.hpp).

#include "postproc/xvfb.hpp"

#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <stdexcept>
#include <thread>

#include "common/error.hpp"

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

/// Stops an Xvfb cleanly: SIGTERM, so that it removes its socket and lock file, then SIGKILL
/// after 2 s. Never throws; a failure is a warning.
void stop(Child& xvfb) noexcept {
  try {
    xvfb.kill(SIGTERM);
    for (int i = 0; i < 100 && !xvfb.poll(); ++i)  // up to 2 s, then insist
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (xvfb.running()) {
      xvfb.kill(SIGKILL);
      xvfb.wait();
    }
  } catch (const std::exception& e) {
    std::cerr << fmt::format("gannet: warning: stopping the private Xvfb: {}\n", e.what());
  }
}

}  // namespace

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
    throw EnvironmentError(
        "rendering needs an X display: DISPLAY is not set and Xvfb is not installed. "
        "Install it with: apt-get install xvfb xauth");
  }

  // Quiet, no stdin, its own process group so a terminal's ^C reaches us first. With -displayfd
  // Xvfb takes the first free display number itself (its lock files make that safe against
  // other servers starting at the same time) and writes it to fd 1, our pipe, once it is ready.
  SpawnOptions io;
  io.in = Redirect::null();
  io.out = Redirect::pipe();
  io.err = Redirect::null();
  io.own_process_group = true;
  Child child = [&] {
    try {
      return spawn({xvfb, "-displayfd", "1", "-screen", "0", "1280x1024x24", "-nolisten", "tcp"},
                   io);
    } catch (const SubprocessError& e) {
      throw EnvironmentError(fmt::format("cannot start Xvfb: {}", e.what()));
    }
  }();
  const PipeRead got =
      read_pipe(child.pipe_fd(1), "Xvfb -displayfd", std::chrono::seconds(5), '\n');
  child.close_pipe(1);
  std::string number = got.text;
  if (!number.empty() && number.back() == '\n') number.pop_back();
  const bool is_number = !number.empty() && number.size() < 6 &&
                         std::all_of(number.begin(), number.end(),
                                     [](unsigned char c) { return std::isdigit(c) != 0; });
  if (!is_number) {
    std::string how;
    if (got.timed_out) {
      how = "it did not write its display number within 5 s";
    } else if (got.end_of_file && got.text.empty()) {
      // It closed the pipe without a word: it is ending. A moment for its status.
      std::optional<ExitStatus> status;
      for (int i = 0; i < 50 && !(status = child.poll()); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      how = status ? fmt::format("it ended ({}) before it was ready", status->describe())
                   : std::string("it closed its -displayfd pipe before it was ready");
    } else {
      how = fmt::format("it wrote '{}' to -displayfd instead of a display number", number);
    }
    stop(child);
    throw EnvironmentError(fmt::format("cannot start Xvfb: {} (is /tmp/.X11-unix writable?)", how));
  }
  display_ = ":" + number;
  ::setenv("DISPLAY", display_.c_str(), 1);
  xvfb_.emplace(std::move(child));
}

ScopedDisplay::~ScopedDisplay() {
  if (!xvfb_) return;
  stop(*xvfb_);
  xvfb_.reset();
  if (had_previous_) {
    ::setenv("DISPLAY", previous_.c_str(), 1);
  } else {
    ::unsetenv("DISPLAY");
  }
}

}  // namespace gannet::postproc
