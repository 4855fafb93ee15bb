#include "telemetry/lcm_conversions.hpp"

#include <algorithm>

namespace stiffrt::firmware_rt::detail {

namespace {
template <typename Array>
std::vector<double> first(const Array& a, int n) {
  return std::vector<double>(a.begin(), a.begin() + n);
}
}  // namespace

stiffrt_lcm::joint_state to_lcm(const JointStateSample& s) {
  const int n = std::clamp<int>(s.n, 0, kMaxJoints);
  stiffrt_lcm::joint_state m;
  m.seq = s.seq;
  m.tick = s.tick;
  m.t_s = s.t_s;
  m.mode = static_cast<std::int8_t>(s.mode);
  m.n = n;
  m.q_rad = first(s.q_rad, n);
  m.qd_rad_s = first(s.qd_rad_s, n);
  m.tau_meas_Nm = first(s.tau_meas_Nm, n);
  m.tau_cmd_Nm = first(s.tau_cmd_Nm, n);
  m.saturated.assign(s.saturated.begin(), s.saturated.begin() + n);
  m.stale.assign(s.stale.begin(), s.stale.begin() + n);
  m.drive_temperature_C = first(s.drive_temperature_C, n);
  m.rotor_temperature_C = first(s.rotor_temperature_C, n);
  return m;
}

stiffrt_lcm::cartesian_state to_lcm(const CartesianStateSample& s) {
  const int dim = std::clamp<int>(s.m, 0, kMaxTaskDim);
  stiffrt_lcm::cartesian_state m;
  m.seq = s.seq;
  m.tick = s.tick;
  m.t_s = s.t_s;
  m.m = dim;
  m.x = first(s.x, dim);
  m.x0 = first(s.x0, dim);
  m.error = first(s.error, dim);
  m.f = first(s.f, dim);
  m.disturbance_dir = first(s.disturbance_dir, dim);
  m.sigma_m = s.sigma_m;
  m.sfe_semi_axes_m = first(s.sfe_semi_axes_m, dim);
  m.sfe_axes.resize(static_cast<std::size_t>(dim));
  for (int i = 0; i < dim; ++i) m.sfe_axes[static_cast<std::size_t>(i)] = first(s.sfe_axes[static_cast<std::size_t>(i)], dim);
  m.sfr_margin_m = s.sfr_margin_m;
  m.saturating_joint = s.saturating_joint;
  return m;
}

stiffrt_lcm::timing_stats to_lcm(const TimingSample& s) {
  stiffrt_lcm::timing_stats m;
  m.seq = s.seq;
  m.tick = s.tick;
  m.t_s = s.t_s;
  m.wake_latency_p50_us = s.timing.wake_latency_p50_us;
  m.wake_latency_p99_us = s.timing.wake_latency_p99_us;
  m.wake_latency_max_us = s.timing.wake_latency_max_us;
  m.compute_p50_us = s.timing.compute_p50_us;
  m.compute_p99_us = s.timing.compute_p99_us;
  m.compute_max_us = s.timing.compute_max_us;
  m.deadline_misses = static_cast<std::int64_t>(s.timing.deadline_misses);
  m.ticks = static_cast<std::int64_t>(s.timing.ticks);
  m.reanchors = static_cast<std::int64_t>(s.reanchors);
  m.telemetry_dropped = static_cast<std::int64_t>(s.telemetry_dropped);
  m.telemetry_publish_failures = 0;  // the publisher fills these four
  m.can_record_written = 0;
  m.can_record_dropped = 0;
  m.can_record_write_errors = 0;
  m.commands_accepted = 0;  // ... and these four (the command receiver's)
  m.commands_rejected = 0;
  m.commands_refused = 0;
  m.command_datagrams_malformed = 0;
  m.bus_rx_foreign = static_cast<std::int64_t>(s.integrity.bus_rx_foreign);
  m.bus_rx_malformed = static_cast<std::int64_t>(s.integrity.bus_rx_malformed);
  m.drive_error_replies = static_cast<std::int64_t>(s.integrity.drive_error_replies);
  m.drive_over_temperature_replies = static_cast<std::int64_t>(s.integrity.drive_over_temperature_replies);
  m.feedback_position_jumps = static_cast<std::int64_t>(s.integrity.feedback_position_jumps);
  m.feedback_excess_replies = static_cast<std::int64_t>(s.integrity.feedback_excess_replies);
  return m;
}

stiffrt_lcm::event to_lcm(const EventSample& s, std::int64_t seq) {
  stiffrt_lcm::event m;
  m.seq = seq;
  m.tick = s.tick;
  m.kind = static_cast<std::int8_t>(s.kind);
  m.from_mode = static_cast<std::int8_t>(s.from_mode);
  m.mode = static_cast<std::int8_t>(s.mode);
  m.reason = std::string(s.reason.view());
  return m;
}

}  // namespace stiffrt::firmware_rt::detail
