#include "structure/fixed_target.hpp"

#include <stdexcept>

namespace gannet::structure {

void FixedTarget::set_loads(const std::vector<double>& fx, const std::vector<double>& fy) {
  if (fx.size() != wall_.x.size() || fy.size() != wall_.x.size())
    throw std::invalid_argument(name_ + ": set_loads needs one load per wall node");
  force_ = {0.0, 0.0};
  for (std::size_t i = 0; i < fx.size(); ++i) force_ = force_ + Vec2{fx[i], fy[i]};
}

}  // namespace gannet::structure
