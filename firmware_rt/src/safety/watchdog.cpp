#include "stiffrt/firmware_rt/safety/watchdog.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace stiffrt::firmware_rt {

Watchdog::Watchdog(const WatchdogLimits& limits) : limits_(limits) {
  if (limits.n < 1 || limits.n > kMaxJoints) {
    throw std::invalid_argument("Watchdog: joint count must be 1.." + std::to_string(kMaxJoints) + ", got " +
                                std::to_string(limits.n));
  }
  if (limits.stale_feedback_ticks < 1 || limits.missed_deadline_burst < 1) {
    throw std::invalid_argument("Watchdog: stale_feedback_ticks and missed_deadline_burst must be >= 1");
  }
  for (int i = 0; i < limits.n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (!(limits.q_min_rad[k] < limits.q_max_rad[k]) || !(limits.qd_max_rad_s[k] > 0.0)) {
      throw std::invalid_argument("Watchdog: joint " + std::to_string(i + 1) +
                                  " needs q_min < q_max and qd_max > 0");
    }
  }
}

namespace {

WatchdogVerdict& fault(WatchdogVerdict& v, int joint_index, std::string_view what, double value,
                       std::string_view expectation) {
  v.fault = true;
  v.reason.assign("joint ");
  v.reason.append_int(joint_index + 1);
  v.reason.append(" ");
  v.reason.append(what);
  v.reason.append(" ");
  v.reason.append_number(value);
  v.reason.append(expectation);
  return v;
}

}  // namespace

WatchdogVerdict Watchdog::check(const JointFeedback& fb, std::uint64_t consecutive_missed_deadlines) noexcept {
  WatchdogVerdict v;
  const int n = limits_.n;
  const auto have = [&](std::span<const double> s) { return static_cast<int>(s.size()) >= n; };
  if (static_cast<int>(fb.fresh.size()) < n || !have(fb.q_rad) || !have(fb.qd_rad_s) || !have(fb.tau_meas_Nm)) {
    v.fault = true;
    v.reason.assign("watchdog: feedback arrays shorter than the joint count");
    return v;
  }

  // Stale counters first, so stale_mask is complete even when another rule fires.
  int worst = -1;
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (fb.fresh[k]) {
      stale_ticks_[k] = 0;
    } else {
      ++stale_ticks_[k];
      v.stale_mask |= std::uint32_t{1} << i;
      if (stale_ticks_[k] > limits_.stale_feedback_ticks && worst < 0) worst = i;
    }
  }

  if (consecutive_missed_deadlines >= static_cast<std::uint64_t>(limits_.missed_deadline_burst)) {
    v.fault = true;
    v.reason.assign("missed deadline burst: ");
    v.reason.append_int(static_cast<long long>(consecutive_missed_deadlines));
    v.reason.append(" consecutive (safety.missed_deadline_burst = ");
    v.reason.append_int(limits_.missed_deadline_burst);
    v.reason.append(")");
    return v;
  }
  if (worst >= 0) {
    v.fault = true;
    v.reason.assign("joint ");
    v.reason.append_int(worst + 1);
    v.reason.append(" feedback stale for ");
    v.reason.append_int(stale_ticks_[static_cast<std::size_t>(worst)]);
    v.reason.append(" ticks (safety.stale_feedback_ticks = ");
    v.reason.append_int(limits_.stale_feedback_ticks);
    v.reason.append(")");
    return v;
  }
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (!fb.fresh[k]) continue;  // old values were checked when they were fresh
    if (!std::isfinite(fb.q_rad[k])) return fault(v, i, "position is", fb.q_rad[k], " (not finite)");
    if (!std::isfinite(fb.qd_rad_s[k])) return fault(v, i, "velocity is", fb.qd_rad_s[k], " (not finite)");
    if (!std::isfinite(fb.tau_meas_Nm[k])) return fault(v, i, "measured torque is", fb.tau_meas_Nm[k], " (not finite)");
  }
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (!fb.fresh[k]) continue;
    if (fb.q_rad[k] < limits_.q_min_rad[k] || fb.q_rad[k] > limits_.q_max_rad[k]) {
      fault(v, i, "position", fb.q_rad[k], " rad outside its limits [");
      v.reason.append_number(limits_.q_min_rad[k]);
      v.reason.append(", ");
      v.reason.append_number(limits_.q_max_rad[k]);
      v.reason.append("] rad");
      return v;
    }
    if (std::abs(fb.qd_rad_s[k]) > limits_.qd_max_rad_s[k]) {
      fault(v, i, "velocity", fb.qd_rad_s[k], " rad/s exceeds its limit ");
      v.reason.append_number(limits_.qd_max_rad_s[k]);
      v.reason.append(" rad/s");
      return v;
    }
  }
  return v;
}

}  // namespace stiffrt::firmware_rt
