#pragma once
// Fixed-size telemetry samples the RT loop fills and pushes into the rings of
// TelemetryRings; the telemetry thread turns them into LCM messages
// (firmware_rt/lcmtypes/*.lcm). Everything is trivially copyable, sized for
// the largest robot (kMaxJoints) and task (kMaxTaskDim).
#include <array>
#include <cstdint>

#include "stiffrt/firmware_rt/telemetry/events.hpp"
#include "stiffrt/firmware_rt/tick/spsc_ring.hpp"
#include "stiffrt/firmware_rt/safety/stiffness_check.hpp"
#include "stiffrt/firmware_rt/tick/tick_timing.hpp"

namespace stiffrt::firmware_rt {

inline constexpr int kMaxJoints = 8;  // = core::kMaxDof

struct JointStateSample {
  std::int64_t seq = 0;  // set by TelemetryProducer
  std::int64_t tick = 0;
  double t_s = 0.0;
  Mode mode = Mode::kBoot;
  std::int32_t n = 0;  // joints in use, <= kMaxJoints
  std::array<double, kMaxJoints> q_rad{}, qd_rad_s{}, tau_meas_Nm{}, tau_cmd_Nm{};
  std::array<bool, kMaxJoints> saturated{}, stale{};
  std::array<double, kMaxJoints> drive_temperature_C{}, rotor_temperature_C{};  // rotor: NaN if not reported
};

struct CartesianStateSample {
  std::int64_t seq = 0;
  std::int64_t tick = 0;
  double t_s = 0.0;
  std::int32_t m = 0;  // task dimension, <= kMaxTaskDim
  std::array<double, kMaxTaskDim> x{}, x0{}, error{}, f{}, disturbance_dir{};
  double sigma_m = 0.0;                                   // SFE extent along the disturbance
  std::array<double, kMaxTaskDim> sfe_semi_axes_m{};       // descending
  std::array<std::array<double, kMaxTaskDim>, kMaxTaskDim> sfe_axes{};  // sfe_axes[i] = axis i
  double sfr_margin_m = 0.0;
  std::int32_t saturating_joint = 0;  // 1-based; 0 = none
};

// The input-integrity counters of the buses and the joint map, summed over
// buses and joints (feedback_integrity.hpp): in every timing_stats message and
// in the summary.
struct FeedbackIntegrity {
  std::uint64_t bus_rx_foreign = 0;        // datagrams from a sender other than the configured peer (dropped)
  std::uint64_t bus_rx_malformed = 0;      // undecodable datagrams/frames
  std::uint64_t drive_error_replies = 0;   // replies with a non-zero drive error code
  std::uint64_t drive_over_temperature_replies = 0;
  std::uint64_t feedback_position_jumps = 0;  // position changes the reported velocity does not allow
  std::uint64_t feedback_excess_replies = 0;  // replies beyond one per tick (forged or duplicated)
};

struct TimingSample {
  std::int64_t seq = 0;
  std::int64_t tick = 0;
  double t_s = 0.0;
  TimingSummary timing{};
  std::uint64_t telemetry_dropped = 0;
  std::uint64_t reanchors = 0;  // eq. (3) re-anchored to the direct law since start (RunSummary::reanchors)
  FeedbackIntegrity integrity{};
};

// The rings between the RT loop (producer of the first four), the command
// thread (producer of command_events) and the telemetry thread (consumer of
// all). Large: allocate once at start-up (std::make_unique).
struct TelemetryRings {
  SpscRing<JointStateSample, 1024> joint_state;
  SpscRing<CartesianStateSample, 256> cartesian_state;
  SpscRing<TimingSample, 64> timing;
  EventRing events;          // RT thread: state machine and watchdog events
  EventRing command_events;  // command thread: accepted/rejected commands

  std::uint64_t dropped() const noexcept {
    return joint_state.dropped() + cartesian_state.dropped() + timing.dropped() + events.dropped() +
           command_events.dropped();
  }
};

// RT-side helper: stamps per-channel sequence numbers before pushing, so a
// sample dropped in a full ring shows up as a gap on the LCM channel.
class TelemetryProducer {
 public:
  explicit TelemetryProducer(TelemetryRings& rings) noexcept : rings_(rings) {}

  bool push(JointStateSample& s) noexcept {
    s.seq = joint_seq_++;
    return rings_.joint_state.try_push(s);
  }
  bool push(CartesianStateSample& s) noexcept {
    s.seq = cartesian_seq_++;
    return rings_.cartesian_state.try_push(s);
  }
  bool push(TimingSample& s) noexcept {
    s.seq = timing_seq_++;
    s.telemetry_dropped = rings_.dropped();
    return rings_.timing.try_push(s);
  }
  EventRing& events() noexcept { return rings_.events; }  // hand to SafetyStateMachine

 private:
  TelemetryRings& rings_;
  std::int64_t joint_seq_ = 0, cartesian_seq_ = 0, timing_seq_ = 0;
};

}  // namespace stiffrt::firmware_rt
