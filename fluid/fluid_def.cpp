#include "fluid/fluid_def.hpp"

#include <fmt/format.h>

#include <cmath>

namespace gannet::fluid {

std::string check(const FluidDef& d) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(d.density)) return fmt::format("density must be > 0 kg/m^3, not {}", d.density);
  if (!positive(d.viscosity)) return fmt::format("viscosity must be > 0 Pa s, not {}", d.viscosity);
  if (!positive(d.spacing)) return fmt::format("spacing must be > 0 m, not {}", d.spacing);
  if (!positive(d.alpha)) return fmt::format("alpha must be > 0, not {}", d.alpha);
  if (!positive(d.omega)) return fmt::format("omega must be > 0, not {}", d.omega);
  if (!(d.gamma > 0.0 && d.gamma < 1.0))
    return fmt::format("gamma must be in (0, 1), not {}", d.gamma);
  if (!(d.contact_distance > 0.0 && d.contact_distance < d.alpha))
    return fmt::format("contact_distance must be in (0, alpha), not {}", d.contact_distance);
  if (!(d.initial_contact_distance >= 0.0 && d.initial_contact_distance < d.alpha))
    return fmt::format("initial_contact_distance must be in [0, alpha), not {}",
                       d.initial_contact_distance);
  if (!(d.mass_correction >= 0.0 && d.mass_correction <= 1.0))
    return fmt::format("mass_correction must be in [0, 1], not {}", d.mass_correction);
  if (!positive(d.scaling_velocity))
    return fmt::format("scaling_velocity must be > 0 m/s, not {}", d.scaling_velocity);
  if (!(d.picard_tolerance > 0.0 && d.picard_tolerance < 1.0))
    return fmt::format("picard_tolerance must be in (0, 1), not {}", d.picard_tolerance);
  if (d.picard_max_iterations < 1)
    return fmt::format("picard_max_iterations must be >= 1, not {}", d.picard_max_iterations);
  if (!(d.domain.lo.x < d.domain.hi.x && d.domain.lo.y < d.domain.hi.y))
    return "the domain box must have lo < hi in x and y";
  if (!std::isfinite(d.gravity.x) || !std::isfinite(d.gravity.y)) return "gravity must be finite";
  if (!(d.nominal_dt >= 0.0) || !std::isfinite(d.nominal_dt))
    return fmt::format("nominal_dt must be >= 0 s, not {}", d.nominal_dt);
  if (!positive(d.sound_speed))
    return fmt::format("sound_speed must be > 0 m/s, not {}", d.sound_speed);
  if (!(d.tait_exponent >= 1.0) || !std::isfinite(d.tait_exponent))
    return fmt::format("tait_exponent must be >= 1, not {}", d.tait_exponent);
  return {};
}

}  // namespace gannet::fluid
