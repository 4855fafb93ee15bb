#include "stiffrt/firmware_rt/safety/fault_action.hpp"

#include <algorithm>
#include <cmath>

namespace stiffrt::firmware_rt {

void fault_torque(const FaultActionConfig& config, std::span<const double> qd_rad_s,
                  std::span<const double> tau_limit_Nm, std::span<double> tau_out_Nm) noexcept {
  const std::size_t n = std::min({qd_rad_s.size(), tau_limit_Nm.size(), tau_out_Nm.size()});
  for (std::size_t i = 0; i < tau_out_Nm.size(); ++i) tau_out_Nm[i] = 0.0;
  if (config.action == FaultAction::kZeroTorque) return;
  for (std::size_t i = 0; i < n; ++i) {
    const double qd = qd_rad_s[i];
    const double bound = config.torque_fraction * std::abs(tau_limit_Nm[i]);
    if (!std::isfinite(qd) || !std::isfinite(bound)) continue;
    tau_out_Nm[i] = std::clamp(-config.damping_Nms_rad * qd, -bound, bound);
  }
}

void limit_fault_step(const FaultActionConfig& config, std::span<const double> previous_Nm,
                      std::span<double> tau_out_Nm) noexcept {
  const double step = config.max_step_Nm;
  if (!(step >= 0.0)) return;
  const std::size_t n = std::min(previous_Nm.size(), tau_out_Nm.size());
  for (std::size_t i = 0; i < n; ++i) {
    const double prev = previous_Nm[i];
    const double target = tau_out_Nm[i];  // already within the fault bound
    if (!std::isfinite(prev)) continue;
    // Two moves keep the torque-rate rule: one toward zero (|τ| no larger
    // than before, with the target's sign, so the action still damps: the
    // safe torque applies at once), or a step of at most max_step. Take the
    // one closer to the target: a fault entered from a large active torque
    // drops into the bound at once, a corrupt velocity sample that asks for
    // more torque gets it one step per tick.
    const double toward_zero = std::copysign(std::min(std::abs(target), std::abs(prev)), target);
    const double stepped = prev + std::clamp(target - prev, -step, step);
    tau_out_Nm[i] = std::abs(toward_zero - target) <= std::abs(stepped - target) ? toward_zero : stepped;
  }
}

const char* to_string(FaultAction action) noexcept {
  return action == FaultAction::kZeroTorque ? "zero_torque" : "damping_only";
}

}  // namespace stiffrt::firmware_rt
