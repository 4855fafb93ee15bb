// Forward kinematics and Jacobians of a serial chain, all in the world frame.
// One pass computes link poses, joint axes and the 6-D Jacobian columns of the
// tool point; the task Jacobian and ∂(Jᵀf)/∂q are read off those columns.
#include "stiffrt/core/model/kinematics.hpp"

#include <cmath>

namespace stiffrt::core {

namespace {

// Rotation by angle q about the unit axis a (Rodrigues).
Eigen::Matrix3d rotation_about(const Eigen::Vector3d& a, double q) {
  const double s = std::sin(q);
  const double c = std::cos(q);
  const double v = 1.0 - c;
  Eigen::Matrix3d R;
  R(0, 0) = c + a.x() * a.x() * v;
  R(1, 1) = c + a.y() * a.y() * v;
  R(2, 2) = c + a.z() * a.z() * v;
  const double xy = a.x() * a.y() * v;
  const double xz = a.x() * a.z() * v;
  const double yz = a.y() * a.z() * v;
  R(0, 1) = xy - a.z() * s;
  R(1, 0) = xy + a.z() * s;
  R(0, 2) = xz + a.y() * s;
  R(2, 0) = xz - a.y() * s;
  R(1, 2) = yz - a.x() * s;
  R(2, 1) = yz + a.x() * s;
  return R;
}

}  // namespace

void forward_kinematics(const RobotModel& model, const JointVector& q, Workspace& ws) {
  const int n = ws.n;
  Eigen::Matrix3d R = model.X_W_base.linear();
  Eigen::Vector3d p = model.X_W_base.translation();
  for (int k = 0; k < n; ++k) {
    const Joint& joint = model.joints[k];
    // Joint frame in the world (fixed to the parent link).
    const Eigen::Matrix3d R_joint = R * joint.X_parent_joint.linear();
    const Eigen::Vector3d p_joint = R * joint.X_parent_joint.translation() + p;
    const Eigen::Vector3d a = R_joint * joint.axis;
    ws.axis_W[k] = a;
    ws.p_W_joint[k] = p_joint;
    if (joint.type == JointType::kRevolute) {
      // Rotating about the world-frame axis from the left equals rotating
      // about the joint-frame axis from the right.
      R.noalias() = rotation_about(a, q[k]) * R_joint;
      p = p_joint;
    } else {
      R = R_joint;
      p = p_joint + a * q[k];
    }
    ws.X_W_link[k].linear() = R;
    ws.X_W_link[k].translation() = p;
  }
  const Eigen::Vector3d p_tool = R * model.X_last_tool.translation() + p;
  ws.X_W_tool.linear().noalias() = R * model.X_last_tool.linear();
  ws.X_W_tool.translation() = p_tool;

  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d& a = ws.axis_W[k];
    if (model.joints[k].type == JointType::kRevolute) {
      ws.Jv_W[k] = a.cross(p_tool - ws.p_W_joint[k]);
      ws.Jw_W[k] = a;
    } else {
      ws.Jv_W[k] = a;
      ws.Jw_W[k].setZero();
    }
  }

  if (model.task == TaskSpace::kPlanarXY) {
    ws.x[0] = p_tool.x();
    ws.x[1] = p_tool.y();
  } else {
    ws.x.head<3>() = p_tool;
  }
}

void task_jacobian(const RobotModel& model, Workspace& ws) {
  const int n = ws.n;
  switch (model.task) {
    case TaskSpace::kPlanarXY:
      for (int k = 0; k < n; ++k) ws.J.col(k) = ws.Jv_W[k].head<2>();
      break;
    case TaskSpace::kPosition3D:
      for (int k = 0; k < n; ++k) ws.J.col(k) = ws.Jv_W[k];
      break;
    case TaskSpace::kPose6D:
      for (int k = 0; k < n; ++k) {
        ws.J.col(k).head<3>() = ws.Jv_W[k];
        ws.J.col(k).tail<3>() = ws.Jw_W[k];
      }
      break;
  }
}

// (Jᵀf)_j = Jv_j·F + Jw_j·N. Moving joint i turns every vector downstream of
// it: ∂Jw_j/∂q_i = Jw_i × Jw_j and ∂Jv_j/∂q_i = Jw_i × Jv_j for i < j (the
// whole column j rotates with joint i), while for i ≥ j only the tool point
// moves, ∂Jv_j/∂q_i = Jw_j × Jv_i, and Jw_j stays. With u_i = Jv_i × F and
// s_j = u_j + Jw_j × N every entry becomes one dot product:
//   i ≥ j: D(j, i) = Jw_j · u_i,     i < j: D(j, i) = Jw_i · s_j.
// Prismatic joints have Jw = 0, which makes both formulas right for them too.
void jacobian_transpose_force_derivative(const RobotModel& model, const TaskVector& f, Workspace& ws) {
  const int n = ws.n;
  Eigen::Vector3d F = Eigen::Vector3d::Zero();
  Eigen::Vector3d N = Eigen::Vector3d::Zero();
  switch (model.task) {
    case TaskSpace::kPlanarXY:
      F.x() = f[0];
      F.y() = f[1];
      break;
    case TaskSpace::kPosition3D:
      F = f.head<3>();
      break;
    case TaskSpace::kPose6D:
      F = f.head<3>();
      N = f.tail<3>();
      break;
  }
  std::array<Eigen::Vector3d, kMaxDof> u;
  std::array<Eigen::Vector3d, kMaxDof> s;
  for (int i = 0; i < n; ++i) {
    u[i] = ws.Jv_W[i].cross(F);
    s[i] = u[i] + ws.Jw_W[i].cross(N);
  }
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < j; ++i) ws.dJtf_dq(j, i) = ws.Jw_W[i].dot(s[j]);
    for (int i = j; i < n; ++i) ws.dJtf_dq(j, i) = ws.Jw_W[j].dot(u[i]);
  }
}

}  // namespace stiffrt::core
