#include "structure/fixed_target.hpp"

#include <stdexcept>

#include "common/serial.hpp"

namespace gannet::structure {

void FixedTarget::set_loads(const std::vector<double>& fx, const std::vector<double>& fy) {
  if (fx.size() != wall_.x.size() || fy.size() != wall_.x.size())
    throw std::invalid_argument(name_ + ": set_loads needs one load per wall node");
  force_ = {0.0, 0.0};
  for (std::size_t i = 0; i < fx.size(); ++i) force_ = force_ + Vec2{fx[i], fy[i]};
}

void FixedTarget::write_state(serial::Writer& out) const {
  out("fx", force_.x), out("fy", force_.y);
}

void FixedTarget::read_state(serial::Reader& in) {
  in("fx", force_.x), in("fy", force_.y);
}

}  // namespace gannet::structure
