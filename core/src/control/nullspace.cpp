#include "stiffrt/core/control/nullspace.hpp"

#include <array>
#include <cmath>
#include <limits>

#include "model/all_finite.hpp"

namespace stiffrt::core {

NullspaceWorkspace::NullspaceWorkspace(int n, int m)
    : M_llt(n),
      Minv_Jt(JointTaskMatrix::Zero(n, m)),
      Lambda_inv(TaskMatrix::Zero(m, m)),
      Lambda_inv_llt(m),
      Lambda(TaskMatrix::Zero(m, m)),
      J_tilde(JointTaskMatrix::Zero(n, m)) {}

namespace {

// Substitutions with the small Cholesky factors in plain loops: at n ≤ 8,
// m ≤ 6 Eigen's blocked triangular solver spends more time packing its
// operands than computing. Row by row, the innermost loop running over the
// independent right-hand sides (the columns of X), so that the dependency
// chain of a substitution is not also the chain of every instruction. L is
// the lower triangle of an Eigen LLT's matrixLLT() (its upper triangle is not
// read).

// 1 / L(i, i): the divisions off the substitutions' dependency chains.
template <typename LMat>
std::array<double, kMaxDof> reciprocal_diagonal(const LMat& L) {
  std::array<double, kMaxDof> inv{};
  for (int i = 0; i < L.rows(); ++i) inv[i] = 1.0 / L(i, i);
  return inv;
}

// X ← L⁻¹ X.
template <typename LMat, typename XMat>
void forward_substitute(const LMat& L, XMat& X) {
  const int n = static_cast<int>(L.rows());
  const std::array<double, kMaxDof> inv = reciprocal_diagonal(L);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < i; ++j) {
      const double l = L(i, j);
      for (int c = 0; c < X.cols(); ++c) X(i, c) -= l * X(j, c);
    }
    for (int c = 0; c < X.cols(); ++c) X(i, c) *= inv[i];
  }
}

// X ← L⁻ᵀ X.
template <typename LMat, typename XMat>
void back_substitute_transposed(const LMat& L, XMat& X) {
  const int n = static_cast<int>(L.rows());
  const std::array<double, kMaxDof> inv = reciprocal_diagonal(L);
  for (int i = n - 1; i >= 0; --i) {
    for (int j = i + 1; j < n; ++j) {
      const double l = L(j, i);
      for (int c = 0; c < X.cols(); ++c) X(i, c) -= l * X(j, c);
    }
    for (int c = 0; c < X.cols(); ++c) X(i, c) *= inv[i];
  }
}

// The projector's algebra after the input checks, on matrix types whose
// sizes the compiler knows for the common arm (7 joints, 6-D task: the loops
// unroll) or on the dynamic-size types otherwise: NN n x n, MN m x n, NM
// n x m, MM m x m. Fills ws from M_llt (already factored) and, if N is
// non-null, N = I − Jᵀ J̃ᵀ of eq. (10).
template <typename NN, typename MN, typename NM, typename MM>
FeasibilityStatus projector_algebra(const TaskJacobian& J, NullspaceWorkspace& ws, JointMatrix* N) {
  const int n = static_cast<int>(J.cols());
  const int m = static_cast<int>(J.rows());
  // With M = L Lᵀ and Y = L⁻¹ Jᵀ: J M⁻¹ Jᵀ = Yᵀ Y (symmetric by
  // construction) and M⁻¹ Jᵀ = L⁻ᵀ Y, one factorisation of M for both.
  const NN L = ws.M_llt.matrixLLT();
  const MN Jf = J;
  NM Y = Jf.transpose();
  forward_substitute(L, Y);
  MM G(m, m);
  for (int c = 0; c < m; ++c) {
    for (int r = c; r < m; ++r) {
      double v = 0.0;
      for (int k = 0; k < n; ++k) v += Y(k, r) * Y(k, c);
      G(r, c) = v;
      G(c, r) = v;
    }
  }
  back_substitute_transposed(L, Y);  // M⁻¹ Jᵀ
  ws.Minv_Jt = Y;
  ws.Lambda_inv = G;
  ws.Lambda_inv_llt.compute(ws.Lambda_inv);
  if (ws.Lambda_inv_llt.info() != Eigen::Success) return FeasibilityStatus::kSingular;
  // Conditioning from the Cholesky diagonal (cheaper than rcond's estimate):
  // the ratio² bounds how far J M⁻¹ Jᵀ is from losing rank.
  const MM LL = ws.Lambda_inv_llt.matrixLLT();
  const double ratio = LL.diagonal().minCoeff() / LL.diagonal().maxCoeff();
  if (!(ratio * ratio > 1e-12)) return FeasibilityStatus::kSingular;
  // Λ = (J M⁻¹ Jᵀ)⁻¹ explicitly (the controller's damping needs it too), then
  // J̃ = M⁻¹ Jᵀ Λ, eq. (11).
  MM Lambda = MM::Identity(m, m);
  forward_substitute(LL, Lambda);
  back_substitute_transposed(LL, Lambda);
  for (int c = 0; c < m; ++c) {
    for (int r = c + 1; r < m; ++r) Lambda(c, r) = Lambda(r, c);  // symmetric to rounding: make it exact
  }
  ws.Lambda = Lambda;
  NM Jt;
  Jt.noalias() = Y.lazyProduct(Lambda);
  ws.J_tilde = Jt;
  if (N != nullptr) {
    NN Nf = NN::Identity(n, n);
    Nf.noalias() -= Jf.transpose().lazyProduct(Jt.transpose());  // eq. (10)
    *N = Nf;
  }
  return FeasibilityStatus::kOk;
}

// dynamically_consistent_inverse, and N when asked for.
FeasibilityStatus projector(const TaskJacobian& J, const JointMatrix& M, NullspaceWorkspace& ws, JointMatrix* N) {
  const int n = static_cast<int>(J.cols());
  const int m = static_cast<int>(J.rows());
  ws.J_tilde.setZero(n, m);
  if (M.rows() != n || M.cols() != n || m < 1) return FeasibilityStatus::kSizeMismatch;
  if (!detail::all_finite(J) || !detail::all_finite(M)) return FeasibilityStatus::kNonFinite;
  ws.M_llt.compute(M);
  if (ws.M_llt.info() != Eigen::Success) return FeasibilityStatus::kNotPositiveDefinite;
  if (n == 7 && m == 6) {
    return projector_algebra<Eigen::Matrix<double, 7, 7>, Eigen::Matrix<double, 6, 7>, Eigen::Matrix<double, 7, 6>,
                             Eigen::Matrix<double, 6, 6>>(J, ws, N);
  }
  return projector_algebra<JointMatrix, TaskJacobian, JointTaskMatrix, TaskMatrix>(J, ws, N);
}

}  // namespace

FeasibilityStatus dynamically_consistent_inverse(const TaskJacobian& J, const JointMatrix& M,
                                                 NullspaceWorkspace& ws) {
  return projector(J, M, ws, nullptr);
}

FeasibilityStatus nullspace_projector(const TaskJacobian& J, const JointMatrix& M, NullspaceWorkspace& ws,
                                      JointMatrix& N) {
  const FeasibilityStatus st = projector(J, M, ws, &N);
  if (st != FeasibilityStatus::kOk) N.setZero(J.cols(), J.cols());
  return st;
}

FeasibilityStatus sigma_gradient_force(const TaskMatrix& Kc, const TaskVector& direction, TaskVector& u) {
  u.setZero(Kc.rows());
  if (Kc.rows() != direction.size() || Kc.cols() != direction.size()) return FeasibilityStatus::kSizeMismatch;
  if (!detail::all_finite(direction) || !detail::all_finite(Kc)) return FeasibilityStatus::kNonFinite;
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
  if (!detail::all_finite(J) || !detail::all_finite(w_tau) || !detail::all_finite(dJtu_dq)) return FeasibilityStatus::kNonFinite;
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
