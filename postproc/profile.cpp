#include "postproc/profile.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <iterator>
#include <stdexcept>

#include "postproc/output_file.hpp"

namespace gannet::postproc {

void write_profile_csv(const std::filesystem::path& path, std::span<const double> s,
                       std::span<const double> x, std::span<const double> y,
                       std::span<const double> p) {
  const std::array<std::span<const double>, 4> columns{s, x, y, p};
  const std::array<const char*, 4> names{"s", "x", "y", "p"};
  for (std::size_t j = 0; j < columns.size(); ++j) {
    if (columns[j].size() != s.size()) {
      throw std::invalid_argument(fmt::format("profile '{}': {} has {} values, s has {}",
                                              path.string(), names[j], columns[j].size(),
                                              s.size()));
    }
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (!std::isfinite(columns[j][i])) {
        throw std::domain_error(fmt::format("profile '{}': {}[{}] is {}, not finite", path.string(),
                                            names[j], i, columns[j][i]));
      }
    }
  }
  fmt::memory_buffer out;
  auto to = std::back_inserter(out);
  fmt::format_to(to, "s,x,y,p\n");
  for (std::size_t i = 0; i < s.size(); ++i) {
    fmt::format_to(to, "{},{},{},{}\n", s[i], x[i], y[i], p[i]);
  }
  detail::write_text(path, fmt::to_string(out));
}

std::string profile_file_name(const std::string& probe, double time_s) {
  if (probe.empty() || probe.find_first_of("/\\") != std::string::npos) {
    throw std::invalid_argument(
        fmt::format("profile: probe name '{}' must be non-empty, without '/' or '\\'", probe));
  }
  if (!std::isfinite(time_s) || time_s < 0.0) {
    throw std::invalid_argument(
        fmt::format("profile '{}': time {} s must be finite and non-negative", probe, time_s));
  }
  return fmt::format("{}_{:08d}.csv", probe, std::llround(time_s * 1e6));
}

}  // namespace gannet::postproc
