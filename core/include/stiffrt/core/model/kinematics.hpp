#pragma once
// Forward kinematics and Jacobians, written into a Workspace. None of these
// allocate or throw; sizes must match the model the workspace was made for
// (q.size() == model.dof(), f.size() == model.task_dim()).
#include "stiffrt/core/model/robot_model.hpp"
#include "stiffrt/core/model/workspace.hpp"

namespace stiffrt::core {

// Fills ws.X_W_link, ws.axis_W, ws.p_W_joint, ws.X_W_tool, ws.x and the full
// 6-D Jacobian columns ws.Jv_W / ws.Jw_W (one pass; everything below reuses it).
void forward_kinematics(const RobotModel& model, const JointVector& q, Workspace& ws);

// Fills ws.J (m x n) in the model's task space. Needs forward_kinematics(q).
void task_jacobian(const RobotModel& model, Workspace& ws);

// Fills ws.dJtf_dq = ∂(J(q)ᵀ f)/∂q (n x n) for a task force f held constant in
// the world frame — the load-dependent stiffness term of eq. (1)–(3). Entry
// (j, i) is ∂(Jᵀf)_j/∂q_i. For 6-D tasks f = [force; moment] at the tool
// point; for planar tasks f = [fx, fy]. Needs forward_kinematics(q).
void jacobian_transpose_force_derivative(const RobotModel& model, const TaskVector& f, Workspace& ws);

}  // namespace stiffrt::core
