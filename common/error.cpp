#include "common/error.hpp"

#include <fmt/format.h>

namespace gannet {

std::string SourceLocation::str() const {
  if (file.empty()) return "<unknown>";
  if (line > 0) return fmt::format("{}:{}", file, line);
  return file;
}

InputError::InputError(SourceLocation where, std::string key, std::string problem, std::string fix)
    : std::runtime_error(fmt::format("{}: {}{}{}{}", where.str(),
                                     key.empty() ? "" : "'" + key + "': ", problem,
                                     fix.empty() ? "" : ". ", fix)),
      where_(std::move(where)),
      key_(std::move(key)) {}

}  // namespace gannet
