#pragma once
// Last stage before encoding: clamp each commanded torque to its joint limit
// (a clamp is the paper's saturation, reported per joint, not a fault), then
// limit its change per tick to limits.torque_rate_Nm_s * period. A non-finite
// command never reaches a drive: the joint repeats its previous output and
// is flagged (the watchdog faults on it). apply() is RT-safe.
#include <array>
#include <cstdint>
#include <span>

#include "stiffrt/firmware_rt/telemetry/telemetry_samples.hpp"

namespace stiffrt::firmware_rt {

struct TorqueLimitReport {
  std::uint32_t saturated_mask = 0;     // bit i: joint i+1 was clamped at its limit
  std::uint32_t rate_limited_mask = 0;  // bit i: joint i+1 was slowed by the rate limit
  std::uint32_t non_finite_mask = 0;    // bit i: joint i+1's command was NaN/Inf
};

class TorqueLimiter {
 public:
  // tau_limit_Nm: one positive finite limit per joint (1..kMaxJoints);
  // rate_limit_Nm_s > 0; period_s > 0. Throws std::invalid_argument (start-up).
  TorqueLimiter(std::span<const double> tau_limit_Nm, double rate_limit_Nm_s, double period_s);

  // In place on n() torques. The previous output starts at zero.
  TorqueLimitReport apply(std::span<double> tau_Nm) noexcept;
  // Sets the previous output (e.g. the torque in effect when a mode starts).
  void set_previous(std::span<const double> tau_Nm) noexcept;

  int n() const noexcept { return n_; }
  double limit_Nm(int joint_index) const noexcept { return limit_Nm_[static_cast<std::size_t>(joint_index)]; }
  double max_step_Nm() const noexcept { return max_step_Nm_; }

 private:
  int n_;
  std::array<double, kMaxJoints> limit_Nm_{};
  std::array<double, kMaxJoints> previous_Nm_{};
  double max_step_Nm_;
};

}  // namespace stiffrt::firmware_rt
