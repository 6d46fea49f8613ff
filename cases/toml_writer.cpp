#include "cases/toml_writer.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace gannet::cases {

std::string toml_number(double v) {
  std::string s = fmt::format("{}", v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string toml_vec(Vec2 v) {
  return fmt::format("[{}, {}]", toml_number(v.x), toml_number(v.y));
}

std::string toml_points(const std::vector<Vec2>& points) {
  std::vector<std::string> v;
  for (const Vec2 p : points) v.push_back(toml_vec(p));
  return fmt::format("[{}]", fmt::join(v, ", "));
}

std::string toml_quoted(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      out += fmt::format("\\u{:04X}", static_cast<unsigned char>(c));
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string toml_bool(bool b) {
  return b ? "true" : "false";
}

void TomlWriter::table(std::string_view header) {
  text_ += fmt::format("\n{}\n", header);
}

void TomlWriter::line(std::string_view key, const std::string& value, std::string_view comment) {
  text_ += comment.empty() ? fmt::format("{} = {}\n", key, value)
                           : fmt::format("{} = {}  # {}\n", key, value, comment);
}

}  // namespace gannet::cases
