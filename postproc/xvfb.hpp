#pragma once
// An X display for off-screen rendering. Debian's VTK 9.1 is built for GLX only and aborts
// without an X server, so a render first makes sure there is one: the caller's DISPLAY when it
// works, else a private Xvfb that lives as long as this object.

#include <optional>
#include <string>

#include "common/subprocess.hpp"

namespace gannet::postproc {

/// Makes DISPLAY usable for this process while it lives.
/// - DISPLAY set and (for a local ":N") its socket accepting connections: it is used as it is.
/// - Otherwise starts `Xvfb -displayfd 1 -screen 0 1280x1024x24 -nolisten tcp` in a process
///   group of its own: Xvfb takes the first free display number N and, once it accepts
///   connections, writes N to the pipe that is its standard output. After that (up to 5 s) it
///   sets DISPLAY=:N. The destructor stops that Xvfb (SIGTERM, SIGKILL after 2 s) and restores
///   DISPLAY.
/// Throws EnvironmentError (exit 4) saying "apt-get install xvfb xauth" when Xvfb is not
/// installed, and EnvironmentError (with the errno text when the system said why) when it does
/// not start.
class ScopedDisplay {
 public:
  ScopedDisplay();
  ~ScopedDisplay();
  ScopedDisplay(const ScopedDisplay&) = delete;
  ScopedDisplay& operator=(const ScopedDisplay&) = delete;

  /// The display in use, e.g. ":1".
  const std::string& display() const { return display_; }
  /// True when this object started an Xvfb.
  bool started_xvfb() const { return xvfb_.has_value(); }

 private:
  std::string display_;
  std::string previous_;  // the DISPLAY before, restored by the destructor
  bool had_previous_ = false;
  std::optional<Child> xvfb_;  // the Xvfb this object started
};

}  // namespace gannet::postproc
