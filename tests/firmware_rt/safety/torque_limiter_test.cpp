#include "stiffrt/firmware_rt/safety/torque_limiter.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>

#include "alloc_counter.hpp"

namespace stiffrt::firmware_rt {
namespace {

// Clamping to the joint limit is reported as saturation; in-limit commands pass unchanged.
TEST(TorqueLimiter, ClampsToLimitAndReportsSaturation) {
  const std::array<double, 3> limits{10.0, 5.0, 2.0};
  TorqueLimiter limiter(limits, 1e6, 1e-3);  // rate limit 1000 N·m per tick: inactive here
  std::array<double, 3> tau{4.0, -7.0, 2.5};
  const auto r = limiter.apply(tau);
  EXPECT_EQ(tau[0], 4.0);
  EXPECT_EQ(tau[1], -5.0);
  EXPECT_EQ(tau[2], 2.0);
  EXPECT_EQ(r.saturated_mask, 0b110u);
  EXPECT_EQ(r.rate_limited_mask, 0u);
}

// The change per tick never exceeds rate * period, so a step reaches its target in ceil(step/max) ticks.
TEST(TorqueLimiter, RateLimitsTheChangePerTick) {
  const std::array<double, 1> limits{50.0};
  TorqueLimiter limiter(limits, 500.0, 1e-3);  // 0.5 N·m per tick
  EXPECT_DOUBLE_EQ(limiter.max_step_Nm(), 0.5);
  double previous = 0.0;
  int ticks = 0;
  for (; ticks < 100; ++ticks) {
    std::array<double, 1> tau{10.0};
    const auto r = limiter.apply(tau);
    EXPECT_LE(std::abs(tau[0] - previous), 0.5 + 1e-12);
    previous = tau[0];
    if (r.rate_limited_mask == 0) break;
  }
  EXPECT_EQ(previous, 10.0);
  EXPECT_EQ(ticks, 19);  // 19 limited ticks reach 9.5, the 20th lands on 10 exactly
}

// NaN/Inf commands repeat the previous output and are flagged; nothing non-finite leaves.
TEST(TorqueLimiter, NonFiniteCommandRepeatsPreviousOutput) {
  const std::array<double, 2> limits{10.0, 10.0};
  TorqueLimiter limiter(limits, 1e6, 1e-3);
  std::array<double, 2> tau{3.0, -2.0};
  limiter.apply(tau);
  tau = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()};
  const auto r = limiter.apply(tau);
  EXPECT_EQ(tau[0], 3.0);
  EXPECT_EQ(tau[1], -2.0);
  EXPECT_EQ(r.non_finite_mask, 0b11u);
}

// set_previous clamps the previous output to each joint's limit: the next
// command is rate limited from the clamped value, not from the out-of-range one.
TEST(TorqueLimiter, SetPreviousClampsToTheLimit) {
  const std::array<double, 2> limits{10.0, 4.0};
  TorqueLimiter limiter(limits, 1000.0, 1e-3);  // 1 N·m per tick
  limiter.set_previous(std::array<double, 2>{25.0, -9.0});  // clamped to 10 and -4
  std::array<double, 2> tau{10.0, 0.0};
  const auto r = limiter.apply(tau);
  EXPECT_EQ(tau[0], 10.0);  // from 10 (clamped), not from 25: no step, no rate limit
  EXPECT_EQ(tau[1], -3.0);  // one 1 N·m step up from -4
  EXPECT_EQ(r.rate_limited_mask, 0b10u);
}

// set_previous takes a non-finite entry as zero: the next output is rate
// limited from 0 N·m, and nothing non-finite is kept as "previous".
TEST(TorqueLimiter, SetPreviousTakesNonFiniteAsZero) {
  const std::array<double, 3> limits{10.0, 10.0, 10.0};
  TorqueLimiter limiter(limits, 1000.0, 1e-3);  // 1 N·m per tick
  limiter.set_previous(std::array<double, 3>{std::numeric_limits<double>::quiet_NaN(),
                                             std::numeric_limits<double>::infinity(), 5.0});
  std::array<double, 3> tau{3.0, -3.0, 5.0};
  limiter.apply(tau);
  EXPECT_EQ(tau[0], 1.0);   // 0 + 1
  EXPECT_EQ(tau[1], -1.0);  // 0 - 1
  EXPECT_EQ(tau[2], 5.0);
  // A non-finite command right after repeats that finite previous output.
  std::array<double, 3> nan{std::numeric_limits<double>::quiet_NaN(), 0.0, 5.0};
  const auto r = limiter.apply(nan);
  EXPECT_EQ(nan[0], 1.0);
  EXPECT_EQ(r.non_finite_mask, 0b1u);
}

// Bad limits are refused at start-up; apply() does not allocate.
TEST(TorqueLimiter, RejectsBadLimitsAndDoesNotAllocate) {
  const std::array<double, 2> bad{10.0, 0.0};
  EXPECT_THROW(TorqueLimiter(bad, 100.0, 1e-3), std::invalid_argument);
  const std::array<double, 2> good{10.0, 10.0};
  EXPECT_THROW(TorqueLimiter(good, 0.0, 1e-3), std::invalid_argument);
  TorqueLimiter limiter(good, 100.0, 1e-3);
  std::array<double, 2> tau{1.0, 1.0};
  test::AllocationCounter counter;
  for (int i = 0; i < 1000; ++i) limiter.apply(tau);
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
}  // namespace stiffrt::firmware_rt
