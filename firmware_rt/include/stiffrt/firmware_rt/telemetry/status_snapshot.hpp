#pragma once
// The live status of the loop, pushed by the RT thread about ten times a
// second into a small SPSC ring and printed by a non-RT thread as one line
// (format_status_line): mode, loop rate, wake-up p99, compute p99, missed
// deadlines, σ, SFR margin, saturations.
#include <cstdint>
#include <string>

#include "stiffrt/firmware_rt/telemetry/events.hpp"
#include "stiffrt/firmware_rt/tick/spsc_ring.hpp"

namespace stiffrt::firmware_rt {

struct StatusSnapshot {
  std::int64_t tick = 0;
  double t_s = 0.0;                 // loop time (virtual in lockstep)
  Mode mode = Mode::kBoot;
  double wake_p99_us = 0.0;
  double compute_p99_us = 0.0;
  std::uint64_t deadline_misses = 0;
  double sigma_m = 0.0;             // σ along the disturbance direction, eq. (8)
  double sfr_margin_m = 0.0;        // predicted SFR margin (may be +inf)
  int saturating_joint = 0;         // 1-based joint the margin predicts; 0 = none
  std::uint32_t saturated_mask = 0; // joints clamped this tick
  std::uint64_t saturated_ticks = 0;  // ticks with any joint clamped, so far
  std::uint64_t faults = 0;
};

using StatusRing = SpscRing<StatusSnapshot, 16>;

// loop_rate_hz: ticks per wall-clock second, measured by the caller.
std::string format_status_line(const StatusSnapshot& s, double loop_rate_hz);

}  // namespace stiffrt::firmware_rt
