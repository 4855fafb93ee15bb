#pragma once
// Per-tick safety checks of the RT loop (issue 6, Safety): stale feedback,
// bursts of missed deadlines, NaN/Inf in the measurements, joint position
// and velocity limits. check() returns the first violated rule as a fault
// with a reason that names the joint (1-based), the value and the limit; the
// loop hands it to SafetyStateMachine::handle(Trigger::kFault, ...).
//
// Stale rule: a joint without fresh feedback is allowed stale_feedback_ticks
// consecutive ticks (the loop keeps its last torque meanwhile, see
// stale_mask); one more and the runtime faults. check() is RT-safe.
#include <array>
#include <cstdint>
#include <span>

#include "stiffrt/firmware_rt/telemetry/events.hpp"
#include "stiffrt/firmware_rt/telemetry/telemetry_samples.hpp"

namespace stiffrt::firmware_rt {

struct WatchdogLimits {
  int n = 0;                     // joints, 1..kMaxJoints
  int stale_feedback_ticks = 5;  // safety.stale_feedback_ticks
  int missed_deadline_burst = 10;  // safety.missed_deadline_burst
  std::array<double, kMaxJoints> q_min_rad{}, q_max_rad{}, qd_max_rad_s{};  // from the robot model
};

struct WatchdogVerdict {
  bool fault = false;
  ReasonText reason;             // set when fault
  std::uint32_t stale_mask = 0;  // bit i: joint i+1 had no fresh feedback this tick
};

struct JointFeedback {
  std::span<const bool> fresh;  // n entries
  std::span<const double> q_rad, qd_rad_s, tau_meas_Nm;
};

class Watchdog {
 public:
  // Throws std::invalid_argument on a bad limit set (start-up).
  explicit Watchdog(const WatchdogLimits& limits);

  WatchdogVerdict check(const JointFeedback& feedback, std::uint64_t consecutive_missed_deadlines) noexcept;
  // After a reset the stale counters start over.
  void reset() noexcept { stale_ticks_.fill(0); }
  int stale_ticks(int joint_index) const noexcept { return stale_ticks_[static_cast<std::size_t>(joint_index)]; }

 private:
  WatchdogLimits limits_;
  std::array<int, kMaxJoints> stale_ticks_{};
};

}  // namespace stiffrt::firmware_rt
