#include "stiffrt/core/feasibility/sfe.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

#include "model/all_finite.hpp"
#include "feasibility/jacobi_eigen.hpp"

namespace stiffrt::core {

SfeWorkspace::SfeWorkspace(int n, int m)
    : KJW(TaskJacobian::Zero(m, n)), A(TaskMatrix::Zero(m, m)), eig(m), V_warm(TaskMatrix::Identity(m, m)) {}

JointVector torque_scaling(const JointVector& torque_limits_Nm) {
  JointVector w(torque_limits_Nm.size());
  for (int i = 0; i < w.size(); ++i) {
    const double lim = torque_limits_Nm[i];
    w[i] = (lim > 0.0 && std::isfinite(lim)) ? 1.0 / lim : std::numeric_limits<double>::quiet_NaN();
  }
  return w;
}

namespace {

bool sizes_ok(const TaskJacobian& J, const TaskMatrix& Kc, const JointVector& w_tau) {
  return J.rows() >= 1 && Kc.rows() == J.rows() && Kc.cols() == J.rows() && w_tau.size() == J.cols();
}

}  // namespace

FeasibilityStatus sfe_matrix(const TaskJacobian& J, const TaskMatrix& Kc, const JointVector& w_tau,
                             TaskMatrix& A) {
  if (!sizes_ok(J, Kc, w_tau)) {
    A.resize(0, 0);
    return FeasibilityStatus::kSizeMismatch;
  }
  if (!detail::all_finite(J) || !detail::all_finite(Kc) || !detail::all_finite(w_tau)) {
    A.setZero(J.rows(), J.rows());
    return FeasibilityStatus::kNonFinite;
  }
  TaskJacobian KJW;
  KJW.noalias() = Kc * J;
  KJW = KJW * w_tau.asDiagonal();
  A.resize(J.rows(), J.rows());
  A.noalias() = KJW * KJW.transpose();  // eq. (5)
  return FeasibilityStatus::kOk;
}

namespace {

// ws.KJW = Kc J Wτ and ws.A = KJW KJWᵀ (eq. (5), symmetric by construction:
// the lower triangle mirrored), on matrix types whose sizes the compiler
// knows for the common arm (7 joints, 6-D task) or the dynamic ones
// otherwise: MN m x n, MM m x m.
template <typename MN, typename MM>
void sfe_matrix_sized(const TaskJacobian& J, const TaskMatrix& Kc, const JointVector& w_tau, SfeWorkspace& ws) {
  const int m = static_cast<int>(J.rows());
  const int n = static_cast<int>(J.cols());
  MN JW = J;
  for (int k = 0; k < n; ++k) JW.col(k) *= w_tau[k];
  const MM K = Kc;
  MN KJW;
  KJW.noalias() = K.lazyProduct(JW);
  MM A(m, m);
  for (int c = 0; c < m; ++c) {
    for (int r = c; r < m; ++r) {
      const double v = KJW.row(r).dot(KJW.row(c));
      A(r, c) = v;
      A(c, r) = v;
    }
  }
  ws.KJW = KJW;
  ws.A = A;
}

// A = Kc J Wτ Wτ Jᵀ Kc into ws.A, eq. (5).
FeasibilityStatus sfe_matrix_into(const TaskJacobian& J, const TaskMatrix& Kc, const JointVector& w_tau,
                                  SfeWorkspace& ws) {
  const int m = static_cast<int>(J.rows());
  if (!sizes_ok(J, Kc, w_tau)) return FeasibilityStatus::kSizeMismatch;
  if (!detail::all_finite(J) || !detail::all_finite(Kc) || !detail::all_finite(w_tau)) return FeasibilityStatus::kNonFinite;
  if (m == 6 && J.cols() == 7) {
    sfe_matrix_sized<Eigen::Matrix<double, 6, 7>, Eigen::Matrix<double, 6, 6>>(J, Kc, w_tau, ws);
  } else {
    sfe_matrix_sized<TaskJacobian, TaskMatrix>(J, Kc, w_tau, ws);
  }
  return FeasibilityStatus::kOk;
}

// Semi-axes 1/sqrt(λ) from the ascending eigenvalues in out (major first).
void fill_semi_axes(SfeAxes& out) {
  const int m = static_cast<int>(out.eigenvalues.size());
  out.semi_axes_m.resize(m);
  const double lambda_max = out.eigenvalues[m - 1];
  const double tol = 1e-14 * lambda_max;
  for (int i = 0; i < m; ++i) {
    const double lambda = out.eigenvalues[i];
    out.semi_axes_m[i] = lambda > tol && lambda > 0.0 ? 1.0 / std::sqrt(lambda)
                                                     : std::numeric_limits<double>::infinity();
  }
}

FeasibilityStatus full_decomposition(SfeWorkspace& ws, SfeAxes& out) {
  ws.eig.compute(ws.A);
  if (ws.eig.info() != Eigen::Success) return FeasibilityStatus::kNonFinite;
  out.eigenvalues = ws.eig.eigenvalues();
  out.axes = ws.eig.eigenvectors();
  fill_semi_axes(out);
  return FeasibilityStatus::kOk;
}

}  // namespace

FeasibilityStatus sfe_axes(const TaskJacobian& J, const TaskMatrix& Kc, const JointVector& w_tau,
                           SfeWorkspace& ws, SfeAxes& out) {
  const FeasibilityStatus st = sfe_matrix_into(J, Kc, w_tau, ws);
  if (st != FeasibilityStatus::kOk) return st;
  return full_decomposition(ws, out);
}

FeasibilityStatus sfe_axes_tracking(const TaskJacobian& J, const TaskMatrix& Kc, const JointVector& w_tau,
                                    SfeWorkspace& ws, SfeAxes& out) {
  constexpr int kRefreshEvery = 1024;
  const FeasibilityStatus st = sfe_matrix_into(J, Kc, w_tau, ws);
  if (st != FeasibilityStatus::kOk) {
    ws.warm = false;
    return st;
  }
  const int m = static_cast<int>(ws.A.rows());
  if (ws.warm && ws.V_warm.rows() == m && ++ws.warm_calls < kRefreshEvery) {
    out.axes = ws.V_warm;
    if (detail::jacobi_eigen_warm(ws.A, out.axes, out.eigenvalues)) {
      fill_semi_axes(out);
      ws.V_warm = out.axes;
      return FeasibilityStatus::kOk;
    }
  }
  const FeasibilityStatus full = full_decomposition(ws, out);
  ws.warm = full == FeasibilityStatus::kOk;
  ws.warm_calls = 0;
  if (ws.warm) ws.V_warm = out.axes;
  return full;
}

FeasibilityStatus sfe_sigma(const TaskMatrix& A, const TaskVector& direction, double& sigma_m) {
  sigma_m = 0.0;
  if (A.rows() != direction.size() || A.cols() != direction.size() || direction.size() == 0) {
    return FeasibilityStatus::kSizeMismatch;
  }
  if (!detail::all_finite(direction) || !detail::all_finite(A)) return FeasibilityStatus::kNonFinite;
  const double norm = direction.norm();
  if (!(norm > 1e-12)) return FeasibilityStatus::kZeroDirection;
  const double q = direction.dot(A * direction) / (norm * norm);
  // dᵀ A d is quadratic in J: rounding leaves ~1e-32 ‖A‖ where it is 0.
  if (!(q > 1e-24 * A.cwiseAbs().maxCoeff())) {
    sigma_m = std::numeric_limits<double>::infinity();
    return FeasibilityStatus::kUnbounded;
  }
  sigma_m = 1.0 / std::sqrt(q);  // eq. (8)
  return FeasibilityStatus::kOk;
}

FeasibilityStatus check_stiffness(const TaskMatrix& Kc) {
  if (Kc.rows() != Kc.cols() || Kc.rows() == 0) return FeasibilityStatus::kSizeMismatch;
  if (!detail::all_finite(Kc)) return FeasibilityStatus::kNonFinite;
  const double scale = Kc.cwiseAbs().maxCoeff();
  if (!((Kc - Kc.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * scale)) {
    return FeasibilityStatus::kNotPositiveDefinite;
  }
  Eigen::LLT<TaskMatrix> llt(Kc);
  if (llt.info() != Eigen::Success) return FeasibilityStatus::kNotPositiveDefinite;
  const TaskVector d = llt.matrixLLT().diagonal();
  if (!(d.minCoeff() > 1e-9 * d.maxCoeff())) return FeasibilityStatus::kNotPositiveDefinite;
  return FeasibilityStatus::kOk;
}

}  // namespace stiffrt::core
