#include "structure/target.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace gannet::structure {

void throw_invalid(const std::string& who, const DefProblem& p) {
  throw std::invalid_argument(who + ": " + (p.field.empty() ? "" : p.field + " ") + p.problem);
}

std::optional<DefProblem> check_monitors(const std::vector<MonitorDef>& monitors) {
  for (std::size_t i = 0; i < monitors.size(); ++i) {
    const MonitorDef& m = monitors[i];
    if (m.name.empty() || m.name.find('.') != std::string::npos)
      return DefProblem{
          "monitor",
          fmt::format("{}: the name must be non-empty and without dots, not '{}'", i + 1, m.name),
          "Give each monitor a name such as \"tip\"; it names history columns"};
    if (!std::isfinite(m.at.x) || !std::isfinite(m.at.y))
      return DefProblem{"monitor", fmt::format("'{}': at must be finite", m.name),
                        "Give at as [x, y] in m"};
    for (std::size_t j = 0; j < i; ++j)
      if (monitors[j].name == m.name)
        return DefProblem{"monitor", fmt::format("'{}' names two monitors", m.name),
                          "Give each monitor a unique name"};
  }
  return std::nullopt;
}

}  // namespace gannet::structure
