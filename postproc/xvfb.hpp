#pragma once
// An X display for off-screen rendering. Debian's VTK 9.1 is built for GLX only and aborts
// without an X server, so a render first makes sure there is one: the caller's DISPLAY when it
// works, else a private Xvfb that lives as long as this object.

#include <string>
#include <sys/types.h>

namespace gannet::postproc {

/// Makes DISPLAY usable for this process while it lives.
/// - DISPLAY set and (for a local ":N") its socket accepting connections: it is used as it is.
/// - Otherwise starts `Xvfb :N -screen 0 1280x1024x24 -nolisten tcp` on the first free N from
///   91 up, waits (up to 5 s) until /tmp/.X11-unix/XN accepts connections, and sets DISPLAY=:N.
///   The destructor stops that Xvfb and restores DISPLAY.
/// Throws std::runtime_error saying "apt-get install xvfb xauth" when Xvfb is not installed, and
/// std::runtime_error when it does not start.
class ScopedDisplay {
 public:
  ScopedDisplay();
  ~ScopedDisplay();
  ScopedDisplay(const ScopedDisplay&) = delete;
  ScopedDisplay& operator=(const ScopedDisplay&) = delete;

  /// The display in use, e.g. ":91".
  const std::string& display() const { return display_; }
  /// True when this object started an Xvfb.
  bool started_xvfb() const { return pid_ > 0; }

 private:
  std::string display_;
  std::string previous_;  // the DISPLAY before, restored by the destructor
  bool had_previous_ = false;
  pid_t pid_ = -1;
};

/// The full path of `program` found on PATH, or empty when it is not there.
std::string find_on_path(const std::string& program);

}  // namespace gannet::postproc
