#pragma once
// The numbers `gannet validate` measures on a run's history.csv and profiles/: first contact,
// time means and integrals (trapezoid), RMS differences of curves, drifts, level crossings, and
// the CSV reader that reads them back. Plain functions of plain arrays, tested on synthetic data
// with known answers (tests/test_validate.cpp).

#include <cstddef>
#include <filesystem>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace gannet::validation {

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

/// The time-weighted mean of y over [a, b], a < b: integrate(t, y, a, b) / (b - a).
double time_mean(std::span<const double> t, std::span<const double> y, double a, double b);

/// The RMS difference of two curves over a common window of `duration` (> 0) after their own
/// start times: sqrt((1/duration) * integral over [0, duration] of (ya(start_a + s) -
/// yb(start_b + s))^2 ds), both interpolated linearly onto `points` (>= 2) uniform samples and
/// integrated by the trapezoid rule. In the unit of y. Throws std::domain_error when a window
/// is not inside its curve's samples.
double rms_difference(std::span<const double> ta, std::span<const double> ya, double start_a,
                      std::span<const double> tb, std::span<const double> yb, double start_b,
                      double duration, std::size_t points = 4001);

/// The largest relative drift from a reference, signed: (y[k] - reference[k]) / |y[0]| for the
/// k that maximises |y[k] - reference[k]|. The fluid area's reference is the fluid the
/// particles stand for (history.csv `reference_volume`): A(0) until fluid leaves the domain
/// box. Throws std::invalid_argument when y is empty, y[0] is 0 or the sizes differ.
double max_relative_drift(std::span<const double> y, std::span<const double> reference);

/// The first time at or after `from` where y falls below `level`, interpolated linearly between
/// the samples; `from` itself when y(from) < level already; nullopt when it never does.
std::optional<double> first_time_below(std::span<const double> t, std::span<const double> y,
                                       double from, double level);

/// What max_profile_difference found.
struct ProfileDifference {
  double value = 0.0;       ///< max |p - p_ref|, in the unit of p
  double at = 0.0;          ///< the x where it occurs, in the unit of x
  std::size_t samples = 0;  ///< how many samples were compared
};

/// The largest |p(x) - p_ref(|x|)| over the samples with |x| < x_max, p_ref interpolated in the
/// reference table (x_ref increasing, from 0: a profile symmetric about x = 0). Samples beyond
/// the reference's range are skipped; nullopt when no sample counts.
std::optional<ProfileDifference> max_profile_difference(std::span<const double> x,
                                                        std::span<const double> p,
                                                        std::span<const double> x_ref,
                                                        std::span<const double> p_ref,
                                                        double x_max);

/// One series of a reference curve: its times and values, in the file's order.
struct Series {
  std::vector<double> t;
  std::vector<double> value;
};

/// Parses a reference of named series (tests/data/antoci2007_gate_tip.csv): lines starting with
/// '#' and blank lines skipped, the header `series,t,value`, then rows `name,t,value`. Each
/// series' first value (in file order) is subtracted from all of its values, so that every
/// series starts at 0. Throws std::runtime_error naming `source` and the line.
std::map<std::string, Series> parse_series(const std::string& text, const std::string& source);

/// y less its first value; empty for empty y.
std::vector<double> offset_from_first(std::span<const double> y);

/// What find_peak found.
struct Peak {
  double value = 0.0;     ///< the largest y
  double t = 0.0;         ///< its time (the first, when it is reached more than once)
  std::size_t index = 0;  ///< its sample
};

/// The largest sample of y and its time. Throws std::invalid_argument when there are no
/// samples or t and y differ in size.
Peak find_peak(std::span<const double> t, std::span<const double> y);

/// What rms_at_samples found.
struct SampledRms {
  double value = 0.0;       ///< sqrt(mean of (y(t_ref[i]) - y_ref[i])^2), in the unit of y
  std::size_t samples = 0;  ///< how many reference samples were inside [t.front(), t.back()]
};

/// The RMS difference of the curve (t, y), interpolated linearly, against the reference samples
/// (t_ref, y_ref) at the reference's own times; samples outside [t.front(), t.back()] are skipped.
/// nullopt when none is inside.
std::optional<SampledRms> rms_at_samples(std::span<const double> t, std::span<const double> y,
                                         std::span<const double> t_ref,
                                         std::span<const double> y_ref);

}  // namespace gannet::validation
