#pragma once
// The configured safe torque while in fault (docs/architecture.md): damping only,
// bounded to a fraction of each joint's torque limit, or zero torque. Either
// way the loop then tells the drives to leave motor mode.
#include <span>

namespace stiffrt::firmware_rt {

enum class FaultAction { kDampingOnly, kZeroTorque };

struct FaultActionConfig {
  FaultAction action = FaultAction::kDampingOnly;
  double damping_Nms_rad = 2.0;  // tau_i = -d * qd_i
  double torque_fraction = 0.2;  // |tau_i| <= fraction * tau_limit_i
};

// Writes the fault torque for every joint of tau_out_Nm (all spans the same
// length). A non-finite velocity gives zero torque on that joint. RT-safe.
void fault_torque(const FaultActionConfig& config, std::span<const double> qd_rad_s,
                  std::span<const double> tau_limit_Nm, std::span<double> tau_out_Nm) noexcept;

const char* to_string(FaultAction action) noexcept;

}  // namespace stiffrt::firmware_rt
