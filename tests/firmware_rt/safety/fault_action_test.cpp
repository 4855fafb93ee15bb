#include "stiffrt/firmware_rt/safety/fault_action.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>

#include "alloc_counter.hpp"

namespace stiffrt::firmware_rt {
namespace {

// Damping-only: tau = -d*qd inside the bound, clamped to fraction*limit outside it.
TEST(FaultAction, DampingOnlyIsBoundedDamping) {
  FaultActionConfig config{FaultAction::kDampingOnly, 2.0, 0.25};
  const std::array<double, 4> qd{0.5, -1.0, 10.0, -40.0};
  const std::array<double, 4> limit{10.0, 10.0, 10.0, 20.0};
  std::array<double, 4> tau{};
  fault_torque(config, qd, limit, tau);
  EXPECT_DOUBLE_EQ(tau[0], -1.0);
  EXPECT_DOUBLE_EQ(tau[1], 2.0);
  EXPECT_DOUBLE_EQ(tau[2], -2.5);  // -20 clamped to 0.25*10
  EXPECT_DOUBLE_EQ(tau[3], 5.0);   // +80 clamped to 0.25*20
}

// Zero torque is exactly zero on every joint, whatever the velocity.
TEST(FaultAction, ZeroTorqueIsZero) {
  FaultActionConfig config{FaultAction::kZeroTorque, 2.0, 0.25};
  const std::array<double, 3> qd{1.0, -3.0, 0.1};
  const std::array<double, 3> limit{10.0, 10.0, 10.0};
  std::array<double, 3> tau{7.0, 7.0, 7.0};
  fault_torque(config, qd, limit, tau);
  for (double t : tau) EXPECT_EQ(t, 0.0);
}

// A NaN/Inf velocity never turns into torque (the joint gets zero).
TEST(FaultAction, NonFiniteVelocityGivesZeroTorque) {
  FaultActionConfig config{FaultAction::kDampingOnly, 2.0, 0.5};
  const std::array<double, 3> qd{std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                                 1.0};
  const std::array<double, 3> limit{10.0, 10.0, 10.0};
  std::array<double, 3> tau{};
  fault_torque(config, qd, limit, tau);
  EXPECT_EQ(tau[0], 0.0);
  EXPECT_EQ(tau[1], 0.0);
  EXPECT_DOUBLE_EQ(tau[2], -2.0);
  test::AllocationCounter counter;
  for (int i = 0; i < 100; ++i) fault_torque(config, qd, limit, tau);
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
}  // namespace stiffrt::firmware_rt
