#pragma once
// The two verdicts of `stiffrt replay` over a ticked log (replay_log.hpp):
//
// compare_host_frames — the host→drive frames the replayed loop produced
//   against the recorded ones, tick by tick (within a tick, order across
//   frames does not matter: buses interleave differently on a real PC). Bit
//   for bit when nothing changed; otherwise the first divergence (tick,
//   joint, field, both values) and, per joint, how far the commanded torques
//   moved apart.
//
// check_safety — properties any host→drive stream must have, checked on the
//   recorded stream and on the replayed one: no commanded torque above the
//   joint's limit, no step between ticks above limits.torque_rate_Nm_s · period
//   (except a step down into the fault bound: the fault action applies at once),
//   and a reaction to every feedback gap longer than S ticks, S = the joint
//   map's stale_after_ticks (feedback counts as fresh that long) + the
//   config's safety.stale_feedback_ticks (then the watchdog faults): from the
//   gap's first tick + S on, torques never grow again
//   and reach the fault bound (damping_only: fault_torque_fraction · limit;
//   zero_torque: 0) no later than the rate limit allows. One code step of the
//   drive's torque field is allowed everywhere (quantisation).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "stiffrt/drivers/joint_map/joint_bus_map.hpp"
#include "stiffrt/replay/replay_log.hpp"

namespace stiffrt::firmware_rt {

using HostFramesPerTick = std::vector<std::vector<drivers::CanFrame>>;

struct Divergence {
  std::int64_t tick = 0;
  std::optional<std::size_t> joint;  // 0-based
  std::string field;                 // a HostFrameField name, or "frame" / "frame count"
  std::string recorded;
  std::string produced;
};

struct JointTorqueDifference {
  std::size_t compared_ticks = 0;    // ticks where both streams command a torque to this joint
  std::size_t differing_ticks = 0;
  double max_abs_Nm = 0.0;
  double rms_Nm = 0.0;
  std::int64_t max_tick = -1;        // tick of the largest difference
};

struct CompareResult {
  bool bit_exact = true;
  bool within_tolerance = true;      // every difference is a torque within the tolerance
  std::optional<Divergence> first;   // first divergence of any kind
  std::vector<JointTorqueDifference> per_joint;
  std::size_t ticks_compared = 0;
};

CompareResult compare_host_frames(const HostFramesPerTick& recorded, const HostFramesPerTick& produced,
                                  const drivers::JointBusMap& map, double torque_tolerance_Nm);
// The same with a tolerance per joint (0-based; a joint beyond the vector: 0).
CompareResult compare_host_frames(const HostFramesPerTick& recorded, const HostFramesPerTick& produced,
                                  const drivers::JointBusMap& map, const std::vector<double>& tolerance_per_joint_Nm);

// Per joint, the largest change of the commanded torque between two
// consecutive ticks of a stream (ticks that both carry a torque for it):
// what one tick of feedback moved the command by in that session, the
// basis of `stiffrt replay --torque-tolerance-ticks`.
std::vector<double> largest_torque_step_Nm(const HostFramesPerTick& stream, const drivers::JointBusMap& map);

struct SafetyLimits {
  std::vector<double> torque_limit_Nm;   // per joint
  double torque_rate_Nm_s = 0.0;
  double period_s = 0.0;
  int stale_after_ticks = 0;             // joint map: feedback this old is still fresh
  int stale_feedback_ticks = 0;          // safety: this many non-fresh ticks, then fault
  bool fault_zero_torque = false;        // zero_torque, else damping_only
  double fault_torque_fraction = 0.0;
};

struct FeedbackGap {
  std::size_t joint = 0;
  std::int64_t first_tick = 0;           // first tick without feedback
  std::int64_t length_ticks = 0;
  bool open_at_end = false;              // the log ends inside the gap
  bool needs_reaction = false;           // longer than stale_after_ticks + stale_feedback_ticks
  std::int64_t reaction_tick = -1;       // first_tick + that sum: in fault, fault torque, from here on
};

struct SafetyViolation {
  std::int64_t tick = 0;
  std::optional<std::size_t> joint;
  std::string what;
};

struct SafetyResult {
  std::vector<FeedbackGap> gaps;
  std::vector<SafetyViolation> violations;
  std::size_t torque_commands = 0;
};

// The joints' feedback presence per tick, from the log's drive→host frames.
std::vector<std::vector<bool>> feedback_per_tick(const TickedLog& log, const drivers::JointBusMap& map);

// Feedback gaps count only while the host commanded torque to the joint in
// the tick before (a drive that is not commanded is not expected to answer).
SafetyResult check_safety(const HostFramesPerTick& host, const std::vector<std::vector<bool>>& feedback,
                          const drivers::JointBusMap& map, const SafetyLimits& limits);

HostFramesPerTick recorded_host_frames(const TickedLog& log);

}  // namespace stiffrt::firmware_rt
