#pragma once
// How `gannet validate` writes numbers: into --set overrides, and into the report's cells.

#include <fmt/format.h>

#include <cmath>
#include <string>
#include <string_view>

namespace gannet::validation {

/// A number as TOML and for --set: the shortest text that reads back exactly.
inline std::string num(double v) {
  return fmt::format("{}", v);
}

/// A pressure, Pa, with its unit: "50 kPa", "2.1 MPa".
inline std::string pressure(double pa) {
  const double a = std::abs(pa);
  if (a >= 1e6) return fmt::format("{:.4g} MPa", pa * 1e-6);
  if (a >= 1e3) return fmt::format("{:.4g} kPa", pa * 1e-3);
  return fmt::format("{:.4g} Pa", pa);
}

/// A fraction as a signed percentage: "+5.82%".
inline std::string signed_percent(double fraction) {
  return fmt::format("{:+.2f}%", 100.0 * fraction);
}

/// "1.0582 (+5.82%)": a ratio to its reference, and its error.
inline std::string ratio_text(double r) {
  return fmt::format("{:.4f} ({})", r, signed_percent(r - 1.0));
}

/// Appends `item` to the list `text`, after `separator` unless the list is empty.
inline void append(std::string& text, std::string_view separator, std::string_view item) {
  if (!text.empty()) text += separator;
  text += item;
}

/// "u0 = 10 m/s", from u0 in m/s.
inline std::string speed_text(double u0) {
  return fmt::format("u0 = {:g} m/s", u0);
}

}  // namespace gannet::validation
