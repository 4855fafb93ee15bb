// The joint-torque loop of eq. (12) and its filtered torque derivative.
#include "stiffrt/core/control/torque_loop.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "alloc_counter.hpp"

namespace stiffrt::core {
namespace {

JointVector vec(std::initializer_list<double> values) {
  JointVector v(static_cast<int>(values.size()));
  int i = 0;
  for (double x : values) v(i++) = x;
  return v;
}

// Property: on a ramp of slope s the filtered derivative converges to s, and
// its error after k samples is the closed form s (1 − α)^(k−1).
TEST(FilteredDerivative, ConvergesToTheSlopeOfARamp) {
  const double dt = 1e-3;
  const double cutoff = 20.0;
  const JointVector slope = vec({2.0, -0.5, 0.0});
  FilteredDerivative d(3, cutoff);
  const double alpha = dt / (dt + 1.0 / (2.0 * std::numbers::pi * cutoff));
  for (int k = 0; k <= 400; ++k) {
    const JointVector sample = vec({1.0, 3.0, -2.0}) + slope * (k * dt);
    d.update(sample, dt);
    if (k >= 1) {
      const double expected_error_factor = std::pow(1.0 - alpha, k);
      EXPECT_LT((d.rate() - slope * (1.0 - expected_error_factor)).norm(), 1e-9) << "k " << k;
    }
  }
  EXPECT_LT((d.rate() - slope).norm(), 1e-3 * slope.norm());
}

// Property: after reset the first sample only primes the filter (no spike from
// the jump between the old and the new signal).
TEST(FilteredDerivative, ResetForgetsTheHistory) {
  FilteredDerivative d(2, 50.0);
  d.update(vec({0.0, 0.0}), 1e-3);
  d.update(vec({1.0, 1.0}), 1e-3);
  EXPECT_GT(d.rate().norm(), 0.0);
  d.reset();
  d.update(vec({100.0, -100.0}), 1e-3);
  EXPECT_EQ(d.rate().norm(), 0.0);
}

// Property: with Kτ = Kτ̇ = 0 the loop passes τd through unchanged.
TEST(TorqueLoop, ZeroGainsReturnTheDesiredTorque) {
  TorqueLoop loop(JointVector::Zero(3), JointVector::Zero(3), 30.0);
  JointVector tau_m;
  for (int k = 0; k < 10; ++k) {
    const JointVector tau_d = vec({1.0 * k, -2.0, 0.5});
    const JointVector tau = vec({0.3 * k * k, 4.0, -1.0});
    loop.step(tau_d, tau, 1e-3, tau_m);
    EXPECT_EQ(tau_m, tau_d);
  }
}

// Property: with gains, τm equals eq. (12) evaluated by hand from the same
// measured torques and an independently computed filtered derivative.
TEST(TorqueLoop, MatchesEquation12ByHand) {
  const JointVector k_tau = vec({0.5, 1.0, 2.0});
  const JointVector k_rate = vec({0.01, 0.02, 0.0});
  const double cutoff = 40.0;
  const double dt = 1e-3;
  TorqueLoop loop(k_tau, k_rate, cutoff);
  const double alpha = dt / (dt + 1.0 / (2.0 * std::numbers::pi * cutoff));
  JointVector rate_by_hand = JointVector::Zero(3);
  JointVector previous;
  JointVector tau_m;
  for (int k = 0; k < 50; ++k) {
    const JointVector tau_d = vec({std::sin(0.1 * k), 1.0, -0.2 * k});
    const JointVector tau = vec({std::cos(0.07 * k), 0.9 + 0.01 * k, -0.19 * k});
    if (k > 0) rate_by_hand += alpha * ((tau - previous) / dt - rate_by_hand);
    previous = tau;
    loop.step(tau_d, tau, dt, tau_m);
    for (int i = 0; i < 3; ++i) {
      const double expected = tau_d(i) - k_tau(i) * (tau(i) - tau_d(i)) - k_rate(i) * rate_by_hand(i);
      EXPECT_NEAR(tau_m(i), expected, 1e-12) << "k " << k << " joint " << i + 1;
    }
  }
}

// Property: the loop never touches the heap per tick.
TEST(TorqueLoop, StepDoesNotAllocate) {
  TorqueLoop loop(vec({1.0, 1.0}), vec({0.1, 0.1}), 30.0);
  const JointVector tau_d = vec({1.0, 2.0});
  JointVector tau = vec({0.0, 0.0});
  JointVector tau_m = JointVector::Zero(2);
  test::AllocationCounter counter;
  for (int k = 0; k < 1000; ++k) {
    tau(0) = 0.001 * k;
    loop.step(tau_d, tau, 1e-3, tau_m);
  }
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
}  // namespace stiffrt::core
