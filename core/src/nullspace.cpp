#include "stiffrt/core/nullspace.hpp"

#include <cmath>
#include <limits>

namespace stiffrt::core {

NullspaceWorkspace::NullspaceWorkspace(int n, int m)
    : M_llt(n),
      Minv_Jt(JointTaskMatrix::Zero(n, m)),
      Lambda_inv(TaskMatrix::Zero(m, m)),
      Lambda_inv_llt(m),
      J_tilde(JointTaskMatrix::Zero(n, m)) {}

FeasibilityStatus dynamically_consistent_inverse(const TaskJacobian& J, const JointMatrix& M,
                                                 NullspaceWorkspace& ws) {
  const int n = static_cast<int>(J.cols());
  const int m = static_cast<int>(J.rows());
  ws.J_tilde.setZero(n, m);
  if (M.rows() != n || M.cols() != n || m < 1) return FeasibilityStatus::kSizeMismatch;
  if (!J.allFinite() || !M.allFinite()) return FeasibilityStatus::kNonFinite;
  ws.M_llt.compute(M);
  if (ws.M_llt.info() != Eigen::Success) return FeasibilityStatus::kNotPositiveDefinite;
  ws.Minv_Jt = J.transpose();
  ws.M_llt.solveInPlace(ws.Minv_Jt);
  ws.Lambda_inv.noalias() = J * ws.Minv_Jt;
  ws.Lambda_inv_llt.compute(ws.Lambda_inv);
  if (ws.Lambda_inv_llt.info() != Eigen::Success) return FeasibilityStatus::kSingular;
  // Conditioning from the Cholesky diagonal (cheaper than rcond's estimate):
  // the ratio² bounds how far J M⁻¹ Jᵀ is from losing rank.
  const double ratio = ws.Lambda_inv_llt.matrixLLT().diagonal().minCoeff() /
                       ws.Lambda_inv_llt.matrixLLT().diagonal().maxCoeff();
  if (!(ratio * ratio > 1e-12)) return FeasibilityStatus::kSingular;
  // J̃ = M⁻¹ Jᵀ Λ, Λ = (J M⁻¹ Jᵀ)⁻¹, eq. (11); Λ symmetric so J̃ᵀ = Λ (M⁻¹ Jᵀ)ᵀ.
  TaskJacobian Jt_tilde_T = ws.Minv_Jt.transpose();
  ws.Lambda_inv_llt.solveInPlace(Jt_tilde_T);
  ws.J_tilde = Jt_tilde_T.transpose();
  return FeasibilityStatus::kOk;
}

FeasibilityStatus nullspace_projector(const TaskJacobian& J, const JointMatrix& M, NullspaceWorkspace& ws,
                                      JointMatrix& N) {
  const int n = static_cast<int>(J.cols());
  const FeasibilityStatus st = dynamically_consistent_inverse(J, M, ws);
  if (st != FeasibilityStatus::kOk) {
    N.setZero(n, n);
    return st;
  }
  N.setIdentity(n, n);
  // lazyProduct: at n ≈ 7 the coefficient loop beats Eigen's GEMM path.
  N.noalias() -= J.transpose().lazyProduct(ws.J_tilde.transpose());  // eq. (10)
  return FeasibilityStatus::kOk;
}

FeasibilityStatus sigma_gradient_force(const TaskMatrix& Kc, const TaskVector& direction, TaskVector& u) {
  u.setZero(Kc.rows());
  if (Kc.rows() != direction.size() || Kc.cols() != direction.size()) return FeasibilityStatus::kSizeMismatch;
  if (!direction.allFinite() || !Kc.allFinite()) return FeasibilityStatus::kNonFinite;
  const double norm = direction.norm();
  if (!(norm > 1e-12)) return FeasibilityStatus::kZeroDirection;
  u.noalias() = Kc * direction;
  u /= norm;
  return FeasibilityStatus::kOk;
}

FeasibilityStatus sigma_squared_gradient(const TaskJacobian& J, const TaskMatrix& Kc, const JointVector& w_tau,
                                         const TaskVector& direction, const JointMatrix& dJtu_dq,
                                         double& sigma_sq_m2, JointVector& grad) {
  const int n = static_cast<int>(J.cols());
  sigma_sq_m2 = 0.0;
  grad.setZero(n);
  if (w_tau.size() != n || dJtu_dq.rows() != n || dJtu_dq.cols() != n || Kc.rows() != J.rows()) {
    return FeasibilityStatus::kSizeMismatch;
  }
  if (!J.allFinite() || !w_tau.allFinite() || !dJtu_dq.allFinite()) return FeasibilityStatus::kNonFinite;
  TaskVector u;
  const FeasibilityStatus st = sigma_gradient_force(Kc, direction, u);
  if (st != FeasibilityStatus::kOk) return st;
  JointVector v;
  v.noalias() = J.transpose() * u;           // y = Jᵀ u
  v = v.cwiseProduct(w_tau);                 // Wτ y
  const double a = v.squaredNorm();          // dᵀ A d, eq. (5)/(8)
  if (!(a > 0.0)) {
    sigma_sq_m2 = std::numeric_limits<double>::infinity();
    return FeasibilityStatus::kUnbounded;
  }
  v = v.cwiseProduct(w_tau);                 // Wτ² Jᵀ u
  sigma_sq_m2 = 1.0 / a;                     // σ², eq. (8)
  grad.noalias() = dJtu_dq.transpose() * v;  // ½ ∂a/∂q
  grad *= -2.0 / (a * a);                    // ∂σ²/∂q = −a⁻² ∂a/∂q
  return FeasibilityStatus::kOk;
}

}  // namespace stiffrt::core
