#pragma once
// Rigid-body dynamics of the serial chain: M(q) q̈ + C(q, q̇) q̇ + g(q) = τ.
// None of these allocate or throw; sizes must match the model the workspace
// was made for.
#include "stiffrt/core/model/kinematics.hpp"
#include "stiffrt/core/model/robot_model.hpp"
#include "stiffrt/core/model/workspace.hpp"

namespace stiffrt::core {

// Fills ws.M (composite rigid body algorithm). Runs its own kinematics.
void mass_matrix(const RobotModel& model, const JointVector& q, Workspace& ws);

// Fills ws.g, the gravity torque (the gradient of the potential energy, which
// equals RNEA with q̇ = q̈ = 0). Runs its own kinematics.
void gravity_torque(const RobotModel& model, const JointVector& q, Workspace& ws);

// Fills ws.c = C(q, q̇) q̇ (RNEA with zero gravity and q̈ = 0). Runs its own
// kinematics.
void coriolis_torque(const RobotModel& model, const JointVector& q, const JointVector& qd, Workspace& ws);

// Fills ws.tau = M q̈ + C q̇ + g (full RNEA). Runs its own kinematics.
void inverse_dynamics(const RobotModel& model, const JointVector& q, const JointVector& qd, const JointVector& qdd,
                      Workspace& ws);

// Fills ws.M and ws.g (and the link/composite inertia fields) from the
// kinematics already in ws. Needs forward_kinematics(q).
void mass_matrix_and_gravity(const RobotModel& model, Workspace& ws);

// The whole per-tick model update in one kinematics pass: forward_kinematics,
// task_jacobian, jacobian_transpose_force_derivative(f), mass_matrix_and_gravity.
// Fills ws.X_W_*, ws.x, ws.J, ws.dJtf_dq, ws.M and ws.g.
void update_all(const RobotModel& model, const JointVector& q, const TaskVector& f, Workspace& ws);

}  // namespace stiffrt::core
