#include "stiffrt/firmware_rt/tick/tick_timing.hpp"

#include <cmath>
#include <stdexcept>

namespace stiffrt::firmware_rt {

namespace {
std::size_t bucket_count_for(double width_us, double range_us) {
  if (!(range_us > 0.0) || !(width_us > 0.0)) {
    throw std::invalid_argument("TickTiming: histogram width and range must be > 0 us");
  }
  return static_cast<std::size_t>(std::ceil(range_us / width_us));
}
}  // namespace

TickTiming::TickTiming(std::int64_t period_ns, double bucket_width_us, double range_us)
    : period_ns_(period_ns),
      wake_latency_(bucket_width_us, bucket_count_for(bucket_width_us, range_us)),
      compute_(bucket_width_us, bucket_count_for(bucket_width_us, range_us)) {
  if (period_ns <= 0) throw std::invalid_argument("TickTiming: period must be > 0 ns");
}

std::uint64_t TickTiming::record(const PeriodicSchedule::Wake& wake, std::int64_t done_ns) noexcept {
  wake_latency_.record(static_cast<double>(wake.woke_ns - wake.deadline_ns) * 1e-3);
  compute_.record(static_cast<double>(done_ns - wake.woke_ns) * 1e-3);
  const bool overrun = done_ns > wake.deadline_ns + period_ns_;
  const std::uint64_t missed = wake.skipped_deadlines + (overrun ? 1u : 0u);
  misses_ += missed;
  consecutive_misses_ = missed == 0 ? 0 : consecutive_misses_ + missed;
  ++ticks_;
  return missed;
}

TimingSummary TickTiming::summary() const noexcept {
  return TimingSummary{wake_latency_.percentile(50), wake_latency_.percentile(99), wake_latency_.max_us(),
                       compute_.percentile(50),      compute_.percentile(99),      compute_.max_us(),
                       misses_,                      ticks_};
}

}  // namespace stiffrt::firmware_rt
