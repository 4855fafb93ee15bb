#pragma once
// Every temporary of the per-tick model computations (pinocchio's Data,
// MuJoCo's mjData). Sized once from a RobotModel; the functions in
// kinematics.hpp and dynamics.hpp write into it and never allocate.
// Each field says its size and which function fills it.
#include <array>

#include "stiffrt/core/robot_model.hpp"
#include "stiffrt/core/types.hpp"

namespace stiffrt::core {

struct Workspace {
  explicit Workspace(const RobotModel& model);

  int n = 0;  // joints
  int m = 0;  // task dimension

  // forward_kinematics: world pose of link k+1 (the link moved by joint k).
  std::array<Eigen::Isometry3d, kMaxDof> X_W_link{};
  // forward_kinematics: joint k's axis (unit) and a point on it, world frame.
  std::array<Eigen::Vector3d, kMaxDof> axis_W{};
  std::array<Eigen::Vector3d, kMaxDof> p_W_joint{};
  // forward_kinematics: the tool frame in the world.
  Eigen::Isometry3d X_W_tool = Eigen::Isometry3d::Identity();
  // forward_kinematics: task position coordinates (planar: 2, else 3).
  TaskVector x;

  // task_jacobian: m x n geometric Jacobian, world frame ([v; ω] for 6-D).
  TaskJacobian J;
  // jacobian_transpose_force_derivative: n x n, ∂(J(q)ᵀ f)/∂q for a given f.
  JointMatrix dJtf_dq;
  // mass_matrix: n x n joint-space inertia M(q).
  JointMatrix M;
  // gravity_torque: n, g(q) (the torque that holds the arm against gravity).
  JointVector g;
  // coriolis_torque: n, C(q, q̇) q̇.
  JointVector c;
  // inverse_dynamics: n, M q̈ + C q̇ + g.
  JointVector tau;

  // Scratch for the recursive algorithms (spatial velocities, accelerations,
  // forces, composite inertias), one per link. Owned by dynamics.cpp.
  std::array<Eigen::Matrix<double, 6, 1>, kMaxDof> scratch_v{};
  std::array<Eigen::Matrix<double, 6, 1>, kMaxDof> scratch_a{};
  std::array<Eigen::Matrix<double, 6, 1>, kMaxDof> scratch_f{};
  std::array<Eigen::Matrix<double, 6, 6>, kMaxDof> scratch_I{};
  std::array<Eigen::Matrix<double, 6, 1>, kMaxDof> scratch_S{};
};

}  // namespace stiffrt::core
