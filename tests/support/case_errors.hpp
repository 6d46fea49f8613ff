#pragma once
// Bad-input tests of case files: the message of the InputError a case gives, and whether it
// names the file, the line and the key. Header-only: only tests that link gannet_cases use it.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "cases/case_reader.hpp"
#include "common/error.hpp"
#include "support/support.hpp"

namespace gannet::test {

/// The message of the InputError that reading and resolving the case file at `path` throws;
/// "" and a test failure when there is none.
inline std::string case_error(const fs::path& path,
                              const std::vector<std::string>& overrides = {}) {
  try {
    cases::resolve_case(cases::read_case_file(path, overrides));
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError for:\n" << read_text(path);
  return "";
}

/// Success when `message` names `file` at `line` and the dotted `key`.
inline ::testing::AssertionResult located(const std::string& message, const fs::path& file,
                                          int line, const std::string& key) {
  const std::string where = fmt::format("{}:{}:", file.string(), line),
                    quoted = fmt::format("'{}'", key);
  if (message.find(where) != std::string::npos && message.find(quoted) != std::string::npos)
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "'" << where << "' and " << quoted << " are not both in: " << message;
}

}  // namespace gannet::test
