#pragma once
#include <limits>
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
  // The safety action must not itself break the torque-rate rule: from the
  // torque last sent it moves at most this far per tick (set from
  // limits.torque_rate_Nm_s x the loop period). One corrupt velocity sample
  // drove the damping action to its bound in one tick (0.6 N·m > 0.2 N·m).
  double max_step_Nm = std::numeric_limits<double>::infinity();
};

// Writes the fault torque for every joint of tau_out_Nm (all spans the same
// length). A non-finite velocity gives zero torque on that joint. RT-safe.
void fault_torque(const FaultActionConfig& config, std::span<const double> qd_rad_s,
                  std::span<const double> tau_limit_Nm, std::span<double> tau_out_Nm) noexcept;

// From previous_Nm (the torque last sent) toward tau_out_Nm (the fault
// torque), joint by joint, by a move the torque-rate rule allows: a step of
// at most config.max_step_Nm, or one that does not grow |τ| (into the fault
// bound, which `stiffrt replay` accepts as the safe torque applying at once).
// RT-safe.
void limit_fault_step(const FaultActionConfig& config, std::span<const double> previous_Nm,
                      std::span<double> tau_out_Nm) noexcept;

const char* to_string(FaultAction action) noexcept;

}  // namespace stiffrt::firmware_rt
