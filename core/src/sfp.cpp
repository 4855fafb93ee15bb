#include "stiffrt/core/sfp.hpp"

#include <cmath>
#include <limits>

namespace stiffrt::core {

FeasibilityStatus sfp_extent(const TaskJacobian& J, const TaskMatrix& Kc, const JointVector& w_tau,
                             const TaskVector& direction, double& extent_m, int& limiting_joint) {
  extent_m = 0.0;
  limiting_joint = -1;
  const int m = static_cast<int>(J.rows());
  if (Kc.rows() != m || Kc.cols() != m || direction.size() != m || w_tau.size() != J.cols() || m == 0) {
    return FeasibilityStatus::kSizeMismatch;
  }
  if (!J.allFinite() || !Kc.allFinite() || !w_tau.allFinite() || !direction.allFinite()) {
    return FeasibilityStatus::kNonFinite;
  }
  const double norm = direction.norm();
  if (!(norm > 1e-12)) return FeasibilityStatus::kZeroDirection;
  TaskVector f;
  f.noalias() = Kc * direction;
  f /= norm;
  JointVector y;
  y.noalias() = J.transpose() * f;
  y = y.cwiseProduct(w_tau).cwiseAbs();  // |Wτ Jᵀ Kc d|
  Eigen::Index i_max = 0;
  const double y_max = y.maxCoeff(&i_max);
  // Relative to the size the terms could have: below it, the direction is in
  // the kernel of Jᵀ Kc up to rounding.
  const double scale = f.norm() * J.cwiseAbs().maxCoeff() * w_tau.cwiseAbs().maxCoeff();
  if (!(y_max > 1e-12 * scale)) {
    extent_m = std::numeric_limits<double>::infinity();
    return FeasibilityStatus::kUnbounded;
  }
  extent_m = 1.0 / y_max;
  limiting_joint = static_cast<int>(i_max);
  return FeasibilityStatus::kOk;
}

FeasibilityStatus predicted_sfr_margin(const TaskJacobian& J, const TaskMatrix& Kc,
                                       const JointVector& torque_limits_Nm, const JointVector& tau_now_Nm,
                                       const TaskVector& direction, const JointMatrix* dJtf_dq,
                                       const JointTaskMatrix* dq_dx, SfrMargin& out) {
  out = SfrMargin{};
  const int m = static_cast<int>(J.rows());
  const int n = static_cast<int>(J.cols());
  if (Kc.rows() != m || Kc.cols() != m || direction.size() != m || torque_limits_Nm.size() != n ||
      tau_now_Nm.size() != n || m == 0) {
    return FeasibilityStatus::kSizeMismatch;
  }
  const bool load = dJtf_dq != nullptr && dq_dx != nullptr;
  if (load && (dJtf_dq->rows() != n || dJtf_dq->cols() != n || dq_dx->rows() != n || dq_dx->cols() != m)) {
    return FeasibilityStatus::kSizeMismatch;
  }
  if (!J.allFinite() || !Kc.allFinite() || !torque_limits_Nm.allFinite() || !tau_now_Nm.allFinite() ||
      !direction.allFinite() || (load && (!dJtf_dq->allFinite() || !dq_dx->allFinite()))) {
    return FeasibilityStatus::kNonFinite;
  }
  const double norm = direction.norm();
  if (!(norm > 1e-12)) return FeasibilityStatus::kZeroDirection;
  TaskVector d = direction / norm;
  TaskVector f;
  f.noalias() = Kc * d;
  JointVector rate;
  rate.noalias() = J.transpose() * f;  // Jᵀ Kc d, eq. (3) first term
  if (load) {
    JointVector dq;
    dq.noalias() = (*dq_dx) * d;
    rate.noalias() += (*dJtf_dq) * dq;  // ∂(Jᵀ f)/∂q δq, eq. (3) second term
  }
  // Rates at rounding level (direction in the kernel of Jᵀ Kc) approach no limit.
  const double rate_floor = 1e-12 * rate.cwiseAbs().maxCoeff() + 1e-12 * f.norm() * J.cwiseAbs().maxCoeff();
  double best = std::numeric_limits<double>::infinity();
  int best_joint = -1;
  for (int i = 0; i < n; ++i) {
    const double lim = torque_limits_Nm[i];
    if (!(lim > 0.0)) return FeasibilityStatus::kNonFinite;
    double s = std::numeric_limits<double>::infinity();
    if (std::abs(tau_now_Nm[i]) >= lim) {
      s = 0.0;
    } else if (rate[i] > rate_floor) {
      s = (lim - tau_now_Nm[i]) / rate[i];
    } else if (rate[i] < -rate_floor) {
      s = (-lim - tau_now_Nm[i]) / rate[i];
    }
    if (s < best) {
      best = s;
      best_joint = i;
    }
  }
  out.margin_m = best;
  out.joint = best_joint;
  return best_joint < 0 ? FeasibilityStatus::kUnbounded : FeasibilityStatus::kOk;
}

}  // namespace stiffrt::core
