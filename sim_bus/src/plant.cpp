#include "stiffrt/sim_bus/plant.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "stiffrt/core/model/dynamics.hpp"
#include "stiffrt/core/model/kinematics.hpp"

namespace stiffrt::sim_bus {

Plant::Plant(core::RobotModel model, const PlantOptions& options)
    : model_(std::move(model)), n_(model_.dof()), ws_(model_), ldlt_(model_.dof()), options_(options),
      env_(options.environment) {
  model_.validate();
  tau_limit_ = model_.torque_limits();
  viscous_.resize(n_);
  coulomb_.resize(n_);
  q_min_.resize(n_);
  q_max_.resize(n_);
  for (int i = 0; i < n_; ++i) {
    const core::Joint& j = model_.joints[static_cast<std::size_t>(i)];
    viscous_[i] = options_.friction.enabled ? j.viscous_friction : 0.0;
    coulomb_[i] = options_.friction.enabled ? j.coulomb_friction_Nm : 0.0;
    q_min_[i] = j.limits.position_min;
    q_max_[i] = j.limits.position_max;
  }
  armature_ = JointVector::Zero(n_);
  const std::vector<double>& arm = options_.actuator.armature_kgm2;
  if (!arm.empty()) {
    if (static_cast<int>(arm.size()) != n_) {
      throw std::invalid_argument("sim_bus::Plant: actuator.armature_kgm2 has " + std::to_string(arm.size()) +
                                  " values, expected " + std::to_string(n_));
    }
    for (int i = 0; i < n_; ++i) {
      if (!(arm[static_cast<std::size_t>(i)] >= 0.0)) {
        throw std::invalid_argument("sim_bus::Plant: actuator.armature_kgm2[" + std::to_string(i) + "] must be >= 0");
      }
      armature_[i] = arm[static_cast<std::size_t>(i)];
    }
  }
  if (env_.direction_W.norm() > 0.0) env_.direction_W.normalize();
  reset(JointVector::Zero(n_), JointVector::Zero(n_));
}

void Plant::reset(const JointVector& q, const JointVector& qd) {
  if (q.size() != n_ || qd.size() != n_) {
    throw std::invalid_argument("sim_bus::Plant::reset: expected " + std::to_string(n_) + " joints, got q " +
                                std::to_string(q.size()) + ", q̇ " + std::to_string(qd.size()));
  }
  q_ = q;
  qd_ = qd;
  qdd_ = JointVector::Zero(n_);
  tau_cmd_ = JointVector::Zero(n_);
  tau_act_ = JointVector::Zero(n_);
  tau_ext_ = JointVector::Zero(n_);
  rhs_ = JointVector::Zero(n_);
  time_s_ = 0.0;
  set_environment(env_);
}

void Plant::set_environment(const EnvironmentConfig& env) noexcept {
  env_ = env;
  if (env_.direction_W.norm() > 0.0) env_.direction_W.normalize();
  core::forward_kinematics(model_, q_, ws_);
  anchor_W_ = env_.anchor_from_pose ? ws_.X_W_tool.translation() : env_.anchor_W;
  evaluate(time_s_);
}

Eigen::Vector3d Plant::environment_force(const Eigen::Vector3d& x_W, const Eigen::Vector3d& xd_W,
                                         double t_s) const noexcept {
  switch (env_.kind) {
    case EnvironmentKind::kNone:
      return Eigen::Vector3d::Zero();
    case EnvironmentKind::kForce:
      return env_.profile.value(t_s) * env_.direction_W;
    case EnvironmentKind::kDisplacement: {
      const Eigen::Vector3d anchor = anchor_W_ + env_.profile.value(t_s) * env_.direction_W;
      return env_.stiffness_N_per_m * (anchor - x_W) - env_.damping_N_s_per_m * xd_W;
    }
  }
  return Eigen::Vector3d::Zero();
}

void Plant::evaluate(double t_s) noexcept {
  core::forward_kinematics(model_, q_, ws_);
  X_W_tool_ = ws_.X_W_tool;
  Eigen::Vector3d xd = Eigen::Vector3d::Zero();
  for (int j = 0; j < n_; ++j) xd += ws_.Jv_W[static_cast<std::size_t>(j)] * qd_[j];
  f_ext_W_ = environment_force(X_W_tool_.translation(), xd, t_s);
  for (int j = 0; j < n_; ++j) tau_ext_[j] = ws_.Jv_W[static_cast<std::size_t>(j)].dot(f_ext_W_);
}

void Plant::step(TorqueSource& source, double dt_s, int substeps) noexcept {
  if (substeps < 1) substeps = 1;
  const double h = dt_s / substeps;
  const double tau_lag = options_.actuator.time_constant_s;
  // Exact discretisation of the first-order lag over one substep.
  const double alpha = tau_lag > 0.0 ? 1.0 - std::exp(-h / tau_lag) : 1.0;
  const double v_smooth = options_.friction.coulomb_smoothing_rad_s;
  const double k_stop = options_.end_stops.stiffness_Nm_per_rad;
  const double d_stop = options_.end_stops.damping_Nm_s_per_rad;
  for (int s = 0; s < substeps; ++s) {
    evaluate(time_s_);  // kinematics, f_ext and Jvᵀ f at this substep's state
    core::mass_matrix_and_gravity(model_, ws_);
    core::coriolis_torque(model_, q_, qd_, ws_);

    source.motor_torque(q_, qd_, tau_cmd_);
    for (int i = 0; i < n_; ++i) {
      double cmd = tau_cmd_[i];
      if (!std::isfinite(cmd)) cmd = 0.0;  // a motor cannot make NaN: treat as no torque
      const double clipped = std::clamp(cmd, -tau_limit_[i], tau_limit_[i]);
      tau_act_[i] += alpha * (clipped - tau_act_[i]);

      double friction = viscous_[i] * qd_[i];
      if (coulomb_[i] > 0.0) friction += coulomb_[i] * std::tanh(qd_[i] / v_smooth);
      double stop = 0.0;
      if (q_[i] < q_min_[i]) stop = k_stop * (q_min_[i] - q_[i]) - d_stop * qd_[i];
      if (q_[i] > q_max_[i]) stop = k_stop * (q_max_[i] - q_[i]) - d_stop * qd_[i];
      rhs_[i] = tau_act_[i] + stop + tau_ext_[i] - friction - ws_.c[i] - ws_.g[i];
    }
    // The drives' reflected rotor inertia rides on the joint axes: M + diag(armature).
    ws_.M.diagonal() += armature_;
    ldlt_.compute(ws_.M);
    qdd_ = ldlt_.solve(rhs_);
    // Semi-implicit Euler: velocity first, then position with the new velocity.
    qd_ += h * qdd_;
    q_ += h * qd_;
    time_s_ += h;
  }
  evaluate(time_s_);
}

void Plant::rest() noexcept {
  qd_.setZero();
  qdd_.setZero();
  tau_cmd_.setZero();
  tau_act_.setZero();
  evaluate(time_s_);
}

}  // namespace stiffrt::sim_bus
