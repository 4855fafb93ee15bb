#pragma once
// The loop's stability bound on Kc, for the safety stage: a Kc (configured or
// commanded) goes to the controller only when the sampled loop holds it at
// the pose, with the margin limits.stiffness_stability_margin
// (core/control/loop_stability.hpp: the linearised law against M(q) at the
// tick, with one tick of feedback delay and the drives' torque lag
// limits.drive_torque_lag_s). Checked for every set_stiffness command at the
// current pose and for the Kc in force whenever the loop enters active (the
// pose x0 is captured there).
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

  // Whether Kc holds at q with the equilibrium x0; when not, a short reason
  // (for an event) in why. No heap, no throw.
  bool holds(const core::JointVector& q, const core::EquilibriumPose& x0, const core::TaskMatrix& Kc,
             ReasonText& why) noexcept;
  // With x0 at q (entering active captures it there).
  bool holds_at_rest(const core::JointVector& q, const core::TaskMatrix& Kc, ReasonText& why) noexcept;
  const core::LoopStability& last() const noexcept { return last_; }
  double margin() const noexcept { return margin_; }
  const core::LoopTiming& timing() const noexcept { return check_.timing(); }

 private:
  bool verdict(ReasonText& why) noexcept;

  core::StiffnessStability check_;
  core::LoopStability last_;
  double margin_;
};

// The start-up refusal as a config error (not RT): the config file, the key,
// the value, the bound and why.
std::string describe_stiffness_refusal(const RuntimeConfig& config, const core::TaskMatrix& Kc,
                                       const core::JointVector& q, const core::LoopStability& s,
                                       const core::LoopTiming& timing, double margin);

}  // namespace stiffrt::firmware_rt
