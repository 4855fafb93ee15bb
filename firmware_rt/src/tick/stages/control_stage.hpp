#pragma once
// Stage 3, control: the mode's torque for the action the safety stage chose.
//   hold:   HoldTorque, g(q) − rate · q̇ / (M⁻¹)_ii
//   active: core::Controller::step, eq. (3)–(12), with the operator's Kc and
//           disturbance direction when given
// A joint without fresh feedback keeps the torque last sent to it; during
// the stop ramp the active torque blends into the hold torque. The fault
// torque is the safety stage's (it writes it itself). A controller fault is
// written to r.control_findings, and the safety stage's review makes the tick
// send the fault action instead; control never calls another stage. No
// statistics here: the observe stage reads the output.
#include <array>
#include <span>

#include "stiffrt/core/control/controller.hpp"
#include "stiffrt/firmware_rt/configuration/runtime_config.hpp"
#include "stiffrt/firmware_rt/safety/hold_torque.hpp"
#include "tick/tick_record.hpp"

namespace stiffrt::firmware_rt {

class ControlStage {
 public:
  // last_sent_Nm: the act stage's torque in effect on the drives (n entries).
  ControlStage(const RuntimeConfig& config, const core::RobotModel& model, core::Controller& controller,
               std::span<const double> last_sent_Nm);

  void run(TickRecord& r) noexcept;

 private:
  bool active_torque(TickRecord& r) noexcept;
  void blend_into_hold(TickRecord& r) noexcept;

  core::Controller& controller_;
  HoldTorque hold_;
  std::array<double, kMaxJoints> tau_hold_Nm_{};   // the ramp's target
  std::span<const double> last_sent_Nm_;
  core::TaskVector configured_direction_;  // controller.disturbance_direction (empty: estimate)
  core::TaskMatrix stiffness_override_;    // the operator's Kc, once given
  bool have_stiffness_override_ = false;
  core::TaskVector direction_override_;    // the operator's direction, once given
  bool have_direction_override_ = false;
  int n_;
  int m_;
};

}  // namespace stiffrt::firmware_rt
