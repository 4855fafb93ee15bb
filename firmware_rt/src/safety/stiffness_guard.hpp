#pragma once
// The loop's stability bound on Kc, for the safety stage: a Kc (configured or
// commanded) goes to the controller only when the sampled loop holds it at
// the pose, with the margin limits.stiffness_stability_margin
// (core/control/loop_stability.hpp: the linearised law against the plant's
// inertia M(q) + limits.drive_armature_kgm2 at the tick, with one tick of
// feedback delay and the drives' torque lag limits.drive_torque_lag_s).
// Checked for every set_stiffness command at the current pose and for the Kc
// in force whenever the loop enters active (the pose x0 is captured there).
#include <string>
#include <string_view>

#include "stiffrt/core/control/loop_stability.hpp"
#include "stiffrt/core/control/controller.hpp"
#include "stiffrt/firmware_rt/configuration/controller_settings.hpp"
#include "stiffrt/firmware_rt/telemetry/events.hpp"
#include "stiffrt/firmware_rt/configuration/runtime_config.hpp"

namespace stiffrt::firmware_rt {

class StiffnessGuard {
 public:
  // Start-up: sizes the check's workspace (allocates).
  StiffnessGuard(const RuntimeConfig& config, const core::Controller& controller);

  // Whether Kc holds at q with the equilibrium x0 (nullptr: at q itself, as
  // entering active captures it); when not, a short reason (for an event) in
  // why. Two eigenvalue problems of the sampled loop; no heap, no throw.
  bool holds(const core::JointVector& q, const core::EquilibriumPose* x0, const core::TaskMatrix& Kc,
             ReasonText& why) noexcept;

 private:
  core::StiffnessStability check_;
  double margin_;
};

// The start-up refusal as a config error (not RT: it allocates and runs the
// bisection for the critical scale on its own check): the config file, the
// key, the value, the pose, the largest Kc the loop holds there and why.
std::string describe_stiffness_refusal(const RuntimeConfig& config, const core::Controller& controller,
                                       const core::TaskMatrix& Kc, const core::JointVector& q);

}  // namespace stiffrt::firmware_rt
