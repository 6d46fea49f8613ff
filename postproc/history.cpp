#include "postproc/history.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <stdexcept>

#include "postproc/output_file.hpp"

namespace gannet::postproc {

History::History(std::vector<std::string> columns) : columns_(std::move(columns)) {
  if (columns_.empty()) throw std::invalid_argument("history: the header has no column");
  for (std::size_t j = 0; j < columns_.size(); ++j) {
    const auto& name = columns_[j];
    if (name.empty() || name.find_first_of(",\"\r\n") != std::string::npos) {
      throw std::invalid_argument(fmt::format(
          "history: column {} is named '{}'; a name must be non-empty, without ',', '\"' or a "
          "line break",
          j, name));
    }
    if (std::find(columns_.begin(), columns_.begin() + static_cast<std::ptrdiff_t>(j), name) !=
        columns_.begin() + static_cast<std::ptrdiff_t>(j)) {
      throw std::invalid_argument(fmt::format("history: column '{}' appears twice", name));
    }
  }
}

namespace {
void check_row(const std::vector<std::string>& columns, const std::vector<double>& row,
               std::size_t index) {
  if (row.size() != columns.size()) {
    throw std::invalid_argument(
        fmt::format("history: a row of {} values for {} columns", row.size(), columns.size()));
  }
  for (std::size_t j = 0; j < row.size(); ++j) {
    if (!std::isfinite(row[j])) {
      throw std::domain_error(fmt::format("history: column '{}' of row {} is {}, not finite",
                                          columns[j], index, row[j]));
    }
  }
}
}  // namespace

void History::add_row(const std::vector<double>& row) {
  check_row(columns_, row, rows());
  values_.insert(values_.end(), row.begin(), row.end());
}

std::string History::header_line() const {
  return fmt::format("{}\n", fmt::join(columns_, ","));
}

std::string History::format_row(const std::vector<double>& row) const {
  check_row(columns_, row, rows());
  return fmt::format("{}\n", fmt::join(row, ","));
}

std::span<const double> History::row(std::size_t i) const {
  if (i >= rows()) {
    throw std::out_of_range(fmt::format("history: row {} of {}", i, rows()));
  }
  return std::span<const double>(values_).subspan(i * columns_.size(), columns_.size());
}

std::vector<double> History::column(std::string_view name) const {
  const auto it = std::find(columns_.begin(), columns_.end(), name);
  if (it == columns_.end()) {
    throw std::out_of_range(fmt::format("history: no column '{}'", name));
  }
  const auto j = static_cast<std::size_t>(it - columns_.begin());
  std::vector<double> series(rows());
  for (std::size_t i = 0; i < series.size(); ++i) series[i] = values_[i * columns_.size() + j];
  return series;
}

void History::write(const std::filesystem::path& path) const {
  fmt::memory_buffer out;
  auto to = std::back_inserter(out);
  fmt::format_to(to, "{}\n", fmt::join(columns_, ","));
  for (std::size_t i = 0; i < rows(); ++i) fmt::format_to(to, "{}\n", fmt::join(row(i), ","));
  detail::write_text(path, fmt::to_string(out));
}

}  // namespace gannet::postproc
