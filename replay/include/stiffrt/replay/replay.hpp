#pragma once
// `stiffrt replay`: a recorded CAN session fed back through the runtime.
//
// The config is the one the session ran with, minus its simulated robot: the
// joint map's buses become in-process loopback buses, and the replay stands
// on the far side of them. Per tick, in virtual time (lockstep): the log's
// drive→host frames of that tick go onto the buses, Runtime::tick() runs,
// and whatever it sent is this tick's produced host→drive frames. Nothing
// but the log reaches the loop, so with the same config and code the
// produced stream is the recorded one bit for bit.
//
// A run that was stopped (SIGTERM, --seconds) is not stopped on the bus, so
// the stop is inferred from the recorded stream's tail: it ends with a run
// of disable-only ticks starting at tick D. A loop in hold or active ramps
// its torque to zero over R = safety.shutdown_ramp_s · rate ticks first (the
// ramp's last tick sends zero), so its stop came at D − R − 1; a loop in
// fault or connect disables at once, so its stop came at D. The replay asks
// for the stop at whichever of the two fits the replayed loop's mode then.
// `stop_tick` overrides.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "stiffrt/firmware_rt/telemetry/events.hpp"
#include "stiffrt/replay/replay_check.hpp"
#include "stiffrt/replay/replay_log.hpp"
#include "stiffrt/firmware_rt/reporting/run_summary.hpp"
#include "stiffrt/firmware_rt/configuration/runtime_config.hpp"

namespace stiffrt::firmware_rt {

struct ReplayOptions {
  std::optional<std::int64_t> stop_tick;   // ask for the stop before this tick; nullopt: infer
  bool never_stop = false;                 // do not ask for a stop at all
};

struct ReplayRun {
  HostFramesPerTick produced;              // per log tick
  std::vector<Mode> mode_after_tick;       // the replayed loop's mode after each tick
  std::int64_t stop_tick = -1;             // where the stop was asked for (-1: never)
  std::size_t frames_fed = 0;
  std::size_t error_frames_not_fed = 0;    // the loopback bus carries no error frames
  std::vector<double> torque_limits_Nm;    // the model's, per joint
  RunSummary summary;
};

// Start-up errors (config, model, joint map) propagate as the runtime throws them.
ReplayRun replay_through_runtime(const RuntimeConfig& config, const TickedLog& log, const ReplayOptions& options);

// The config the replay runs: no simulated robot, loopback buses named
// `loopback:<prefix><bus index>` (unique per process and call).
RuntimeConfig replay_config(const RuntimeConfig& config, const std::string& bus_prefix);

// The safety limits the config, its joint map and the model imply.
SafetyLimits safety_limits_of(const RuntimeConfig& config, const drivers::JointMapConfig& joint_map,
                              const std::vector<double>& torque_limits_Nm);

struct InferredStop {
  std::int64_t disable_tick = 0;      // D: first of the trailing disable-only ticks
  std::int64_t ramp_start_tick = 0;   // D − R − 1 (clamped at 0)
};

// From the tail of the recorded stream; nullopt when it does not end with
// disable frames (a log cut while the loop ran).
std::optional<InferredStop> infer_stop(const HostFramesPerTick& recorded, const drivers::JointBusMap& map,
                                       std::int64_t ramp_ticks);

// The replayed loop's state machine against every feedback gap that needs a
// reaction: in fault no later than the gap's reaction tick.
std::vector<SafetyViolation> check_fault_reaction(const std::vector<FeedbackGap>& gaps,
                                                  const std::vector<Mode>& mode_after_tick);

// The --out log: fed frames as R and produced frames as T, stamped with the
// log's tick times (so it replays again).
std::vector<drivers::LogRecord> replay_output_records(const TickedLog& log, const ReplayRun& run,
                                                      const drivers::JointMapConfig& joint_map);

}  // namespace stiffrt::firmware_rt
