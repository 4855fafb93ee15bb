#pragma once
// What a run did, for people (the final summary text) and tools
// (--summary-json). Built once after the loop stopped; may allocate.
#include <cstdint>
#include <string>
#include <vector>

#include "stiffrt/firmware_rt/telemetry/events.hpp"

namespace stiffrt::firmware_rt {

struct PercentilesUs {
  double p50 = 0.0, p99 = 0.0, max = 0.0;
};

struct FaultEntry {
  std::int64_t tick = 0;
  std::string reason;
};

// Torque saturation of the paper's kind (a joint clamped at its limit while
// tracking the stiffness): reported, not a fault.
struct JointSaturation {
  int joint = 0;                        // 1-based
  std::uint64_t ticks = 0;              // ticks the joint was clamped
  std::int64_t first_tick = -1;         // first clamped tick (-1: never)
  double predicted_margin_m = 0.0;      // SFR margin the controller predicted the tick before
  int predicted_joint = 0;              // the joint that margin said saturates first (1-based, 0 = none)
};

struct RunSummary {
  std::string config;
  bool lockstep = false;
  bool simulated = false;
  double rate_hz = 0.0;
  std::uint64_t ticks = 0;
  std::uint64_t deadline_misses = 0;
  std::vector<FaultEntry> faults;     // every transition into fault, in order
  std::uint64_t faults_not_listed = 0;  // beyond the fixed list capacity
  Mode final_mode = Mode::kBoot;      // the operating mode when the stop began (active = a healthy run)
  Mode end_mode = Mode::kBoot;        // the mode the loop ended in (shutdown after a completed stop)
  std::string final_reason;           // reason of the last transition
  // Who asked for the stop: "--seconds", "SIGHUP", "stdout closed (EPIPE)"...
  // (cmd_run); empty when the loop ended on its own (a fault's shutdown).
  std::string stop_cause;
  PercentilesUs wake_latency_us;      // wake-up latency (0 in lockstep: virtual time)
  PercentilesUs step_us;              // compute time per tick, measured on CLOCK_MONOTONIC
  std::uint64_t telemetry_published = 0;
  std::uint64_t telemetry_dropped = 0;
  // σ along the disturbance (eq. 8) at the first active tick that has a
  // disturbance direction (given: activation; estimated: once the push
  // passed the estimator's threshold).
  double sigma_initial_m = 0.0;
  double sigma_final_m = 0.0;         // ... at the last active tick before the stop ramp
  // Predicted SFR margin along the displacement: initial = the first active
  // tick with a displacement of at least 1 mm within ~30° of the disturbance
  // direction (before the push the displacement has no meaningful
  // direction), final = the last active tick before the stop ramp.
  double sfr_margin_initial_m = 0.0;
  double sfr_margin_final_m = 0.0;
  double ee_error_max_m = 0.0;        // max |x0 - x| (translation) over active ticks before the stop
  std::vector<double> q_initial_rad;  // at activation (empty if never active)
  std::vector<double> q_final_rad;    // at the last active tick before the stop ramp
  std::vector<double> disturbance_direction;  // the last direction used (task coordinates)
  std::vector<JointSaturation> saturations;   // one per joint
  // Joints the model gives no position limit (URDF continuous): the
  // watchdog has no position-limit check on them. 1-based joint numbers.
  std::vector<int> continuous_joints;
  std::uint64_t active_ticks = 0;
  // The incremental stiffness law, eq. (3): active ticks on which it was
  // re-anchored to the direct law Jᵀ Kc e because the two differed by more
  // than reanchor_bound_Nm (controller.reanchor_bound_Nm), and the largest
  // difference seen before any re-anchor.
  std::uint64_t reanchors = 0;
  double incremental_difference_max_Nm = 0.0;
  double reanchor_bound_Nm = 0.0;
  std::uint64_t can_frames_recorded = 0;
  std::uint64_t can_frames_dropped = 0;
  // Integrity counters read after the loop (cmd_run): a record or a stream
  // of telemetry with holes must say so.
  bool can_recording = false;                 // --record-can was given
  std::uint64_t can_record_write_errors = 0;  // lines that did not reach the file (full disk, /dev/full)
  std::uint64_t telemetry_publish_failures = 0;  // lcm publish() returned an error
  std::uint64_t telemetry_unpublished = 0;       // samples with LCM off
  std::uint64_t commands_accepted = 0;
  std::uint64_t commands_rejected = 0;
  std::uint64_t commands_refused = 0;             // sender not allowed (unsigned from the network, forged, replayed)
  std::uint64_t command_datagrams_malformed = 0;  // no complete LCM small message on the command group
  // Kc refused by the loop's stability bound at the pose (set_stiffness
  // commands and requests to enter active; stiffness_guard.hpp).
  std::uint64_t stiffness_refused = 0;
  // Non-empty when the configured Kc could not be held at the start pose:
  // the config error (file, key, value, bound, why); a start-up failure.
  std::string start_refusal;
  std::uint64_t bus_rx_foreign = 0;          // datagrams from a sender other than the configured peer (udp)
  std::uint64_t bus_rx_malformed = 0;        // undecodable datagrams/frames
  std::uint64_t drive_error_replies = 0;     // feedback with a non-zero drive error code
  std::uint64_t drive_over_temperature_replies = 0;  // feedback above a joint's max_temperature_C
  // Drive temperatures, per joint (index = joint - 1), for drives whose
  // replies carry them (Damiao: MOS and rotor; MIT 8-byte: one): the last
  // reply's and the highest seen, °C. Empty when no drive reports one.
  struct DriveTemperatures {
    int joint = 0;                  // 1-based
    bool has_rotor = false;         // two temperatures (MOS = temperature_C)
    double last_C = 0.0, max_C = 0.0;
    double rotor_last_C = 0.0, rotor_max_C = 0.0;
  };
  std::vector<DriveTemperatures> drive_temperatures;
  // Feedback plausibility (JointBusMap), per joint (index = joint - 1) and in total.
  std::vector<std::uint64_t> feedback_position_jumps;  // position changes the reported velocity does not allow
  std::vector<std::uint64_t> feedback_excess_replies;  // replies beyond one per tick (forged or duplicated)
  // The record lacks frames (write errors or ring drops): the run went on,
  // but its log is incomplete (exit code kExitRecordIncomplete).
  std::uint64_t can_record_stop_dropped = 0;  // frames still queued when the writer gave up at the stop
  std::uint64_t status_lines_dropped = 0;     // status lines stdout had no room for (a stalled reader)
  bool can_record_incomplete() const noexcept {
    return can_recording && (can_record_write_errors > 0 || can_frames_dropped > 0);
  }
};

// Multi-line human summary (ends with a newline).
std::string format_summary_text(const RunSummary& s);
// The --summary-json object (keys in docs/deployment.md, "Running the runtime").
std::string summary_json(const RunSummary& s);
// Writes summary_json to path (common::write_output_file); throws common::OutputError naming it.
void write_summary_json(const RunSummary& s, const std::string& path);

}  // namespace stiffrt::firmware_rt
