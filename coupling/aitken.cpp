#include "coupling/aitken.hpp"

#include "common/aitken.hpp"
#include "common/error.hpp"
#include "common/serial.hpp"

namespace gannet::coupling {

Aitken::Aitken(const AitkenDef& def) : def_(def), omega_(def.initial_omega) {
  GANNET_ASSERT(def.initial_omega > 0.0 && def.initial_omega <= 1.0);
}

void Aitken::begin_step() {
  omega_ = def_.initial_omega;
  has_last_ = false;
}

InterfaceVector Aitken::next(const InterfaceVector& x, const InterfaceVector& h) {
  GANNET_ASSERT(x.size() == h.size());
  const std::size_t n = x.size();
  std::vector<double> r(n);
  for (std::size_t i = 0; i < n; ++i) r[i] = h[i] - x[i];
  if (has_last_) {
    GANNET_ASSERT(last_residual_.size() == n);
    double num = 0.0, den = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double dr = r[i] - last_residual_[i];
      num += last_residual_[i] * dr;
      den += dr * dr;
    }
    // Unbounded: a strong added-mass coupling needs factors far under 0.1. Two equal residuals
    // leave no secant, and the last factor stays.
    omega_ = aitken_factor(omega_, num, den, AitkenRule{});
  }
  InterfaceVector out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = x[i] + omega_ * r[i];
  last_residual_ = std::move(r);
  has_last_ = true;
  return out;
}

void Aitken::end_step(const InterfaceVector& /*x*/, const InterfaceVector& /*h*/) {
  // Aitken keeps nothing across steps: the next step starts again from the initial omega.
  has_last_ = false;
}

void Aitken::reset() {
  begin_step();
}

void Aitken::write_state(serial::Writer& out) const {
  out("omega", omega_), out("last_residual", last_residual_), out("has_last", has_last_);
}

void Aitken::read_state(serial::Reader& in) {
  in("omega", omega_), in("last_residual", last_residual_), in("has_last", has_last_);
}

}  // namespace gannet::coupling
