#pragma once
// The hold law (and the target of the stop ramp): gravity compensation plus
// joint damping scaled by the inertia each joint sees with the others free,
//
//   τ_i = g_i(q) − rate · q̇_i / (M(q)⁻¹)_ii ,   M = M_links + diag(armature)
//
// so light wrist joints, whose effective inertia is far below M_ii, get
// little damping (stable at the loop rate) and heavy joints firm damping.
// The drives' reflected rotor inertia (limits.drive_armature_kgm2) is part
// of what a joint sees: on a wrist whose rotor outweighs its link many
// times over, damping scaled by the link alone is too weak to stop the arm
// drifting before it is activated.
// Only the diagonal of M⁻¹ is needed: it comes from the LDLᵀ factors,
// (M⁻¹)_ii = Σ_k (L⁻¹)²_{k,π(i)} / D_k, without forming M⁻¹.
// compute() never allocates, throws or prints.
#include <Eigen/Cholesky>
#include <span>

#include "stiffrt/core/model/robot_model.hpp"
#include "stiffrt/core/model/types.hpp"
#include "stiffrt/core/model/workspace.hpp"

namespace stiffrt::firmware_rt {

class HoldTorque {
 public:
  // damping_per_s: safety.hold_damping_per_s; gravity_compensation: false
  // leaves only the damping (controller.gravity_compensation); armature_kgm2:
  // n entries ≥ 0, or empty for none.
  HoldTorque(const core::RobotModel& model, double damping_per_s, bool gravity_compensation,
             const core::JointVector& armature_kgm2 = {});

  // tau_Nm: n entries.
  void compute(const core::JointVector& q_rad, const core::JointVector& qd_rad_s, std::span<double> tau_Nm) noexcept;

  // (M(q)⁻¹)_ii of the last compute() (n entries).
  const core::JointVector& inverse_mass_diagonal() const noexcept { return minv_diagonal_; }

 private:
  void inverse_diagonal_from_factors() noexcept;

  const core::RobotModel& model_;
  double rate_per_s_;
  bool gravity_compensation_;
  core::JointVector armature_kgm2_;
  core::Workspace ws_;  // g(q), M(q)
  Eigen::LDLT<core::JointMatrix> ldlt_;
  core::JointMatrix l_inverse_;      // L⁻¹ (unit lower triangular)
  core::JointVector joint_index_;    // 0, 1, …, n−1
  core::JointVector row_of_joint_;   // π(i): the row of the permuted system joint i lands on
  core::JointVector column_sum_;     // Σ_k (L⁻¹)²_kj / D_k per permuted row j
  core::JointVector minv_diagonal_;
};

}  // namespace stiffrt::firmware_rt
