#pragma once
// SIGTERM and SIGINT as a request to stop at the end of the current step (a cluster's
// pre-emption, Ctrl-C): the handler only records the signal; the time loop asks for it between
// steps, writes a checkpoint and exits with 128 + the signal's number. A second signal while the
// first is being served ends the process at once, as the signal's default does.

namespace gannet {

/// Installs the handlers of SIGTERM and SIGINT, except for one that was ignored when the program
/// started (as a shell script's background job starts with SIGINT). Idempotent.
void install_stop_handlers();
/// The signal that asked to stop (SIGTERM or SIGINT), or 0.
int stop_requested();
/// Records `signal` as if it had arrived (for --stop-after, the tests' kill at a given step).
void request_stop(int signal);

}  // namespace gannet
