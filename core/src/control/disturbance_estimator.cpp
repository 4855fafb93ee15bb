#include "stiffrt/core/control/disturbance_estimator.hpp"

namespace stiffrt::core {

DisturbanceEstimator::DisturbanceEstimator(int task_dim, double threshold, double time_constant_s)
    : threshold_(threshold),
      time_constant_s_(time_constant_s),
      filtered_(TaskVector::Zero(task_dim)),
      direction_(TaskVector::Zero(task_dim)) {}

void DisturbanceEstimator::reset() {
  has_estimate_ = false;
  filtered_.setZero();
  direction_.setZero();
}

bool DisturbanceEstimator::update(const TaskVector& deviation, double dt_s) {
  const double beta = dt_s / (dt_s + time_constant_s_);
  filtered_ += beta * (deviation - filtered_);
  const double norm = filtered_.norm();
  if (norm > threshold_) {
    direction_ = filtered_ / norm;
    has_estimate_ = true;
  }
  return has_estimate_;
}

}  // namespace stiffrt::core
