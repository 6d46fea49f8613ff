#pragma once
// The gannet command line: run, render, validate and sweep (README, "Commands"), with every error
// mapped to an exit code. The gannet program is this function; a program that adds target types
// of its own (examples/custom_target/) registers them, then calls it.

namespace gannet::cli {

/// Parses the command line and runs its command. Returns the exit code (common/error.hpp).
int main(int argc, char** argv);

}  // namespace gannet::cli
