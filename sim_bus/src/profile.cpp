#include <cmath>
#include <numbers>

#include "stiffrt/sim_bus/sim_config.hpp"

namespace stiffrt::sim_bus {

double Profile::value(double t_s) const noexcept {
  if (t_s < start_s) return 0.0;
  const double t = t_s - start_s;
  switch (shape) {
    case ProfileShape::kConstant:
      return amplitude;
    case ProfileShape::kRamp:
      return std::copysign(std::min(rate_per_s * t, std::abs(amplitude)), amplitude);
    case ProfileShape::kSine:
      return amplitude * std::sin(2.0 * std::numbers::pi * frequency_hz * t);
  }
  return 0.0;
}

}  // namespace stiffrt::sim_bus
