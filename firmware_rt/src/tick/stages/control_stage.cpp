// The per-tick path of the control stage: no heap, no locks, no exceptions.
#include "tick/stages/control_stage.hpp"

#include <string>

#include "stiffrt/firmware_rt/configuration/controller_settings.hpp"

namespace stiffrt::firmware_rt {

ControlStage::ControlStage(const RuntimeConfig& config, const core::RobotModel& model, core::Controller& controller,
                           std::span<const double> last_sent_Nm)
    : controller_(controller),
      hold_(model, config.safety.hold_damping_per_s, config.controller.gravity_compensation, drive_armature(config, model)),
      last_sent_Nm_(last_sent_Nm),
      configured_direction_(configured_disturbance_direction(config)),
      stiffness_override_(core::TaskMatrix::Zero(model.task_dim(), model.task_dim())),
      direction_override_(core::TaskVector::Zero(model.task_dim())),
      n_(model.dof()),
      m_(model.task_dim()) {
  if (configured_direction_.size() != 0 && configured_direction_.size() != m_) {
    throw ConfigError(config.source_file + ": controller.disturbance_direction: " +
                      std::to_string(configured_direction_.size()) + " entries; expected " + std::to_string(m_));
  }
}

void ControlStage::run(TickRecord& r) noexcept {
  if (r.new_stiffness) {
    stiffness_override_ = r.stiffness;
    have_stiffness_override_ = true;
  }
  if (r.new_direction) {
    direction_override_ = r.direction;
    have_direction_override_ = true;
  }
  const auto n = static_cast<std::size_t>(n_);
  const std::span<double> tau(r.tau_Nm.data(), n);
  if (r.action == TickAction::kHoldTorque) {
    hold_.compute(r.inputs.q_rad, r.inputs.qd_rad_s, tau);
  } else if (r.action == TickAction::kActiveTorque && !active_torque(r)) {
    return;  // r.control_findings says why; the safety stage's review sends the fault action
  }
  if (is_control_torque(r.action)) {
    // A joint without fresh feedback keeps its last torque (the watchdog
    // faults once that has lasted safety.stale_feedback_ticks).
    for (std::size_t k = 0; k < n; ++k) {
      if (r.stale_mask & (std::uint32_t{1} << k)) r.tau_Nm[k] = last_sent_Nm_[k];
    }
    // (In hold, the torque already is the hold torque.)
    if (r.ramping && r.action == TickAction::kActiveTorque) blend_into_hold(r);
  }
}

bool ControlStage::active_torque(TickRecord& r) noexcept {
  if (have_stiffness_override_) {
    r.inputs.stiffness = stiffness_override_;
  } else {
    r.inputs.stiffness.reset();
  }
  if (have_direction_override_) {
    r.inputs.disturbance_direction = direction_override_;
  } else if (configured_direction_.size() == m_) {
    r.inputs.disturbance_direction = configured_direction_;
  } else {
    r.inputs.disturbance_direction.reset();
  }
  const core::ControllerOutput& out = controller_.step(r.inputs);
  if (core::is_fault(out.status)) {
    ReasonText reason;
    reason.assign("controller: ");
    reason.append(core::to_string(out.status));
    r.control_findings.add(reason.view());
    return false;
  }
  for (int i = 0; i < n_; ++i) r.tau_Nm[static_cast<std::size_t>(i)] = out.tau_command_Nm[i];
  r.active = &out;
  return true;
}

void ControlStage::blend_into_hold(TickRecord& r) noexcept {
  // The control torque ramps into the hold torque (gravity compensation
  // and joint damping), which stays until the drives are disabled (real
  // drives then hold with their brakes): the ramp never drops the arm, and
  // an arm the environment still pushes yields slowly instead of spinning
  // up its light wrist once the stiffness is gone.
  const auto n = static_cast<std::size_t>(n_);
  hold_.compute(r.inputs.q_rad, r.inputs.qd_rad_s, std::span<double>(tau_hold_Nm_.data(), n));
  for (std::size_t k = 0; k < n; ++k) {
    double blended = tau_hold_Nm_[k];
    blended += r.ramp_scale * (r.tau_Nm[k] - tau_hold_Nm_[k]);
    r.tau_Nm[k] = blended;
  }
}

}  // namespace stiffrt::firmware_rt
