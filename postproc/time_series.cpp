#include "postproc/time_series.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace gannet::postproc {

namespace {

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

std::string trim(std::string s) {
  const auto blank = [](unsigned char c) { return std::isspace(c) != 0; };
  while (!s.empty() && blank(static_cast<unsigned char>(s.back()))) s.pop_back();
  std::size_t i = 0;
  while (i < s.size() && blank(static_cast<unsigned char>(s[i]))) ++i;
  return s.substr(i);
}

/// The segment [i, i+1] of the non-decreasing t that holds tq: the last i with t[i] <= tq.
std::size_t segment_of(std::span<const double> t, double tq) {
  const auto it = std::upper_bound(t.begin(), t.end(), tq);
  const std::size_t i = static_cast<std::size_t>(it - t.begin());
  return i == 0 ? 0 : std::min(i - 1, t.size() - 2);
}

}  // namespace

void check_window(std::span<const double> t, double a, double b, const char* what) {
  if (t.empty() || !(a >= t.front()) || !(b <= t.back()) || !(a <= b))
    throw std::domain_error(
        t.empty() ? fmt::format("{}: no samples", what)
                  : fmt::format("{}: the window [{:.6g}, {:.6g}] is not inside the samples "
                                "[{:.6g}, {:.6g}]",
                                what, a, b, t.front(), t.back()));
}

double parse_csv_number(const std::string& f, const std::string& source, int line,
                        std::string_view column) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(f.c_str(), &end);
  if (f.empty() || end != f.c_str() + f.size() || errno == ERANGE)
    throw std::runtime_error(
        fmt::format("{}:{}: '{}' in column '{}' is not a number", source, line, f, column));
  return v;
}

void for_each_csv_row(const std::string& text, const std::string& source,
                      const std::function<void(int, const std::vector<std::string>&)>& row) {
  std::istringstream in(text);
  std::string line;
  int number = 0;
  bool any = false;
  while (std::getline(in, line)) {
    ++number;
    line = trim(line);
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> fields = split_fields(line);
    for (auto& f : fields) f = trim(f);
    row(number, fields);
    any = true;
  }
  if (!any) throw std::runtime_error(fmt::format("{}: no header line", source));
}

const std::vector<double>& Table::column(std::string_view name) const {
  for (std::size_t c = 0; c < columns.size(); ++c)
    if (columns[c] == name) return data[c];
  throw std::out_of_range(fmt::format("{}: no column '{}'", source, name));
}

bool Table::has(std::string_view name) const {
  return std::find(columns.begin(), columns.end(), name) != columns.end();
}

Table parse_table(const std::string& text, const std::string& source) {
  Table table;
  table.source = source;
  for_each_csv_row(text, source, [&](int number, const std::vector<std::string>& fields) {
    if (table.columns.empty()) {
      table.columns = fields;
      table.data.resize(table.columns.size());
      return;
    }
    if (fields.size() != table.columns.size())
      throw std::runtime_error(fmt::format("{}:{}: {} fields, but the header has {}", source,
                                           number, fields.size(), table.columns.size()));
    for (std::size_t c = 0; c < fields.size(); ++c)
      table.data[c].push_back(parse_csv_number(fields[c], source, number, table.columns[c]));
  });
  return table;
}

Table read_table(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot read it", path.string()));
  std::ostringstream text;
  text << in.rdbuf();
  return parse_table(text.str(), path.string());
}

std::optional<double> first_nonzero_time(std::span<const double> t, std::span<const double> y) {
  for (std::size_t i = 0; i < t.size() && i < y.size(); ++i)
    if (y[i] != 0.0) return t[i];
  return std::nullopt;
}

double interpolate(std::span<const double> x, std::span<const double> y, double xq) {
  check_window(x, xq, xq, "interpolate");
  if (x.size() == 1) return y[0];
  const std::size_t i = segment_of(x, xq);
  const double dx = x[i + 1] - x[i];
  if (dx <= 0.0) return y[i + 1];
  const double s = (xq - x[i]) / dx;
  return (1.0 - s) * y[i] + s * y[i + 1];
}

double integrate(std::span<const double> t, std::span<const double> y, double a, double b) {
  check_window(t, a, b, "integrate");
  double sum = 0.0;
  for (std::size_t i = 0; i + 1 < t.size(); ++i) {
    const double lo = std::max(a, t[i]), hi = std::min(b, t[i + 1]);
    if (!(hi > lo)) continue;
    const double dt = t[i + 1] - t[i];
    const auto at = [&](double tq) { return y[i] + (y[i + 1] - y[i]) * (tq - t[i]) / dt; };
    sum += 0.5 * (hi - lo) * (at(lo) + at(hi));
  }
  return sum;
}

double step_integral(std::span<const double> t, std::span<const double> y) {
  if (t.size() != y.size())
    throw std::invalid_argument(
        fmt::format("step_integral: {} times but {} values", t.size(), y.size()));
  double sum = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i) sum += y[i] * (t[i] - t[i - 1]);
  return sum;
}

double time_mean(std::span<const double> t, std::span<const double> y, double a, double b) {
  if (!(b > a))
    throw std::domain_error(fmt::format("time_mean: an empty window [{:.6g}, {:.6g}]", a, b));
  return integrate(t, y, a, b) / (b - a);
}

Peak find_peak(std::span<const double> t, std::span<const double> y) {
  if (y.empty() || t.size() != y.size())
    throw std::invalid_argument(
        fmt::format("find_peak: {} times and {} values", t.size(), y.size()));
  const auto it = std::max_element(y.begin(), y.end());
  const std::size_t i = static_cast<std::size_t>(it - y.begin());
  return {*it, t[i], i};
}

}  // namespace gannet::postproc
