#include "stiffrt/core/control/torque_loop.hpp"

#include <numbers>

namespace stiffrt::core {

FilteredDerivative::FilteredDerivative(int n, double cutoff_Hz)
    : cutoff_Hz_(cutoff_Hz), previous_(JointVector::Zero(n)), rate_(JointVector::Zero(n)) {}

void FilteredDerivative::reset() {
  primed_ = false;
  previous_.setZero();
  rate_.setZero();
}

const JointVector& FilteredDerivative::update(const JointVector& sample, double dt_s) {
  if (!primed_) {
    previous_ = sample;
    primed_ = true;
    return rate_;
  }
  const double time_constant_s = 1.0 / (2.0 * std::numbers::pi * cutoff_Hz_);
  const double alpha = dt_s / (dt_s + time_constant_s);
  rate_ += alpha * ((sample - previous_) / dt_s - rate_);
  previous_ = sample;
  return rate_;
}

TorqueLoop::TorqueLoop(const JointVector& torque_gain, const JointVector& torque_rate_gain_s,
                       double rate_cutoff_Hz)
    : k_tau_(torque_gain),
      k_tau_rate_s_(torque_rate_gain_s),
      rate_(static_cast<int>(torque_gain.size()), rate_cutoff_Hz) {}

const JointVector& TorqueLoop::step(const JointVector& tau_desired_Nm, const JointVector& tau_measured_Nm,
                                    double dt_s, JointVector& tau_m_Nm) {
  const JointVector& tau_rate = rate_.update(tau_measured_Nm, dt_s);
  // eq. (12), diagonal gains as element-wise products.
  tau_m_Nm = tau_desired_Nm - k_tau_.cwiseProduct(tau_measured_Nm - tau_desired_Nm) -
             k_tau_rate_s_.cwiseProduct(tau_rate);
  return tau_rate;
}

}  // namespace stiffrt::core
