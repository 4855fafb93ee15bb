// Controller inputs of an arm at rest at q: no joint velocity, no measured
// torque, one 1 kHz tick. The common start of the controller tests.
// Header-only: the including test links stiffrt::core.
#pragma once
#include "stiffrt/core/control/controller.hpp"

namespace stiffrt::test_support {

inline core::ControllerInputs resting_inputs(const core::JointVector& q) {
  core::ControllerInputs in;
  in.q_rad = q;
  in.qd_rad_s = core::JointVector::Zero(q.size());
  in.tau_measured_Nm = core::JointVector::Zero(q.size());
  in.dt_s = 1e-3;
  return in;
}

}  // namespace stiffrt::test_support
