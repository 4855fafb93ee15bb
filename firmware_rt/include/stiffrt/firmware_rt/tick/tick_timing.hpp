#pragma once
// Per-tick timing statistics of the RT loop: wake-up latency and compute time
// histograms plus deadline-miss counting. record() never allocates.
//
// A deadline counts as missed when its tick finished after the next deadline
// (an overrun), or when no tick ran for it at all (PeriodicSchedule::Wake::
// skipped_deadlines). consecutive_misses() is the current burst length, which
// the safety watchdog compares against safety.missed_deadline_burst.
#include <cstdint>

#include "stiffrt/firmware_rt/tick/clock.hpp"
#include "stiffrt/firmware_rt/reporting/timing_histogram.hpp"

namespace stiffrt::firmware_rt {

struct TimingSummary {
  double wake_latency_p50_us, wake_latency_p99_us, wake_latency_max_us;
  double compute_p50_us, compute_p99_us, compute_max_us;
  std::uint64_t deadline_misses;
  std::uint64_t ticks;
};

class TickTiming {
 public:
  // Buckets of bucket_width_us up to range_us (defaults: 1 us up to 5 ms).
  explicit TickTiming(std::int64_t period_ns, double bucket_width_us = 1.0, double range_us = 5000.0);

  // Returns the number of deadlines this tick adds to the miss count.
  std::uint64_t record(const PeriodicSchedule::Wake& wake, std::int64_t done_ns) noexcept;

  const TimingHistogram& wake_latency() const noexcept { return wake_latency_; }
  const TimingHistogram& compute() const noexcept { return compute_; }
  std::uint64_t deadline_misses() const noexcept { return misses_; }
  std::uint64_t consecutive_misses() const noexcept { return consecutive_misses_; }
  std::uint64_t ticks() const noexcept { return ticks_; }
  TimingSummary summary() const noexcept;

 private:
  std::int64_t period_ns_;
  TimingHistogram wake_latency_;
  TimingHistogram compute_;
  std::uint64_t misses_ = 0;
  std::uint64_t consecutive_misses_ = 0;
  std::uint64_t ticks_ = 0;
};

}  // namespace stiffrt::firmware_rt
