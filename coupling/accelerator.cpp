#include "coupling/accelerator.hpp"

#include <algorithm>
#include <cmath>

#include "common/error.hpp"

namespace gannet::coupling {

double relative_residual(const InterfaceVector& x, const InterfaceVector& h, double floor) {
  GANNET_ASSERT(x.size() == h.size() && floor >= 0.0);
  double r2 = 0.0, h2 = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double r = h[i] - x[i];
    r2 += r * r;
    h2 += h[i] * h[i];
  }
  if (r2 == 0.0) return 0.0;
  return std::sqrt(r2) / std::max(std::sqrt(h2), floor);
}

}  // namespace gannet::coupling
