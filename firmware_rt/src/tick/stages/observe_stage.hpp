#pragma once
// Stage 5, observe: the tick's timing (wake-up latency and deadline misses on
// the loop clock, compute time on CLOCK_MONOTONIC), the telemetry samples
// pushed into the SPSC rings (joint state, Cartesian state, timing, the
// status snapshot), and the run statistics behind the summary — all from
// the tick's record, after the frames went out. Nothing here changes what
// the loop commands.
#include <cstdint>

#include "stiffrt/core/control/controller.hpp"
#include "stiffrt/drivers/joint_map/joint_bus_map.hpp"
#include "stiffrt/firmware_rt/tick/robot_link.hpp"
#include "stiffrt/firmware_rt/tick/clock.hpp"
#include "stiffrt/firmware_rt/configuration/runtime_config.hpp"
#include "stiffrt/firmware_rt/telemetry/status_snapshot.hpp"
#include "stiffrt/firmware_rt/telemetry/telemetry_samples.hpp"
#include "stiffrt/firmware_rt/tick/tick_timing.hpp"
#include "stiffrt/firmware_rt/reporting/timing_histogram.hpp"
#include "reporting/run_statistics.hpp"
#include "tick/tick_record.hpp"

namespace stiffrt::firmware_rt {

class ObserveStage {
 public:
  ObserveStage(const LcmConfig& lcm, std::int64_t period_ns, std::int64_t status_every_ticks, Clock& loop_clock,
               TelemetryRings& rings, StatusRing& status, const core::Controller& controller,
               const drivers::JointBusMap& map, RobotLink& link, int n, int m);

  void run(TickRecord& r) noexcept;

  const TickTiming& timing() const noexcept { return timing_; }
  const TimingHistogram& compute_time() const noexcept { return compute_us_; }
  const RunStatistics& statistics() const noexcept { return statistics_; }

 private:
  void publish(const TickRecord& r) noexcept;
  void publish_cartesian(const TickRecord& r) noexcept;

  int joint_state_decimation_;
  int cartesian_state_decimation_;
  int timing_period_ticks_;
  std::int64_t status_every_ticks_;
  Clock& loop_clock_;
  MonotonicClock cpu_clock_;
  TickTiming timing_;
  TimingHistogram compute_us_;  // CLOCK_MONOTONIC compute time, also in lockstep
  TelemetryProducer producer_;
  StatusRing& status_;
  const core::Controller& controller_;
  const drivers::JointBusMap& map_;  // its counters and the buses' go into every timing sample
  RobotLink& link_;
  RunStatistics statistics_;
  int n_;
  int m_;
};

}  // namespace stiffrt::firmware_rt
