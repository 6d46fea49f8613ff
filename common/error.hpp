#pragma once
// The tiers of errors: a user error for bad input, exit code 2; a numerical failure that a
// smaller time step did not cure, exit code 3; a failure of the environment (a full disk, a
// missing program, no memory), exit code 4; and GANNET_ASSERT for internal invariants, checked
// in debug builds only. Anything else is a bug, exit code 1.

#include <cassert>
#include <stdexcept>
#include <string>

namespace gannet {

/// Where a bad value came from: a file and line, or a command-line option.
struct SourceLocation {
  std::string file;  ///< file path, or "--set" / "command line"; empty when unknown
  int line = 0;      ///< 1-based line, 0 when unknown
  std::string str() const;
};

/// Bad input (a malformed case file, an impossible parameter, a missing file). Exit code 2.
class InputError : public std::runtime_error {
 public:
  /// @param where the file and line; @param key the dotted key; @param problem what is wrong;
  /// @param fix how to fix it.
  InputError(SourceLocation where, std::string key, std::string problem, std::string fix);
  const SourceLocation& where() const { return where_; }
  const std::string& key() const { return key_; }

 private:
  SourceLocation where_;
  std::string key_;
};

/// A numerical failure: thrown by a step that did not converge or produced a non-finite value.
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The environment failed, not the input nor gannet: a full disk or a read-only folder during a
/// run, a program that is not installed (Xvfb), memory that ran out. Exit code 4. The message
/// names what failed and says how to fix it.
class EnvironmentError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Process exit codes of the gannet command (README, "The command line").
enum ExitCode : int {
  kExitSuccess = 0,
  kExitFailure = 1,        ///< an internal error: a bug
  kExitBadInput = 2,       ///< InputError
  kExitNumerical = 3,      ///< NumericalError, after the retries
  kExitEnvironment = 4,    ///< EnvironmentError
  kExitInterrupted = 130,  ///< SIGINT: a checkpoint was written at the end of the step
  kExitTerminated = 143,   ///< SIGTERM: the same
};

}  // namespace gannet

/// Internal invariant, checked in debug builds only (MFEM_ASSERT).
#define GANNET_ASSERT(cond) assert(cond)
