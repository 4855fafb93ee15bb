#pragma once
// Estimates the direction δx/‖δx‖ of the applied disturbance (Sec. IV, the
// direction σ of eq. (8) is measured along) from the end-effector deviation
// x − x0: a first-order low-pass filter with time constant T,
//
//   d_k = d_{k−1} + β (δx_k − d_{k−1}),  β = dt / (dt + T),
//
// and, once ‖d_k‖ exceeds the threshold, the direction d_k/‖d_k‖. Below the
// threshold the last estimate is held (a push that is released must not make
// the nullspace chase sensor noise); before the first crossing there is none.
// The controller feeds it the translational part of the deviation for 6-D
// tasks (a push is a force at the tool point); the filter itself takes any
// task vector. Pure, allocation-free after construction.
#include "stiffrt/core/model/types.hpp"

namespace stiffrt::core {

class DisturbanceEstimator {
 public:
  DisturbanceEstimator() = default;
  DisturbanceEstimator(int task_dim, double threshold, double time_constant_s);

  // Forget the filter state and the estimate.
  void reset();
  // deviation = x − x0 (task coordinates), dt_s > 0, finite (caller checks).
  // Returns has_estimate().
  bool update(const TaskVector& deviation, double dt_s);

  bool has_estimate() const { return has_estimate_; }
  const TaskVector& direction() const { return direction_; }  // unit when has_estimate()
  const TaskVector& filtered_deviation() const { return filtered_; }

 private:
  double threshold_ = 0.0;
  double time_constant_s_ = 0.0;
  bool has_estimate_ = false;
  TaskVector filtered_;
  TaskVector direction_;
};

}  // namespace stiffrt::core
