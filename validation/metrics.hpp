#pragma once
// The numbers `gannet validate` measures on a run's history.csv and profiles/: RMS differences of
// curves, drifts, level crossings, profile differences, reference series; the CSV reader, first
// contact, means, integrals and the peak are postproc/time_series.hpp's, shared with gannet
// sweep. Plain functions of plain arrays, tested on synthetic data with known answers
// (tests/test_validate.cpp).

#include <cstddef>
#include <filesystem>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "postproc/time_series.hpp"

namespace gannet::validation {

using postproc::find_peak;
using postproc::first_nonzero_time;
using postproc::integrate;
using postproc::interpolate;
using postproc::parse_table;
using postproc::Peak;
using postproc::read_table;
using postproc::step_integral;
using postproc::Table;
using postproc::time_mean;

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
/// '#' and blank lines skipped, the header `series,<time>,value`, then rows `name,t,value`. With
/// `from_zero`, each series' first value (in file order) is subtracted from all of its values,
/// so that every series starts at 0. Throws std::runtime_error naming `source` and the line.
std::map<std::string, Series> parse_series(const std::string& text, const std::string& source,
                                           bool from_zero = true, const std::string& time = "t");

/// y less its first value; empty for empty y.
std::vector<double> offset_from_first(std::span<const double> y);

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

/// The mean of |y(t_ref[i]) - y_ref[i]| over the reference samples with t_ref[i] in [from, to]
/// and inside [t.front(), t.back()], y interpolated linearly; nullopt when none is.
std::optional<SampledRms> mean_abs_at_samples(std::span<const double> t, std::span<const double> y,
                                              std::span<const double> t_ref,
                                              std::span<const double> y_ref, double from,
                                              double to);

/// One frame of fragments.csv as two halves and spray: the two largest fragments by area (the
/// halves, `left` the one whose centroid has the smaller x) and every other (the spray).
struct Split {
  double total = 0.0;                        ///< the frame's fluid area, m^2
  double left_area = 0.0, right_area = 0.0;  ///< m^2 (0 for a missing half)
  double left_cx = 0.0, left_cy = 0.0, right_cx = 0.0, right_cy = 0.0;  ///< centroids, m
  std::size_t spray_count = 0;
  double spray_area = 0.0;  ///< m^2
  /// The smaller half's share of the total (0 with fewer than two fragments).
  double smaller_share() const;
};

/// The split of the fragments (area, cx, cy, one entry per fragment) of one frame.
Split split_of(std::span<const double> area, std::span<const double> cx,
               std::span<const double> cy);

}  // namespace gannet::validation
