#include "postproc/colour_map.hpp"

#include <fmt/format.h>

#include <vtkColorSeries.h>
#include <vtkColorTransferFunction.h>
#include <vtkNew.h>

#include <algorithm>
#include <cmath>

namespace gannet::postproc {

double quantile(std::vector<double>& v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(std::lround(q * static_cast<double>(v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

double nice_step(double x) {
  const double decade = std::pow(10.0, std::floor(std::log10(x)));
  for (const double m : {1.0, 2.0, 2.5, 5.0})
    if (m * decade >= x * (1.0 - 1e-9)) return m * decade;
  return 10.0 * decade;
}

ColourScale make_colour_scale(RenderField field, std::optional<std::array<double, 2>> range,
                              double robust) {
  ColourScale s;
  double step = 0.0;
  robust = robust > 0.0 && std::isfinite(robust) ? robust : 1.0;
  if (range) {
    s.lo = (*range)[0], s.hi = (*range)[1];
    step = nice_step((s.hi - s.lo) / 5.0);
  } else if (field == RenderField::kPressure) {
    step = nice_step(robust / 3.0);  // about three round steps either side of 0
    s.hi = step * std::ceil(robust / step * (1.0 - 1e-9));
    s.lo = -s.hi;
  } else {
    step = nice_step(robust / 4.0);
    s.lo = 0.0, s.hi = step * std::ceil(robust / step * (1.0 - 1e-9));
  }
  const double big = std::max(std::abs(s.lo), std::abs(s.hi));
  if (field == RenderField::kPressure) {
    s.unit = big >= 1e6 ? 1e6 : big >= 1e3 ? 1e3 : 1.0;
    s.title = fmt::format("pressure [{}]", s.unit == 1e6 ? "MPa" : s.unit == 1e3 ? "kPa" : "Pa");
  } else {
    s.title = "speed [m/s]";
  }
  for (double t = step * std::ceil(s.lo / step - 1e-9); t <= s.hi + 1e-9 * step; t += step)
    s.ticks.push_back((std::abs(t) < 1e-9 * step ? 0.0 : t) / s.unit);
  return s;
}

std::vector<Rgb> continuous_colours(RenderField field, double lo, double hi, int n) {
  vtkNew<vtkColorTransferFunction> ctf;
  if (field == RenderField::kPressure) {
    ctf->SetColorSpaceToDiverging();
    const double cool[3] = {0.230, 0.299, 0.754}, warm[3] = {0.706, 0.016, 0.150};
    // Across 0: the end points at -m and +m, so that 0 is the neutral middle.
    const double a = lo < 0.0 && hi > 0.0 ? -std::max(-lo, hi) : lo;
    const double b = lo < 0.0 && hi > 0.0 ? std::max(-lo, hi) : hi;
    ctf->AddRGBPoint(a, cool[0], cool[1], cool[2]);
    ctf->AddRGBPoint(b, warm[0], warm[1], warm[2]);
  } else {
    vtkNew<vtkColorSeries> series;
    series->SetColorScheme(vtkColorSeries::BREWER_SEQUENTIAL_BLUE_PURPLE_9);
    ctf->SetColorSpaceToLab();
    const int first = 2, last = series->GetNumberOfColors() - 1;  // 0 and 1: near white
    for (int k = first; k <= last; ++k) {
      const vtkColor3ub c = series->GetColor(k);
      ctf->AddRGBPoint(lo + (hi - lo) * (k - first) / double(last - first), c.GetRed() / 255.0,
                       c.GetGreen() / 255.0, c.GetBlue() / 255.0);
    }
  }
  std::vector<Rgb> colours(static_cast<std::size_t>(std::max(n, 2)));
  for (std::size_t k = 0; k < colours.size(); ++k)
    ctf->GetColor(lo + (hi - lo) * static_cast<double>(k) / static_cast<double>(colours.size() - 1),
                  colours[k].data());
  return colours;
}

Rgb fragment_colour(std::size_t k) {
  vtkNew<vtkColorSeries> series;
  series->SetColorScheme(vtkColorSeries::BREWER_QUALITATIVE_DARK2);
  const vtkColor3ub c =
      series->GetColor(static_cast<int>(k % static_cast<std::size_t>(series->GetNumberOfColors())));
  return {c.GetRed() / 255.0, c.GetGreen() / 255.0, c.GetBlue() / 255.0};
}

}  // namespace gannet::postproc
