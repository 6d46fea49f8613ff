#pragma once
// The run history: one CSV row per step, with a fixed header. Rows are buffered in memory and the
// caller decides when to write the whole file (atomically).

#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace gannet::postproc {

/// A CSV table of doubles with fixed, named columns (units belong in the names, e.g. "t_s").
class History {
 public:
  /// @param columns the header, non-empty unique names without ',', '"' or line breaks;
  /// throws std::invalid_argument otherwise.
  explicit History(std::vector<std::string> columns);

  /// Appends one row; throws std::invalid_argument when row.size() != columns().size() and
  /// std::domain_error naming the column when a value is not finite (the row is not added).
  void add_row(const std::vector<double>& row);

  /// Writes the header and every row to `path` atomically; throws std::runtime_error naming it.
  void write(const std::filesystem::path& path) const;

  /// The header as a CSV line, with its line break.
  std::string header_line() const;
  /// `row` as a CSV line (each value the shortest text that reads back to it), checked as
  /// add_row() checks it, without adding it: for a file that grows row by row.
  std::string format_row(const std::vector<double>& row) const;

  /// The header given at construction.
  const std::vector<std::string>& columns() const { return columns_; }
  /// The number of rows added so far.
  std::size_t rows() const { return columns_.empty() ? 0 : values_.size() / columns_.size(); }
  /// Row `i` (< rows()), in column order; invalidated by add_row.
  std::span<const double> row(std::size_t i) const;
  /// The series of column `name`, one value per row; throws std::out_of_range if there is none.
  std::vector<double> column(std::string_view name) const;

 private:
  std::vector<std::string> columns_;
  std::vector<double> values_;  // row-major, rows() * columns_.size()
};

}  // namespace gannet::postproc
