#include "stiffrt/firmware_rt/safety/watchdog.hpp"

#include <gtest/gtest.h>

#include <array>
#include <limits>
#include <string>

#include "alloc_counter.hpp"

namespace stiffrt::firmware_rt {
namespace {

WatchdogLimits two_joints() {
  WatchdogLimits l;
  l.n = 2;
  l.stale_feedback_ticks = 3;
  l.missed_deadline_burst = 4;
  l.q_min_rad = {-1.0, -2.0};
  l.q_max_rad = {1.0, 2.0};
  l.qd_max_rad_s = {3.0, 4.0};
  return l;
}

struct Feedback {
  bool fresh[2] = {true, true};
  std::array<double, 2> q{0.0, 0.0}, qd{0.0, 0.0}, tau{0.0, 0.0};
  JointFeedback view() const { return {std::span<const bool>(fresh, 2), q, qd, tau}; }
};

std::string reason(const WatchdogVerdict& v) { return std::string(v.reason.view()); }

// A joint may be stale for exactly stale_feedback_ticks ticks; the next one faults, naming joint and count.
TEST(Watchdog, StaleFeedbackFaultsAfterConfiguredTicks) {
  Watchdog w(two_joints());
  Feedback fb;
  fb.fresh[1] = false;
  for (int t = 1; t <= 3; ++t) {
    const auto v = w.check(fb.view(), 0);
    EXPECT_FALSE(v.fault) << "tick " << t;
    EXPECT_EQ(v.stale_mask, 0b10u);
  }
  const auto v = w.check(fb.view(), 0);
  ASSERT_TRUE(v.fault);
  EXPECT_EQ(reason(v), "joint 2 feedback stale for 4 ticks (safety.stale_feedback_ticks = 3)");
}

// Fresh feedback resets the stale count.
TEST(Watchdog, FreshFeedbackResetsStaleCount) {
  Watchdog w(two_joints());
  Feedback fb;
  for (int round = 0; round < 5; ++round) {
    fb.fresh[0] = false;
    for (int t = 0; t < 3; ++t) EXPECT_FALSE(w.check(fb.view(), 0).fault);
    fb.fresh[0] = true;
    EXPECT_FALSE(w.check(fb.view(), 0).fault);
    EXPECT_EQ(w.stale_ticks(0), 0);
  }
}

// A burst of missed deadlines at the configured length faults; one shorter does not.
TEST(Watchdog, MissedDeadlineBurst) {
  Watchdog w(two_joints());
  Feedback fb;
  EXPECT_FALSE(w.check(fb.view(), 3).fault);
  const auto v = w.check(fb.view(), 4);
  ASSERT_TRUE(v.fault);
  EXPECT_EQ(reason(v), "missed deadline burst: 4 consecutive (safety.missed_deadline_burst = 4)");
}

// NaN or Inf in any fresh measurement faults and names the joint and the quantity.
TEST(Watchdog, NonFiniteMeasurementFaults) {
  Watchdog w(two_joints());
  Feedback fb;
  fb.qd[1] = std::numeric_limits<double>::quiet_NaN();
  auto v = w.check(fb.view(), 0);
  ASSERT_TRUE(v.fault);
  EXPECT_EQ(reason(v), "joint 2 velocity is nan (not finite)");
  Feedback fb2;
  fb2.tau[0] = -std::numeric_limits<double>::infinity();
  v = w.check(fb2.view(), 0);
  ASSERT_TRUE(v.fault);
  EXPECT_EQ(reason(v), "joint 1 measured torque is -inf (not finite)");
}

// Position and velocity limits, with value and limits in the reason; the boundary itself is allowed.
TEST(Watchdog, JointLimitViolationsFault) {
  Watchdog w(two_joints());
  Feedback fb;
  fb.q = {1.0, -2.0};
  fb.qd = {-3.0, 4.0};
  EXPECT_FALSE(w.check(fb.view(), 0).fault);
  fb.q[0] = 1.25;
  auto v = w.check(fb.view(), 0);
  ASSERT_TRUE(v.fault);
  EXPECT_EQ(reason(v), "joint 1 position 1.25 rad outside its limits [-1, 1] rad");
  fb.q[0] = 0.0;
  fb.qd[1] = -4.5;
  v = w.check(fb.view(), 0);
  ASSERT_TRUE(v.fault);
  EXPECT_EQ(reason(v), "joint 2 velocity -4.5 rad/s exceeds its limit 4 rad/s");
}

// check() runs every tick: no allocation, including when it builds a fault reason.
TEST(Watchdog, CheckDoesNotAllocate) {
  Watchdog w(two_joints());
  Feedback good, bad;
  bad.q[1] = 7.5;
  test::AllocationCounter counter;
  for (int i = 0; i < 1000; ++i) {
    w.check(good.view(), 0);
    w.check(bad.view(), 0);
  }
  EXPECT_EQ(counter.count(), 0u);
}

// Inconsistent limits are refused at start-up.
TEST(Watchdog, RejectsBadLimits) {
  auto l = two_joints();
  l.q_min_rad[1] = 3.0;
  EXPECT_THROW(Watchdog{l}, std::invalid_argument);
  l = two_joints();
  l.n = 0;
  EXPECT_THROW(Watchdog{l}, std::invalid_argument);
}

}  // namespace
}  // namespace stiffrt::firmware_rt
