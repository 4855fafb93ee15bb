#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "alloc_counter.hpp"
#include "stiffrt/firmware_rt/tick/clock.hpp"
#include "stiffrt/firmware_rt/tick/tick_timing.hpp"
#include "stiffrt/firmware_rt/reporting/timing_histogram.hpp"

namespace stiffrt::firmware_rt {
namespace {

// Nearest-rank percentile of a sorted sample, the reference definition.
double reference_percentile(const std::vector<double>& sorted, double p) {
  auto rank = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(sorted.size())));
  rank = std::clamp<std::size_t>(rank, 1, sorted.size());
  return sorted[rank - 1];
}

// Histogram percentiles bracket the exact sorted-sample percentile within one bucket.
TEST(TimingHistogram, PercentilesMatchSortedReferenceWithinOneBucket) {
  std::mt19937 rng(42);
  std::lognormal_distribution<double> dist(3.0, 0.8);  // long tail, like latencies
  for (double width : {1.0, 0.5, 5.0}) {
    TimingHistogram h(width, 2000);
    std::vector<double> values;
    for (int i = 0; i < 20000; ++i) {
      const double v = std::min(dist(rng), 900.0);
      values.push_back(v);
      h.record(v);
    }
    std::sort(values.begin(), values.end());
    for (double p : {1.0, 10.0, 50.0, 90.0, 99.0, 99.9, 100.0}) {
      const double ref = reference_percentile(values, p);
      const double got = h.percentile(p);
      EXPECT_GE(got, ref) << "p" << p << " width " << width;
      EXPECT_LE(got, ref + width) << "p" << p << " width " << width;
    }
    EXPECT_DOUBLE_EQ(h.max_us(), values.back());
    EXPECT_DOUBLE_EQ(h.min_us(), values.front());
    EXPECT_EQ(h.count(), values.size());
  }
}

// Values past the range go to the overflow bucket; the maximum stays exact.
TEST(TimingHistogram, OverflowKeepsExactMax) {
  TimingHistogram h(1.0, 10);
  for (int i = 0; i < 98; ++i) h.record(1.5);
  h.record(50.0);
  h.record(123.25);
  EXPECT_EQ(h.overflow_count(), 2u);
  EXPECT_DOUBLE_EQ(h.percentile(100), 123.25);
  EXPECT_DOUBLE_EQ(h.percentile(99), 123.25);  // rank 99 is in overflow
  EXPECT_DOUBLE_EQ(h.percentile(50), 2.0);
}

// Empty histogram reports zeros; NaN and negatives count as 0 and never poison the max.
TEST(TimingHistogram, EmptyAndBadValues) {
  TimingHistogram h(1.0, 10);
  EXPECT_EQ(h.percentile(99), 0.0);
  EXPECT_EQ(h.max_us(), 0.0);
  h.record(std::nan(""));
  h.record(-3.0);
  EXPECT_EQ(h.count(), 2u);
  EXPECT_EQ(h.max_us(), 0.0);
  EXPECT_THROW(TimingHistogram(0.0, 10), std::invalid_argument);
  EXPECT_THROW(TimingHistogram(1.0, 0), std::invalid_argument);
}

// record() is on the RT path: no allocation.
TEST(TimingHistogram, RecordDoesNotAllocate) {
  TickTiming timing(1'000'000);
  test::AllocationCounter counter;
  for (int i = 0; i < 1000; ++i) {
    timing.record(PeriodicSchedule::Wake{i * 1'000'000LL, i * 1'000'000LL + 7'000, 0}, i * 1'000'000LL + 90'000);
  }
  EXPECT_EQ(counter.count(), 0u);
}

// Virtual clock: each tick wakes exactly on its deadline, time advances by the period.
TEST(VirtualClock, LockstepAdvancesByThePeriod) {
  VirtualClock clock(5);
  PeriodicSchedule schedule(clock, 1'000'000, clock.now_ns());
  for (int k = 1; k <= 100; ++k) {
    const auto wake = schedule.wait_next();
    EXPECT_EQ(wake.deadline_ns, 5 + k * 1'000'000LL);
    EXPECT_EQ(wake.woke_ns, wake.deadline_ns);
    EXPECT_EQ(wake.skipped_deadlines, 0u);
  }
  EXPECT_EQ(clock.now_ns(), 5 + 100 * 1'000'000LL);
}

// Waiting for a past deadline returns at once and never moves time backwards.
TEST(VirtualClock, NeverGoesBackwards) {
  VirtualClock clock(1000);
  clock.wait_until_ns(10);
  EXPECT_EQ(clock.now_ns(), 1000);
  clock.advance_ns(-5);
  EXPECT_EQ(clock.now_ns(), 1000);
  clock.wait_until_ns(2000);
  EXPECT_EQ(clock.now_ns(), 2000);
}

// Two identical runs with simulated compute time observe identical timing.
TEST(VirtualClock, RunsAreReproducible) {
  auto run = [] {
    VirtualClock clock(0);
    PeriodicSchedule schedule(clock, 1'000'000, 0);
    TickTiming timing(1'000'000);
    std::vector<std::int64_t> trace;
    for (int k = 0; k < 500; ++k) {
      const auto wake = schedule.wait_next();
      clock.advance_ns((k % 97 == 0) ? 2'500'000 : 30'000 + 10 * k);  // occasional overrun
      timing.record(wake, clock.now_ns());
      trace.push_back(wake.deadline_ns);
      trace.push_back(wake.woke_ns);
      trace.push_back(static_cast<std::int64_t>(wake.skipped_deadlines));
    }
    trace.push_back(static_cast<std::int64_t>(timing.deadline_misses()));
    return trace;
  };
  EXPECT_EQ(run(), run());
}

// An overrun of 2.5 periods: the late tick's own deadline and the one it
// overlapped are each missed once; the schedule re-phases without catch-up.
TEST(PeriodicSchedule, OverrunCountsEachMissedDeadlineOnce) {
  VirtualClock clock(0);
  const std::int64_t p = 1'000'000;
  PeriodicSchedule schedule(clock, p, 0);
  TickTiming timing(p);

  auto w1 = schedule.wait_next();  // deadline 1p
  EXPECT_EQ(w1.deadline_ns, p);
  clock.advance_ns(p * 5 / 2);  // done at 3.5p
  EXPECT_EQ(timing.record(w1, clock.now_ns()), 1u);  // finished after 2p: missed

  auto w2 = schedule.wait_next();  // 2p passed unserved; serve 3p late
  EXPECT_EQ(w2.deadline_ns, 3 * p);
  EXPECT_EQ(w2.woke_ns, p * 7 / 2);
  EXPECT_EQ(w2.skipped_deadlines, 1u);
  clock.advance_ns(10'000);
  EXPECT_EQ(timing.record(w2, clock.now_ns()), 1u);  // the skipped 2p
  EXPECT_EQ(timing.consecutive_misses(), 2u);

  auto w3 = schedule.wait_next();
  EXPECT_EQ(w3.deadline_ns, 4 * p);
  EXPECT_EQ(w3.woke_ns, 4 * p);
  EXPECT_EQ(timing.record(w3, clock.now_ns()), 0u);
  EXPECT_EQ(timing.deadline_misses(), 2u);
  EXPECT_EQ(timing.consecutive_misses(), 0u);
  EXPECT_EQ(timing.ticks(), 3u);
  // w2 woke 0.5p late: 500 us of wake latency recorded exactly as the max.
  EXPECT_DOUBLE_EQ(timing.wake_latency().max_us(), 500.0);
}

// The real clock is monotonic and an absolute wait for a past deadline returns.
TEST(MonotonicClock, MonotonicAndPastDeadlineReturns) {
  MonotonicClock clock;
  const auto a = clock.now_ns();
  clock.wait_until_ns(a - 1'000'000);
  const auto b = clock.now_ns();
  EXPECT_GE(b, a);
  clock.wait_until_ns(b + 1000);  // 1 us ahead: must return with now >= deadline
  EXPECT_GE(clock.now_ns(), b + 1000);
  EXPECT_FALSE(clock.is_virtual());
}

}  // namespace
}  // namespace stiffrt::firmware_rt
