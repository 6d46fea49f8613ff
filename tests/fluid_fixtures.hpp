#pragma once
// Set-ups shared by the whole-solver fluid tests (tests/test_fluid_*.cpp): water, square blocks
// of particles and polylines of wall nodes.

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <vector>

#include "fluid/fluid_solver.hpp"

namespace gannet::fluid::fixtures {

inline constexpr double kRho = 1000.0;  // kg/m^3

/// The sum of the values, in order.
inline double total(const std::vector<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0);
}

/// A polyline of wall nodes through the given corners, nodes at most `h` apart.
inline WallNodes polyline(const std::vector<std::array<double, 2>>& corners, double h) {
  WallNodes w;
  for (std::size_t c = 0; c + 1 < corners.size(); ++c) {
    const auto [x0, y0] = corners[c];
    const auto [x1, y1] = corners[c + 1];
    const int n = std::max(1, static_cast<int>(std::ceil(std::hypot(x1 - x0, y1 - y0) / h - 1e-9)));
    for (int k = (c == 0 ? 0 : 1); k <= n; ++k) {
      w.x.push_back(x0 + (x1 - x0) * k / n), w.y.push_back(y0 + (y1 - y0) * k / n);
    }
  }
  w.vx.assign(w.x.size(), 0.0), w.vy.assign(w.x.size(), 0.0), w.owner.assign(w.x.size(), 0);
  for (std::size_t i = 0; i + 1 < w.x.size(); ++i) w.segments.push_back({int(i), int(i + 1)});
  return w;
}

inline Particles block(int nx, int ny, double h, double x0, double y0, double vx = 0.0,
                       double vy = 0.0) {
  Particles P;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) P.push_back(x0 + i * h, y0 + j * h, vx, vy);
  return P;
}

inline FluidDef water(double h, double U) {
  FluidDef d;
  d.density = kRho;
  d.viscosity = 1e-3;
  d.spacing = h;
  d.scaling_velocity = U;
  d.domain = {{-1.0, -1.0}, {1.0, 1.0}};
  return d;
}

}  // namespace gannet::fluid::fixtures
