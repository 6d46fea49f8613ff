#pragma once
// Writing a case back as TOML, every value explicit, in a form that reads back exactly
// (case.resolved.toml).

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/vec2.hpp"

namespace gannet::cases {

/// A double as TOML text that reads back exactly (the shortest round-trip form, always a float).
std::string toml_number(double v);
/// [x, y] as TOML.
std::string toml_vec(Vec2 v);
/// [[x, y], ...] as TOML.
std::string toml_points(const std::vector<Vec2>& points);
/// A string as a TOML basic string, escaped.
std::string toml_quoted(std::string_view s);
/// true or false.
std::string toml_bool(bool b);

/// The text of a TOML document, a line at a time.
class TomlWriter {
 public:
  /// "[name]" or "[[name]]", after an empty line.
  void table(std::string_view header);
  /// key = value (value already TOML text), with an optional "# comment" (its unit).
  void line(std::string_view key, const std::string& value, std::string_view comment = {});
  /// Text as it is (a comment line).
  void raw(std::string_view text) { text_ += text; }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

}  // namespace gannet::cases
