#pragma once
// The runtime config's `controller` section as core's ControllerConfig: the
// one place where the YAML keys (docs/configuration.md) meet the control law
// (core/include/stiffrt/core/controller_config.hpp). Start-up only.
#include "stiffrt/core/control/controller_config.hpp"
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

}  // namespace stiffrt::firmware_rt
