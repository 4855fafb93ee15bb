#pragma once
// Rigid-body dynamics of the serial chain: M(q) q̈ + C(q, q̇) q̇ + g(q) = τ.
// None of these allocate or throw.
#include "stiffrt/core/robot_model.hpp"
#include "stiffrt/core/workspace.hpp"

namespace stiffrt::core {

// Fills ws.M (composite rigid body algorithm). Runs its own kinematics.
void mass_matrix(const RobotModel& model, const JointVector& q, Workspace& ws);

// Fills ws.g, the gravity torque (RNEA with q̇ = q̈ = 0).
void gravity_torque(const RobotModel& model, const JointVector& q, Workspace& ws);

// Fills ws.c = C(q, q̇) q̇ (RNEA with zero gravity and q̈ = 0).
void coriolis_torque(const RobotModel& model, const JointVector& q, const JointVector& qd, Workspace& ws);

// Fills ws.tau = M q̈ + C q̇ + g (full RNEA).
void inverse_dynamics(const RobotModel& model, const JointVector& q, const JointVector& qd,
                      const JointVector& qdd, Workspace& ws);

}  // namespace stiffrt::core
