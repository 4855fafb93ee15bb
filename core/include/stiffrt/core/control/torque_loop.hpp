#pragma once
// The inner joint-torque loop of eq. (12):
//
//   τm = τd − Kτ (τ − τd) − Kτ̇ τ̇
//
// with Kτ, Kτ̇ diagonal (positive semi-definite: zero gains make τm = τd), τ the
// measured joint torque and τ̇ its derivative, estimated by a backward
// difference passed through a first-order low-pass filter (the raw difference
// of a sensed torque at 1 kHz is mostly noise). Pure, allocation-free after
// construction, never throws on the per-tick path.
#include "stiffrt/core/model/types.hpp"

namespace stiffrt::core {

// First-order-filtered derivative of a sampled joint vector.
//   raw_k  = (τ_k − τ_{k−1}) / dt
//   rate_k = rate_{k−1} + α (raw_k − rate_{k−1}),  α = dt / (dt + 1/(2π f_c))
// (the exact-in-steady-state discretisation of 1/(1 + s/(2π f_c))). On a ramp
// of slope s the estimate converges to s geometrically with ratio (1 − α).
class FilteredDerivative {
 public:
  FilteredDerivative() = default;
  FilteredDerivative(int n, double cutoff_Hz);

  // Forget the history: the next update only records its sample (rate 0).
  void reset();
  // Needs dt_s > 0 and finite samples (the caller checks). Returns the rate.
  const JointVector& update(const JointVector& sample, double dt_s);

  const JointVector& rate() const { return rate_; }
  double cutoff_Hz() const { return cutoff_Hz_; }

 private:
  double cutoff_Hz_ = 0.0;
  bool primed_ = false;
  JointVector previous_;
  JointVector rate_;
};

class TorqueLoop {
 public:
  TorqueLoop() = default;
  // torque_gain: Kτ diagonal (dimensionless); torque_rate_gain_s: Kτ̇ diagonal
  // (s). Both of size n, entries ≥ 0 (ControllerConfig::validate checks).
  TorqueLoop(const JointVector& torque_gain, const JointVector& torque_rate_gain_s, double rate_cutoff_Hz);

  void reset() { rate_.reset(); }

  // eq. (12). Writes τm into tau_m_Nm and returns the filtered τ̇ used.
  const JointVector& step(const JointVector& tau_desired_Nm, const JointVector& tau_measured_Nm, double dt_s,
                          JointVector& tau_m_Nm);

  const JointVector& torque_rate() const { return rate_.rate(); }

 private:
  JointVector k_tau_;
  JointVector k_tau_rate_s_;
  FilteredDerivative rate_;
};

}  // namespace stiffrt::core
