#include "validation/metrics.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gannet::validation {

using postproc::check_window;

double rms_difference(std::span<const double> ta, std::span<const double> ya, double start_a,
                      std::span<const double> tb, std::span<const double> yb, double start_b,
                      double duration, std::size_t points) {
  if (!(duration > 0.0) || points < 2)
    throw std::domain_error("rms_difference: needs duration > 0 and at least 2 points");
  check_window(ta, start_a, start_a + duration, "rms_difference, first curve");
  check_window(tb, start_b, start_b + duration, "rms_difference, second curve");
  const double ds = duration / static_cast<double>(points - 1);
  double sum = 0.0;
  for (std::size_t k = 0; k < points; ++k) {
    // The last sample sits exactly on the window's end, which rounding may push past it.
    const double s = k + 1 == points ? duration : ds * static_cast<double>(k);
    const double d = interpolate(ta, ya, std::min(start_a + s, ta.back())) -
                     interpolate(tb, yb, std::min(start_b + s, tb.back()));
    sum += (k == 0 || k + 1 == points ? 0.5 : 1.0) * d * d;
  }
  return std::sqrt(sum * ds / duration);
}

double max_relative_drift(std::span<const double> y, std::span<const double> reference) {
  if (y.empty() || y[0] == 0.0 || y.size() != reference.size())
    throw std::invalid_argument(
        "max_relative_drift: needs a non-zero first value and a reference of the same size");
  double worst = 0.0;
  for (std::size_t k = 0; k < y.size(); ++k)
    if (std::abs(y[k] - reference[k]) > std::abs(worst)) worst = y[k] - reference[k];
  return worst / std::abs(y[0]);
}

std::optional<double> first_time_below(std::span<const double> t, std::span<const double> y,
                                       double from, double level) {
  if (t.empty() || from > t.back()) return std::nullopt;
  if (from >= t.front() && interpolate(t, y, from) < level) return from;
  for (std::size_t i = 0; i + 1 < t.size(); ++i) {
    if (t[i + 1] <= from || !(y[i + 1] < level)) continue;
    // y crosses the level inside [max(from, t[i]), t[i+1]].
    const double lo = std::max(from, t[i]);
    const double ylo = t[i + 1] > t[i] && lo > t[i] ? interpolate(t, y, lo) : y[i];
    if (ylo < level) return lo;
    const double s = (ylo - level) / (ylo - y[i + 1]);
    return lo + s * (t[i + 1] - lo);
  }
  return std::nullopt;
}

std::optional<ProfileDifference> max_profile_difference(std::span<const double> x,
                                                        std::span<const double> p,
                                                        std::span<const double> x_ref,
                                                        std::span<const double> p_ref,
                                                        double x_max) {
  std::optional<ProfileDifference> best;
  for (std::size_t i = 0; i < x.size() && i < p.size(); ++i) {
    const double ax = std::abs(x[i]);
    if (!(ax < x_max) || x_ref.empty() || ax < x_ref.front() || ax > x_ref.back()) continue;
    const double d = std::abs(p[i] - interpolate(x_ref, p_ref, ax));
    if (!best) best = ProfileDifference{};
    ++best->samples;
    if (d >= best->value) best->value = d, best->at = x[i];
  }
  return best;
}

std::map<std::string, Series> parse_series(const std::string& text, const std::string& source,
                                           bool from_zero, const std::string& time) {
  std::map<std::string, Series> series;
  bool header = false;
  postproc::for_each_csv_row(text, source, [&](int number, const std::vector<std::string>& fields) {
    if (!header) {
      if (fields != std::vector<std::string>{"series", time, "value"})
        throw std::runtime_error(fmt::format("{}:{}: the header is '{}', not 'series,{},value'",
                                             source, number, fmt::join(fields, ","), time));
      header = true;
      return;
    }
    if (fields.size() != 3 || fields[0].empty())
      throw std::runtime_error(
          fmt::format("{}:{}: {} fields, not series,t,value", source, number, fields.size()));
    Series& s = series[fields[0]];
    s.t.push_back(postproc::parse_csv_number(fields[1], source, number, "t"));
    s.value.push_back(postproc::parse_csv_number(fields[2], source, number, "value"));
  });
  if (from_zero)
    for (auto& [name, s] : series) s.value = offset_from_first(s.value);
  return series;
}

std::vector<double> offset_from_first(std::span<const double> y) {
  std::vector<double> out(y.begin(), y.end());
  if (!out.empty()) {
    const double first = out.front();
    for (double& v : out) v -= first;
  }
  return out;
}

std::optional<SampledRms> rms_at_samples(std::span<const double> t, std::span<const double> y,
                                         std::span<const double> t_ref,
                                         std::span<const double> y_ref) {
  if (t.empty()) return std::nullopt;
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < t_ref.size() && i < y_ref.size(); ++i) {
    if (!(t_ref[i] >= t.front() && t_ref[i] <= t.back())) continue;
    const double d = interpolate(t, y, t_ref[i]) - y_ref[i];
    sum += d * d;
    ++n;
  }
  if (n == 0) return std::nullopt;
  return SampledRms{std::sqrt(sum / static_cast<double>(n)), n};
}

std::optional<SampledRms> mean_abs_at_samples(std::span<const double> t, std::span<const double> y,
                                              std::span<const double> t_ref,
                                              std::span<const double> y_ref, double from,
                                              double to) {
  if (t.empty()) return std::nullopt;
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < t_ref.size() && i < y_ref.size(); ++i) {
    if (!(t_ref[i] >= std::max(from, t.front()) && t_ref[i] <= std::min(to, t.back()))) continue;
    sum += std::abs(interpolate(t, y, t_ref[i]) - y_ref[i]);
    ++n;
  }
  if (n == 0) return std::nullopt;
  return SampledRms{sum / static_cast<double>(n), n};
}

double Split::smaller_share() const {
  return total > 0.0 ? std::min(left_area, right_area) / total : 0.0;
}

Split split_of(std::span<const double> area, std::span<const double> cx,
               std::span<const double> cy) {
  Split s;
  std::size_t first = area.size(), second = area.size();  // the two largest
  for (std::size_t k = 0; k < area.size(); ++k) {
    s.total += area[k];
    if (first == area.size() || area[k] > area[first])
      second = first, first = k;
    else if (second == area.size() || area[k] > area[second])
      second = k;
  }
  for (std::size_t k = 0; k < area.size(); ++k)
    if (k != first && k != second) ++s.spray_count, s.spray_area += area[k];
  if (second == area.size()) {
    if (first != area.size())
      s.left_area = area[first], s.left_cx = cx[first], s.left_cy = cy[first];
    return s;
  }
  const std::size_t l = cx[first] <= cx[second] ? first : second;
  const std::size_t r = l == first ? second : first;
  s.left_area = area[l], s.left_cx = cx[l], s.left_cy = cy[l];
  s.right_area = area[r], s.right_cx = cx[r], s.right_cy = cy[r];
  return s;
}

}  // namespace gannet::validation
