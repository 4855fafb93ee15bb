#include "stiffrt/core/sfe.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

namespace stiffrt::core {

SfeWorkspace::SfeWorkspace(int n, int m) : KJW(TaskJacobian::Zero(m, n)), A(TaskMatrix::Zero(m, m)), eig(m) {}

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
  if (!J.allFinite() || !Kc.allFinite() || !w_tau.allFinite()) {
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

FeasibilityStatus sfe_axes(const TaskJacobian& J, const TaskMatrix& Kc, const JointVector& w_tau,
                           SfeWorkspace& ws, SfeAxes& out) {
  const int m = static_cast<int>(J.rows());
  if (!sizes_ok(J, Kc, w_tau)) return FeasibilityStatus::kSizeMismatch;
  if (!J.allFinite() || !Kc.allFinite() || !w_tau.allFinite()) return FeasibilityStatus::kNonFinite;
  ws.KJW.noalias() = Kc * J;
  ws.KJW = ws.KJW * w_tau.asDiagonal();
  ws.A.resize(m, m);
  ws.A.noalias() = ws.KJW * ws.KJW.transpose();  // eq. (5)
  ws.eig.compute(ws.A);
  if (ws.eig.info() != Eigen::Success) return FeasibilityStatus::kNonFinite;
  out.eigenvalues = ws.eig.eigenvalues();
  out.axes = ws.eig.eigenvectors();
  out.semi_axes_m.resize(m);
  // Eigenvalues come ascending, so the semi-axes come major first.
  const double lambda_max = out.eigenvalues[m - 1];
  const double tol = 1e-14 * lambda_max;
  for (int i = 0; i < m; ++i) {
    const double lambda = out.eigenvalues[i];
    out.semi_axes_m[i] = lambda > tol && lambda > 0.0 ? 1.0 / std::sqrt(lambda)
                                                     : std::numeric_limits<double>::infinity();
  }
  return FeasibilityStatus::kOk;
}

FeasibilityStatus sfe_sigma(const TaskMatrix& A, const TaskVector& direction, double& sigma_m) {
  sigma_m = 0.0;
  if (A.rows() != direction.size() || A.cols() != direction.size() || direction.size() == 0) {
    return FeasibilityStatus::kSizeMismatch;
  }
  if (!direction.allFinite() || !A.allFinite()) return FeasibilityStatus::kNonFinite;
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
  if (!Kc.allFinite()) return FeasibilityStatus::kNonFinite;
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
