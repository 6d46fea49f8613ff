#pragma once
// The two tiers of errors: a user error for bad input, exit code 2; a numerical
// failure that a smaller time step did not cure, exit code 3; and GANNET_ASSERT for internal
// invariants, checked in debug builds only.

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

/// Process exit codes of the gannet command (docs/design.md).
enum ExitCode : int { kExitSuccess = 0, kExitFailure = 1, kExitBadInput = 2, kExitNumerical = 3 };

}  // namespace gannet

/// Internal invariant, checked in debug builds only (MFEM_ASSERT).
#define GANNET_ASSERT(cond) assert(cond)
