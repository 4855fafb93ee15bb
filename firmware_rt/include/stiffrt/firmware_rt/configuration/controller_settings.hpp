#pragma once
// The runtime config's `controller` section as core's ControllerConfig: the
// one place where the YAML keys (docs/configuration.md) meet the control law
// (core/include/stiffrt/core/controller_config.hpp). Start-up only.
#include "stiffrt/core/control/controller_config.hpp"
#include "stiffrt/core/control/loop_stability.hpp"
#include "stiffrt/core/model/robot_model.hpp"
#include "stiffrt/firmware_rt/configuration/runtime_config.hpp"

namespace stiffrt::firmware_rt {

// Throws ConfigError naming the config file and key when the section does not
// fit the model (task dimension of Kc, one gain per joint) or core's
// validation refuses it.
core::ControllerConfig make_controller_config(const RuntimeConfig& config, const core::RobotModel& model);

// The fixed disturbance direction of the config as a task vector (empty when
// the config leaves it to the estimator).
core::TaskVector configured_disturbance_direction(const RuntimeConfig& config);

// A reply is read in the tick after the command that asked for it
// (Pipeline::tick_once): the torque of tick k acts on feedback from k − 1.
inline constexpr int kLoopDelayTicks = 1;

// The loop's timing as the stability check of Kc models it: the tick, that
// one tick of delay and the drives' torque lag (limits.drive_torque_lag_s).
core::LoopTiming loop_timing(const RuntimeConfig& config);

// limits.drive_armature_kgm2 per joint of the model (ConfigError naming the
// key when its length is neither 1 nor the model's joint count).
core::JointVector drive_armature(const RuntimeConfig& config, const core::RobotModel& model);

}  // namespace stiffrt::firmware_rt
