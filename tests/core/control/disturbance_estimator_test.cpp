// Disturbance direction estimation from the filtered deviation x − x0.
#include "stiffrt/core/control/disturbance_estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace stiffrt::core {
namespace {

TaskVector vec2(double a, double b) {
  TaskVector v(2);
  v << a, b;
  return v;
}

// Property: a deviation whose filtered norm stays below the threshold gives no
// estimate — and the filtered value is the closed-form step response.
TEST(DisturbanceEstimator, HasNoEstimateBelowTheThreshold) {
  const double dt = 1e-3;
  const double T = 0.05;
  DisturbanceEstimator est(2, 0.01, T);
  const TaskVector dev = vec2(0.006, -0.006);  // norm 0.0085 < 0.01
  const double beta = dt / (dt + T);
  for (int k = 1; k <= 2000; ++k) {
    EXPECT_FALSE(est.update(dev, dt));
    EXPECT_NEAR((est.filtered_deviation() - dev * (1.0 - std::pow(1.0 - beta, k))).norm(), 0.0, 1e-12);
  }
}

// Property: above the threshold the estimate is the deviation's direction, and
// it is held (not chased) once the deviation falls back below the threshold.
TEST(DisturbanceEstimator, FindsTheDirectionAboveTheThresholdAndHoldsIt) {
  const double dt = 1e-3;
  DisturbanceEstimator est(2, 0.01, 0.02);
  const TaskVector push = vec2(0.03, 0.04);  // norm 0.05, direction (0.6, 0.8)
  bool found = false;
  for (int k = 0; k < 500; ++k) found = est.update(push, dt);
  ASSERT_TRUE(found);
  EXPECT_LT((est.direction() - vec2(0.6, 0.8)).norm(), 1e-12);
  // Release to a small offset along another direction: while the filtered
  // deviation is still above the threshold the estimate follows it; from the
  // first tick below, it is frozen.
  TaskVector last_above;
  TaskVector held;
  bool below = false;
  for (int k = 0; k < 2000; ++k) {
    est.update(vec2(-0.002, 0.001), dt);
    const double norm = est.filtered_deviation().norm();
    if (!below && norm > 0.01) last_above = est.filtered_deviation() / norm;
    if (!below && norm <= 0.01) {
      below = true;
      held = est.direction();
    }
  }
  ASSERT_TRUE(below);
  EXPECT_TRUE(est.has_estimate());
  EXPECT_LT((held - last_above).norm(), 1e-12);
  EXPECT_LT((est.direction() - held).norm(), 1e-15);
  // A new push along −x takes over.
  for (int k = 0; k < 2000; ++k) est.update(vec2(-0.05, 0.0), dt);
  EXPECT_LT((est.direction() - vec2(-1.0, 0.0)).norm(), 1e-6);
}

// Property: reset forgets the estimate.
TEST(DisturbanceEstimator, ResetForgetsTheEstimate) {
  DisturbanceEstimator est(2, 0.001, 0.001);
  for (int k = 0; k < 100; ++k) est.update(vec2(0.0, 0.1), 1e-3);
  ASSERT_TRUE(est.has_estimate());
  est.reset();
  EXPECT_FALSE(est.has_estimate());
  EXPECT_EQ(est.filtered_deviation().norm(), 0.0);
}

}  // namespace
}  // namespace stiffrt::core
