#include "common/stop_signal.hpp"

#include <csignal>
#include <initializer_list>

namespace gannet {

namespace {

volatile std::sig_atomic_t requested = 0;

extern "C" void on_stop_signal(int signal) {
  if (requested != 0) {
    // The second signal: the default action, now.
    std::signal(signal, SIG_DFL);
    std::raise(signal);
    return;
  }
  requested = signal;
}

}  // namespace

void install_stop_handlers() {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;  // a system call in progress goes on: the step ends normally
  for (const int signal : {SIGTERM, SIGINT}) {
    // A signal ignored from the start stays ignored (a background job of a shell script starts
    // with SIGINT ignored, nohup with SIGHUP), as shells and Python do.
    struct sigaction old {};
    if (sigaction(signal, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    sigaction(signal, &action, nullptr);
  }
}

int stop_requested() {
  return requested;
}

void request_stop(int signal) {
  requested = signal;
}

}  // namespace gannet
