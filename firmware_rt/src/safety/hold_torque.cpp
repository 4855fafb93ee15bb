#include "stiffrt/firmware_rt/safety/hold_torque.hpp"

#include "stiffrt/core/model/dynamics.hpp"
#include "stiffrt/core/model/kinematics.hpp"

namespace stiffrt::firmware_rt {

HoldTorque::HoldTorque(const core::RobotModel& model, double damping_per_s, bool gravity_compensation,
                       const core::JointVector& armature_kgm2)
    : model_(model),
      rate_per_s_(damping_per_s),
      gravity_compensation_(gravity_compensation),
      armature_kgm2_(armature_kgm2.size() == model.dof() ? armature_kgm2 : core::JointVector::Zero(model.dof())),
      ws_(model),
      ldlt_(model.dof()),
      l_inverse_(core::JointMatrix::Identity(model.dof(), model.dof())),
      joint_index_(core::JointVector::Zero(model.dof())),
      row_of_joint_(core::JointVector::Zero(model.dof())),
      column_sum_(core::JointVector::Zero(model.dof())),
      minv_diagonal_(core::JointVector::Zero(model.dof())) {}

void HoldTorque::compute(const core::JointVector& q_rad, const core::JointVector& qd_rad_s,
                         std::span<double> tau_Nm) noexcept {
  core::forward_kinematics(model_, q_rad, ws_);
  core::mass_matrix_and_gravity(model_, ws_);
  ws_.M.diagonal() += armature_kgm2_;
  ldlt_.compute(ws_.M);
  inverse_diagonal_from_factors();
  for (int i = 0; i < model_.dof(); ++i) {
    const double g = gravity_compensation_ ? ws_.g[i] : 0.0;
    const double minv_ii = minv_diagonal_[i];
    const double inertia = minv_ii > 0.0 ? 1.0 / minv_ii : 0.0;
    tau_Nm[static_cast<std::size_t>(i)] = g - rate_per_s_ * inertia * qd_rad_s[i];
  }
}

void HoldTorque::inverse_diagonal_from_factors() noexcept {
  // Eigen's LDLT: M = Pᵀ L D Lᵀ P, so M⁻¹ = Pᵀ L⁻ᵀ D⁻¹ L⁻¹ P and
  // (M⁻¹)_ii = Σ_k (L⁻¹)²_{k,π(i)} / D_k, where P e_i = e_π(i).
  const int n = model_.dof();
  const auto& factors = ldlt_.matrixLDLT();  // strictly lower part: L (its unit diagonal implied)
  const auto& d = ldlt_.vectorD();
  // L⁻¹ column by column: W_jj = 1, W_rj = −Σ_{k=j}^{r−1} L_rk W_kj; and
  // the column's Σ_k W²_kj / D_k on the way.
  for (int j = 0; j < n; ++j) {
    double sum_sq = 1.0 / d[j];
    for (int r = j + 1; r < n; ++r) {
      double s = factors(r, j);
      for (int k = j + 1; k < r; ++k) s += factors(r, k) * l_inverse_(k, j);
      l_inverse_(r, j) = -s;
      sum_sq += l_inverse_(r, j) * l_inverse_(r, j) / d[r];
    }
    column_sum_[j] = sum_sq;
  }
  // (Pᵀ x)_i = x_π(i): applied to x = (0, 1, …, n−1) it gives π.
  for (int i = 0; i < n; ++i) joint_index_[i] = static_cast<double>(i);
  row_of_joint_ = ldlt_.transpositionsP().transpose() * joint_index_;
  for (int i = 0; i < n; ++i) minv_diagonal_[i] = column_sum_[static_cast<int>(row_of_joint_[i])];
}

}  // namespace stiffrt::firmware_rt
