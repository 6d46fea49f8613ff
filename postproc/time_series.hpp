#pragma once
// A run's CSV files read back (history.csv, a profile), and the numbers measured on their time
// series: first contact, interpolation, time means and integrals (trapezoid, and per step), the
// peak. Plain functions of plain arrays, for gannet validate and the summaries of gannet sweep
// (run_summary.hpp); tested on synthetic data with known answers (tests/test_validate.cpp).

#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace gannet::postproc {

/// A CSV table of numbers with a header line, read back from a run (history.csv, a profile).
struct Table {
  std::string source;                     ///< where it was read from, for messages
  std::vector<std::string> columns;       ///< the header
  std::vector<std::vector<double>> data;  ///< data[c][r]: column c, row r
  /// The values of column `name`; throws std::out_of_range naming the column and the source.
  const std::vector<double>& column(std::string_view name) const;
  bool has(std::string_view name) const;
  std::size_t rows() const { return data.empty() ? 0 : data.front().size(); }
};

/// Parses CSV text: a header line, then rows of numbers with as many fields. Lines starting with
/// '#' and blank lines are skipped. Throws std::runtime_error naming `source` and the line.
Table parse_table(const std::string& text, const std::string& source);
/// Reads and parses the CSV file at `path`; throws std::runtime_error naming it.
Table read_table(const std::filesystem::path& path);

/// Calls row(line number, trimmed fields) for every line of a CSV text that is neither blank nor
/// a '#' comment, the header first; throws std::runtime_error naming `source` when there is no
/// line at all.
void for_each_csv_row(const std::string& text, const std::string& source,
                      const std::function<void(int, const std::vector<std::string>&)>& row);
/// One CSV field as a number; throws std::runtime_error naming the source, line and column.
double parse_csv_number(const std::string& field, const std::string& source, int line,
                        std::string_view column);

/// First contact: the first t[i] with y[i] != 0 (a probe's pressure, Pa), s; nullopt when y is
/// zero throughout. @pre t.size() == y.size().
std::optional<double> first_nonzero_time(std::span<const double> t, std::span<const double> y);

/// The piecewise-linear interpolant of the samples (x, y) at xq. x is non-decreasing (repeated
/// values allowed: the later sample wins). Throws std::domain_error when xq is outside
/// [x.front(), x.back()] or there are no samples.
double interpolate(std::span<const double> x, std::span<const double> y, double xq);

/// The integral over [a, b] (a <= b, in the unit of t) of the piecewise-linear interpolant of
/// (t, y): the trapezoid rule, with the window's ends interpolated. t is non-decreasing (a
/// repeated time is a segment of zero length). Throws std::domain_error when [a, b] is not
/// inside [t.front(), t.back()].
double integrate(std::span<const double> t, std::span<const double> y, double a, double b);

/// The integral of a quantity that holds over each step: sum over i >= 1 of y[i] (t[i] - t[i-1]),
/// in the unit of y times t. A history row's force is the implicit Euler reaction of the step
/// that ends at t[i], so this is the impulse the discrete momentum balance sees. The trapezoid
/// rule would spread an impact spike over the neighbouring steps, and overstates it when they
/// are longer (after a retry at dt/2). Throws std::invalid_argument when the sizes differ.
double step_integral(std::span<const double> t, std::span<const double> y);

/// Throws std::domain_error, naming `what`, unless [a, b] is a window inside the samples t.
void check_window(std::span<const double> t, double a, double b, const char* what);

/// The time-weighted mean of y over [a, b], a < b: integrate(t, y, a, b) / (b - a).
double time_mean(std::span<const double> t, std::span<const double> y, double a, double b);

/// What find_peak found.
struct Peak {
  double value = 0.0;     ///< the largest y
  double t = 0.0;         ///< its time (the first, when it is reached more than once)
  std::size_t index = 0;  ///< its sample
};

/// The largest sample of y and its time. Throws std::invalid_argument when there are no
/// samples or t and y differ in size.
Peak find_peak(std::span<const double> t, std::span<const double> y);

}  // namespace gannet::postproc
