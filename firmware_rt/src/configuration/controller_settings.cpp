#include "stiffrt/firmware_rt/configuration/controller_settings.hpp"

#include <string>

namespace stiffrt::firmware_rt {
namespace {

[[noreturn]] void fail(const RuntimeConfig& c, const std::string& key, const std::string& problem,
                       const std::string& expected) {
  throw ConfigError(c.source_file + ": " + key + ": " + problem + "; expected " + expected);
}

// One entry = the same gain on every joint, else one per joint.
core::JointVector per_joint(const RuntimeConfig& c, const std::string& key, const std::vector<double>& values,
                            int n) {
  core::JointVector v(n);
  if (values.size() == 1) {
    v.setConstant(values[0]);
  } else if (static_cast<int>(values.size()) == n) {
    for (int i = 0; i < n; ++i) v[i] = values[static_cast<std::size_t>(i)];
  } else {
    fail(c, key, "got " + std::to_string(values.size()) + " entries",
         "one number or one per joint (" + std::to_string(n) + " joints in the model)");
  }
  return v;
}

}  // namespace

core::TaskVector configured_disturbance_direction(const RuntimeConfig& config) {
  const auto& d = config.controller.disturbance_direction;
  core::TaskVector v(static_cast<int>(d.size()));
  for (std::size_t i = 0; i < d.size(); ++i) v[static_cast<int>(i)] = d[i];
  if (v.size() > 0) v.normalize();
  return v;
}

core::ControllerConfig make_controller_config(const RuntimeConfig& config, const core::RobotModel& model) {
  const auto& ctl = config.controller;
  const int n = model.dof();
  const int m = model.task_dim();
  if (ctl.task_dim() != m) {
    fail(config, "controller.stiffness",
         "a " + std::to_string(ctl.task_dim()) + " x " + std::to_string(ctl.task_dim()) + " matrix for the model " +
             model.source,
         "a " + std::to_string(m) + " x " + std::to_string(m) + " matrix (the model's task dimension)");
  }
  core::ControllerConfig c = core::default_controller_config(model);
  c.stiffness = ctl.stiffness;
  c.damping.resize(0, 0);  // D from damping_ratio and the task inertia
  c.damping_ratio = ctl.damping_ratio;
  c.stiffness_ramp_s = ctl.stiffness_ramp_s;
  c.nullspace_gain = ctl.nullspace.gain;
  c.nullspace_damping = core::JointVector::Constant(n, ctl.nullspace.damping_Nms_rad);
  c.joint_limit_zone_rad = ctl.nullspace.joint_limit_zone_rad;
  c.joint_limit_frequency_Hz = ctl.nullspace.joint_limit_frequency_Hz;
  // eq. (9): w_1 on the disturbance direction, w_2.. on fixed task axes.
  const auto& w = ctl.nullspace.axis_weights;
  c.disturbance_weight = w.empty() ? 1.0 : w[0];
  c.fixed_terms.clear();
  for (std::size_t i = 1; i < w.size(); ++i) {
    core::NullspaceTerm term;
    term.direction = core::TaskVector::Unit(m, static_cast<int>(i - 1));
    term.weight = w[i];
    c.fixed_terms.push_back(term);
  }
  c.torque_gain = per_joint(config, "controller.torque_loop.k_tau", ctl.torque_loop.k_tau, n);
  c.torque_rate_gain_s = per_joint(config, "controller.torque_loop.k_tau_dot_s", ctl.torque_loop.k_tau_dot_s, n);
  c.torque_rate_cutoff_Hz = ctl.torque_loop.derivative_filter_hz;
  c.gravity_compensation = ctl.gravity_compensation;
  try {
    c.validate(model);
  } catch (const core::ControllerConfigError& e) {
    fail(config, "controller", e.what(), "a controller section the model accepts");
  }
  return c;
}

core::JointVector drive_armature(const RuntimeConfig& config, const core::RobotModel& model) {
  return per_joint(config, "limits.drive_armature_kgm2", config.limits.drive_armature_kgm2, model.dof());
}

core::LoopTiming loop_timing(const RuntimeConfig& config) {
  core::LoopTiming t;
  t.period_s = static_cast<double>(config.loop.period_ns()) * 1e-9;
  t.delay_ticks = kLoopDelayTicks;
  t.drive_lag_s = config.limits.drive_torque_lag_s;
  return t;
}

}  // namespace stiffrt::firmware_rt
