#pragma once
// Every temporary of the per-tick model computations (pinocchio's Data,
// MuJoCo's mjData). Sized once from a RobotModel; the functions in
// kinematics.hpp and dynamics.hpp write into it and never allocate.
// Each field says its size and which function fills it. All vectors are in
// the world frame W unless the name says otherwise.
#include <array>

#include "stiffrt/core/model/robot_model.hpp"
#include "stiffrt/core/model/types.hpp"

namespace stiffrt::core {

struct Workspace {
  // Throws ModelError if the model has more than kMaxDof joints or fewer link
  // inertias than joints (the model need not be validated otherwise).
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
  // forward_kinematics: column k of the full 6-D geometric Jacobian of the
  // tool point, whatever the task space: linear part Jv (tool point velocity
  // per unit q̇_k) and angular part Jw (zero for a prismatic joint).
  std::array<Eigen::Vector3d, kMaxDof> Jv_W{};
  std::array<Eigen::Vector3d, kMaxDof> Jw_W{};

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

  // mass_matrix, coriolis_torque, inverse_dynamics: per link k (moved by
  // joint k), its centre of mass and its inertia about that COM, world axes.
  std::array<Eigen::Vector3d, kMaxDof> com_W{};
  std::array<Eigen::Matrix3d, kMaxDof> inertia_W{};
  // mass_matrix, gravity_torque: composite body k = links k..n-1 (everything
  // joint k moves): mass, centre of mass, inertia about that COM (world axes;
  // gravity_torque leaves the inertia alone).
  std::array<double, kMaxDof> composite_mass_kg{};
  std::array<Eigen::Vector3d, kMaxDof> composite_com_W{};
  std::array<Eigen::Matrix3d, kMaxDof> composite_inertia_W{};

  // Scratch of the recursive Newton–Euler pass (coriolis_torque,
  // inverse_dynamics), per link: the force and the moment about the COM that
  // the link's motion needs.
  std::array<Eigen::Vector3d, kMaxDof> rnea_force_W{};
  std::array<Eigen::Vector3d, kMaxDof> rnea_moment_W{};
};

}  // namespace stiffrt::core
