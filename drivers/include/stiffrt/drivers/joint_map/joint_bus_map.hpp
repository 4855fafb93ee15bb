#pragma once
// Joint space <-> CAN frames for any number of joints on any number of buses.
// Built once at start-up from a JointMapConfig (one MotorProtocol per joint);
// decode/encode/update_freshness are the per-tick calls: noexcept, no heap.
//
// Nothing passes silently: a frame no protocol on its bus recognises, a reply
// naming a drive that is not on that bus, a wrong length, a drive fault code
// and every tick a joint's feedback is stale are counted; feedback is fresh
// only when it was received within stale_after_ticks ticks.
//
// Feedback plausibility (counted per joint; the loop faults when it
// persists, safety_stage.cpp):
//  - a position change between two consecutive replies that the reported
//    velocities do not allow: |q1 - q0| > max(|v0|, |v1|)·Δt + 2·Δq_res +
//    Δv_res·Δt + position_jump_tolerance, with Δt the ticks between the two
//    replies plus one (a reply may be drained a tick late or early) and
//    Δq_res, Δv_res the protocol's quantisation on the joint side. Not
//    checked for protocols without velocity (CiA 402 TPDO1);
//  - more replies than the drive sends: a drive answers once per tick's
//    command, so each tick allows one reply plus those of the ticks that had
//    none, for up to stale_after_ticks of them (delivery jitter, a drive or
//    robot process that fell behind and delivers its backlog at once);
//    every reply beyond is an excess reply (a forged or duplicated frame
//    with the right id). After a prompt reply the allowance is one again.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include "stiffrt/drivers/joint_map/bus_budget.hpp"
#include "stiffrt/drivers/buses/can_frame.hpp"
#include "stiffrt/drivers/joint_map/joint_map_config.hpp"
#include "stiffrt/drivers/protocols/motor_protocol.hpp"

namespace stiffrt::drivers {

inline constexpr std::uint64_t kNeverReceived = std::numeric_limits<std::uint64_t>::max();

// Joint-space feedback of one joint (SI, joint side of the transmission).
struct JointFeedback {
  double position_rad = 0.0;
  double velocity_rad_s = 0.0;
  double torque_Nm = 0.0;
  bool received = false;              // at least one valid reply so far
  std::uint64_t rx_tick = kNeverReceived;  // tick of the last valid reply
  std::int64_t timestamp_ns = 0;      // receive timestamp of the last valid reply
  bool has_velocity = true;           // false: the protocol reports no velocity (CiA 402 TPDO1)
  bool has_status = false;
  double temperature_C = 0.0;         // the drive's (Damiao: MOS) temperature
  bool has_rotor_temperature = false;  // Damiao: the rotor temperature too
  double rotor_temperature_C = 0.0;
  std::uint8_t error_code = 0;        // last drive error code (0 = none)
  bool has_bus_voltage = false;       // the drive reports its bus voltage (MIT 7-byte reply)
  double bus_voltage_V = 0.0;         // drive-side, not transformed by the transmission
  std::uint16_t status_word = 0;      // CiA 402 statusword, Damiao status nibble (0 for MIT)
  bool operational = false;           // the drive applies torque commands (MIT: after any reply)
  bool fd = false;                    // the last reply came as a CAN FD frame
};

struct JointCounters {
  std::uint64_t replies = 0;          // valid replies decoded
  std::uint64_t replies_fd = 0;       // ... of which came as CAN FD frames
  double max_temperature_C = 0.0;     // highest drive (Damiao: MOS) temperature reported
  double max_rotor_temperature_C = 0.0;  // highest rotor temperature reported (Damiao)
  std::uint64_t wrong_length = 0;     // replies naming this joint with a bad length
  std::uint64_t stale_ticks = 0;      // update_freshness() calls that found it stale
  std::uint64_t drive_faults = 0;     // replies with a non-zero error code
  std::uint64_t over_temperature = 0;  // replies above JointConfig::max_temperature_C
  std::uint64_t excess_replies = 0;    // replies beyond one per tick (plus one carried over)
  std::uint64_t position_jumps = 0;    // position changes the reported velocity does not allow
  std::uint64_t commands = 0;         // torque commands encoded
  std::uint64_t commands_clamped = 0;   // outside the motor torque range
  std::uint64_t commands_nonfinite = 0;  // NaN/inf torque: limp command sent
};

struct MapBusCounters {
  std::uint64_t unknown_id = 0;            // no protocol on this bus recognises the CAN id
  std::uint64_t unexpected_drive_id = 0;   // a reply naming a drive not on this bus
  std::uint64_t unattributed_wrong_length = 0;  // a reply too short to name its drive
  std::uint64_t error_frames = 0;          // error frames passed to decode (ignored)
  std::uint64_t bad_bus_index = 0;         // frame.bus not a configured bus
};

enum class BudgetPolicy : std::uint8_t { kRefuse, kWarnOnly };

class JointBusMap {
 public:
  // Start-up: validates, makes the protocols, checks the bus budget. Throws
  // std::runtime_error when a bus is over 100 % and policy is kRefuse.
  explicit JointBusMap(JointMapConfig config, BudgetPolicy policy = BudgetPolicy::kRefuse);

  std::size_t joint_count() const noexcept { return joints_.size(); }
  std::size_t bus_count() const noexcept { return config_.buses.size(); }
  const JointMapConfig& config() const noexcept { return config_; }
  const BudgetReport& budget() const noexcept { return budget_; }
  const MotorProtocol& protocol(std::size_t joint) const noexcept { return *joints_[joint].protocol; }

  // Per tick. frame.bus selects the bus (as set by CanBus::receive).
  void decode(const CanFrame& frame, std::uint64_t tick) noexcept;
  void decode(std::span<const CanFrame> frames, std::uint64_t tick) noexcept;
  // One command frame per joint, then the once-per-bus frames (CiA 402 SYNC),
  // into out (frame.bus = the bus index); returns the number written:
  // frames_per_tick() when out holds that many and torque_Nm has one value
  // per joint, else 0.
  std::size_t encode_torques(std::span<const double> joint_torque_Nm, std::span<CanFrame> out) noexcept;
  std::size_t frames_per_tick() const noexcept { return frames_per_tick_; }
  // Counts stale joints and grants each joint its one reply for the next
  // tick; call once per tick after decoding.
  void update_freshness(std::uint64_t tick) noexcept;
  // The extra position change (rad, joint side) a reply may show beyond what
  // the velocities and the quantisation allow (start-up; default 0.005 rad).
  void set_position_jump_tolerance(double rad) noexcept { position_jump_tolerance_rad_ = rad; }
  // The silence (ticks beyond stale_after_ticks) the loop tolerates before it
  // faults (safety.stale_feedback_ticks): the replies of that many more ticks
  // may arrive as one backlog without counting as excess replies.
  // The whole tolerated silence is credited: a cap of 64 made a robot
  // process that stalled for 100 ms, within a loop's stale budget of 500
  // ticks, deliver its late replies (one per command) as "excess replies".
  void set_reply_backlog_ticks(std::uint32_t ticks) noexcept {
    reply_credit_cap_ =
        static_cast<int>(std::min<std::uint64_t>(2ull + config_.stale_after_ticks + ticks, kMaxReplyCredit + 1)) - 1;
    if (reply_credit_cap_ < 2) reply_credit_cap_ = 2;
  }
  static constexpr int kMaxReplyCredit = 1 << 20;
  double position_jump_tolerance() const noexcept { return position_jump_tolerance_rad_; }
  // Deadlines the loop's schedule skipped (a stall of the loop itself): the
  // position-jump bound counts the time they took, so that a reply after
  // the stall is judged over the time that passed, not over one tick
  // (a loop stalled 20 ms under load saw the arm move 20 ms worth in
  // "one tick" and faulted on implausible feedback).
  void note_skipped_deadlines(std::uint64_t count) noexcept { skipped_deadlines_ += count; }
  // A reply decoded at `tick` was an excess reply or a position jump.
  bool implausible_at(std::size_t joint, std::uint64_t tick) const noexcept {
    return joints_[joint].plausibility.flagged_tick == tick;
  }

  const JointFeedback& feedback(std::size_t joint) const noexcept { return joints_[joint].feedback; }
  std::uint64_t age_ticks(std::size_t joint, std::uint64_t tick) const noexcept;  // kNeverReceived if never
  bool fresh(std::size_t joint, std::uint64_t tick) const noexcept;
  // The joint's last reply reports a drive problem its config says to fault
  // on: an error code (fault_on_drive_error), a temperature above
  // max_temperature_C, or (fault_on_drive_error, protocols whose replies
  // carry the drive state: Damiao) a drive that says it is not enabled. The
  // loop asks only once every drive was operational. noexcept, no heap.
  bool drive_status_fault(std::size_t joint) const noexcept;
  bool all_fresh(std::uint64_t tick) const noexcept;
  const JointCounters& counters(std::size_t joint) const noexcept { return joints_[joint].counters; }
  const MapBusCounters& bus_counters(std::size_t bus) const noexcept { return bus_counters_[bus]; }

  // Start-up / shut-down sequences for every joint (frame.bus set), plus the
  // once-per-bus frames; return the
  // count. Send enable_frames every tick until all_operational().
  std::size_t enable_frames(std::span<CanFrame> out, std::uint64_t tick = 0) const noexcept;
  bool all_operational() const noexcept;
  std::size_t disable_frames(std::span<CanFrame> out) const noexcept;

  // Joint <-> drive conversions (exposed for tools and tests).
  double drive_torque_Nm(std::size_t joint, double joint_torque_Nm) const noexcept;
  JointFeedback to_joint(std::size_t joint, const DriveFeedback& drive) const noexcept;

 private:
  std::size_t append_bus_frames(std::span<CanFrame> out, std::size_t n) const noexcept;

  struct Joint {
    std::unique_ptr<MotorProtocol> protocol;
    std::size_t bus = 0;
    DriveFeedback drive;                // latest drive-side feedback
    JointFeedback feedback;
    JointCounters counters;
    struct Plausibility {
      int reply_credit = 1;            // replies this tick may still bring (up to reply_credit_cap_)
      std::uint64_t flagged_tick = kNeverReceived;  // last tick with an implausible reply
      std::uint64_t rx_period = 0;     // tick + skipped deadlines at the last valid reply
    } plausibility;
  };
  void check_plausibility(std::size_t j, const JointFeedback& next, std::uint64_t tick) noexcept;
  // Joint index by (bus, drive id): fixed table built at start-up.
  static constexpr std::uint16_t kNoJoint = 0xFFFF;
  std::uint16_t lookup(std::size_t bus, std::uint8_t drive_id) const noexcept {
    return by_bus_and_id_[bus * 256u + drive_id];
  }

  JointMapConfig config_;
  BudgetReport budget_;
  std::vector<Joint> joints_;
  std::vector<std::uint16_t> by_bus_and_id_;
  std::vector<std::vector<std::size_t>> joints_on_bus_;
  std::vector<MapBusCounters> bus_counters_;
  std::vector<std::size_t> bus_frame_owners_;  // first joint of each protocol on each bus
  std::size_t frames_per_tick_ = 0;
  double position_jump_tolerance_rad_ = 0.005;
  std::uint64_t skipped_deadlines_ = 0;  // over the run (note_skipped_deadlines)
  int reply_credit_cap_ = 2;  // 1 + stale_after_ticks (+ the backlog ticks), at least 2
};

}  // namespace stiffrt::drivers
