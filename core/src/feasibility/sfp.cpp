#include "stiffrt/core/feasibility/sfp.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "model/all_finite.hpp"

namespace stiffrt::core {

FeasibilityStatus sfp_extent(const TaskJacobian& J, const TaskMatrix& Kc, const JointVector& w_tau,
                             const TaskVector& direction, double& extent_m, int& limiting_joint) {
  extent_m = 0.0;
  limiting_joint = -1;
  const int m = static_cast<int>(J.rows());
  if (Kc.rows() != m || Kc.cols() != m || direction.size() != m || w_tau.size() != J.cols() || m == 0) {
    return FeasibilityStatus::kSizeMismatch;
  }
  if (!detail::all_finite(J) || !detail::all_finite(Kc) || !detail::all_finite(w_tau) || !detail::all_finite(direction)) {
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

namespace {

// The margin from the torque rate along the unit direction d (shared by both
// entry points once their inputs are checked). Plain loops: at n ≤ 8, m ≤ 6
// Eigen's dynamic-size matrix-vector kernels cost more in set-up than in
// arithmetic, and this runs every control tick and every SFR step.
FeasibilityStatus margin_from_rate(const TaskJacobian& J, const TaskMatrix& Kc, const JointVector& torque_limits_Nm,
                                   const JointVector& tau_now_Nm, const TaskVector& d, const JointMatrix* dJtf_dq,
                                   const JointVector* dq_ds, SfrMargin& out) {
  const int m = static_cast<int>(J.rows());
  const int n = static_cast<int>(J.cols());
  TaskVector f;
  f.noalias() = Kc.lazyProduct(d);
  double f_sq = 0.0;
  for (int r = 0; r < m; ++r) f_sq += f[r] * f[r];
  // rate = Jᵀ Kc d (eq. (3) first term) + ∂(Jᵀ f)/∂q δq (second term).
  std::array<double, kMaxDof> rate{};
  double J_abs_max = 0.0;
  for (int i = 0; i < n; ++i) {
    double a = 0.0;
    for (int r = 0; r < m; ++r) {
      a += J(r, i) * f[r];
      J_abs_max = std::max(J_abs_max, std::abs(J(r, i)));
    }
    rate[i] = a;
  }
  if (dJtf_dq != nullptr && dq_ds != nullptr) {
    for (int k = 0; k < n; ++k) {
      const double dqk = (*dq_ds)[k];
      for (int i = 0; i < n; ++i) rate[i] += (*dJtf_dq)(i, k) * dqk;
    }
  }
  double rate_abs_max = 0.0;
  for (int i = 0; i < n; ++i) rate_abs_max = std::max(rate_abs_max, std::abs(rate[i]));
  // Rates at rounding level (direction in the kernel of Jᵀ Kc) approach no limit.
  const double rate_floor = 1e-12 * rate_abs_max + 1e-12 * std::sqrt(f_sq) * J_abs_max;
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

// The checks both entry points share, in their order: sizes, finiteness, a
// usable direction (normalised into d).
bool margin_sizes_ok(const TaskJacobian& J, const TaskMatrix& Kc, const JointVector& torque_limits_Nm,
                     const JointVector& tau_now_Nm, const TaskVector& direction) {
  const int m = static_cast<int>(J.rows());
  const int n = static_cast<int>(J.cols());
  return Kc.rows() == m && Kc.cols() == m && direction.size() == m && torque_limits_Nm.size() == n &&
         tau_now_Nm.size() == n && m != 0;
}

bool margin_inputs_finite(const TaskJacobian& J, const TaskMatrix& Kc, const JointVector& torque_limits_Nm,
                          const JointVector& tau_now_Nm, const TaskVector& direction) {
  return detail::all_finite(J) && detail::all_finite(Kc) && detail::all_finite(torque_limits_Nm) && detail::all_finite(tau_now_Nm) &&
         detail::all_finite(direction);
}

bool unit_direction(const TaskVector& direction, TaskVector& d) {
  const double norm = direction.norm();
  if (!(norm > 1e-12)) return false;
  d = direction / norm;
  return true;
}

}  // namespace

FeasibilityStatus predicted_sfr_margin(const TaskJacobian& J, const TaskMatrix& Kc,
                                       const JointVector& torque_limits_Nm, const JointVector& tau_now_Nm,
                                       const TaskVector& direction, const JointMatrix* dJtf_dq,
                                       const JointTaskMatrix* dq_dx, SfrMargin& out) {
  out = SfrMargin{};
  const int m = static_cast<int>(J.rows());
  const int n = static_cast<int>(J.cols());
  const bool load = dJtf_dq != nullptr && dq_dx != nullptr;
  if (!margin_sizes_ok(J, Kc, torque_limits_Nm, tau_now_Nm, direction) ||
      (load && (dJtf_dq->rows() != n || dJtf_dq->cols() != n || dq_dx->rows() != n || dq_dx->cols() != m))) {
    return FeasibilityStatus::kSizeMismatch;
  }
  if (!margin_inputs_finite(J, Kc, torque_limits_Nm, tau_now_Nm, direction) ||
      (load && (!detail::all_finite(*dJtf_dq) || !detail::all_finite(*dq_dx)))) {
    return FeasibilityStatus::kNonFinite;
  }
  TaskVector d;
  if (!unit_direction(direction, d)) return FeasibilityStatus::kZeroDirection;
  if (!load) return margin_from_rate(J, Kc, torque_limits_Nm, tau_now_Nm, d, nullptr, nullptr, out);
  JointVector dq;
  dq.noalias() = dq_dx->lazyProduct(d);
  return margin_from_rate(J, Kc, torque_limits_Nm, tau_now_Nm, d, dJtf_dq, &dq, out);
}

FeasibilityStatus predicted_sfr_margin_for_motion(const TaskJacobian& J, const TaskMatrix& Kc,
                                                  const JointVector& torque_limits_Nm, const JointVector& tau_now_Nm,
                                                  const TaskVector& direction, const JointMatrix* dJtf_dq,
                                                  const JointVector* dq_ds, SfrMargin& out) {
  out = SfrMargin{};
  const int n = static_cast<int>(J.cols());
  const bool load = dJtf_dq != nullptr && dq_ds != nullptr;
  if (!margin_sizes_ok(J, Kc, torque_limits_Nm, tau_now_Nm, direction) ||
      (load && (dJtf_dq->rows() != n || dJtf_dq->cols() != n || dq_ds->size() != n))) {
    return FeasibilityStatus::kSizeMismatch;
  }
  if (!margin_inputs_finite(J, Kc, torque_limits_Nm, tau_now_Nm, direction) ||
      (load && (!detail::all_finite(*dJtf_dq) || !detail::all_finite(*dq_ds)))) {
    return FeasibilityStatus::kNonFinite;
  }
  TaskVector d;
  if (!unit_direction(direction, d)) return FeasibilityStatus::kZeroDirection;
  return margin_from_rate(J, Kc, torque_limits_Nm, tau_now_Nm, d, load ? dJtf_dq : nullptr, load ? dq_ds : nullptr,
                          out);
}

}  // namespace stiffrt::core
