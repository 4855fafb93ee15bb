// The discrete-time stability check of loop_stability.hpp: the sampled
// closed loop built in tick units, its eigenvalues, and the bisection for s*.
#include "stiffrt/core/control/loop_stability.hpp"

#include <algorithm>
#include <cmath>

#include "stiffrt/core/model/dynamics.hpp"
#include "stiffrt/core/model/kinematics.hpp"

namespace stiffrt::core {

namespace {

// The state's size: [q, w] (+ σ with a drive lag) and delay_ticks copies of [q, w].
int step_size(int n, const LoopTiming& t) {
  const int plant = t.drive_lag_s > 0.0 ? 3 * n : 2 * n;
  return plant + 2 * n * std::clamp(t.delay_ticks, 0, kMaxLoopDelayTicks);
}

constexpr int kBisectionSteps = 25;  // over 8 decades: s* to 1e-6 relative

}  // namespace

bool loop_timing_valid(const LoopTiming& t) noexcept {
  return std::isfinite(t.period_s) && t.period_s > 0.0 && t.delay_ticks >= 0 && t.delay_ticks <= kMaxLoopDelayTicks &&
         std::isfinite(t.drive_lag_s) && t.drive_lag_s >= 0.0 && t.drive_lag_s <= kMaxDriveLagTicks * t.period_s;
}

StiffnessStability::StiffnessStability(const RobotModel& model, const ControllerConfig& config,
                                       const LoopTiming& timing, const JointVector& armature_kgm2)
    : model_(model),
      fixed_damping_(config.damping),
      damping_ratio_(config.damping_ratio),
      timing_(timing),
      armature_kgm2_(armature_kgm2.size() == model.dof() ? armature_kgm2 : JointVector::Zero(model.dof())),
      ws_(model_),
      step_(Eigen::MatrixXd::Zero(step_size(model.dof(), timing), step_size(model.dof(), timing))),
      // Sized here, so that compute() stays off the heap; constructed, not
      // assigned (a copy would read the solver's still unset status).
      eigen_(step_size(model.dof(), timing)) {
  const int n = model_.dof(), m = model_.task_dim();
  gains_.M = JointMatrix::Zero(n, n);
  gains_.K_q = JointMatrix::Zero(n, n);
  gains_.D_q = JointMatrix::Zero(n, n);
  e_ = TaskVector::Zero(m);
  f_ = TaskVector::Zero(m);
  Kc_scaled_ = TaskMatrix::Zero(m, m);
  D_ = TaskMatrix::Zero(m, m);
  A_ = TaskMatrix::Zero(m, m);
  MinvJt_ = JointTaskMatrix::Zero(n, m);
  K_ticks_ = JointMatrix::Zero(n, n);
  D_ticks_ = JointMatrix::Zero(n, n);
}

void StiffnessStability::law_gains(const JointVector& q, const EquilibriumPose* x0, const TaskMatrix& Kc,
                                   double scale) noexcept {
  const int m = model_.task_dim();
  gains_.status = FeasibilityStatus::kOk;
  Kc_scaled_ = scale * Kc;
  // As Controller::linearise and step do it: kinematics, e, f = Kc e, the
  // load term of eq. (3), then M(q).
  forward_kinematics(model_, q, ws_);
  task_jacobian(model_, ws_);
  if (x0 != nullptr) {
    Controller::task_error(model_.task, *x0, ws_, e_);
  } else {
    e_.setZero(m);
  }
  f_.noalias() = Kc_scaled_ * e_;
  jacobian_transpose_force_derivative(model_, f_, ws_);
  mass_matrix_and_gravity(model_, ws_);
  gains_.K_q.noalias() = ws_.J.transpose() * Kc_scaled_ * ws_.J;
  gains_.K_q -= ws_.dJtf_dq;
  if (fixed_damping_.size() != 0) {
    D_ = fixed_damping_;
  } else {
    // Controller::compute_damping, on the controller's model (no armature):
    // D_ii = 2ζ √(Kc_ii Λ_ii), Λ = (J M⁻¹ Jᵀ)⁻¹.
    llt_controller_.compute(ws_.M);
    if (llt_controller_.info() != Eigen::Success) {
      gains_.status = FeasibilityStatus::kSingular;
      return;
    }
    MinvJt_ = llt_controller_.solve(ws_.J.transpose());
    A_.noalias() = ws_.J * MinvJt_;
    ldlt_task_.compute(A_);
    const double pivot_max = ldlt_task_.vectorD().cwiseAbs().maxCoeff();
    if (ldlt_task_.info() != Eigen::Success || !(ldlt_task_.vectorD().minCoeff() > 1e-12 * pivot_max)) {
      gains_.status = FeasibilityStatus::kSingular;
      return;
    }
    D_.setZero();
    for (int i = 0; i < m; ++i) {
      // Λ_ii = e_iᵀ A⁻¹ e_i, without forming A⁻¹.
      e_.setZero();
      e_[i] = 1.0;
      const double lambda_ii = e_.dot(ldlt_task_.solve(e_));
      D_(i, i) = 2.0 * damping_ratio_ * std::sqrt(std::max(0.0, Kc_scaled_(i, i) * lambda_ii));
    }
  }
  gains_.D_q.noalias() = ws_.J.transpose() * D_ * ws_.J;
  gains_.M = ws_.M;
  gains_.M.diagonal() += armature_kgm2_;
}

void StiffnessStability::build_step() noexcept {
  const int n = model_.dof();
  const double T = timing_.period_s;
  // K̃ = T² M⁻¹ K_q, D̃ = T M⁻¹ D_q on the plant's inertia.
  K_ticks_ = llt_plant_.solve(gains_.K_q) * (T * T);
  D_ticks_ = llt_plant_.solve(gains_.D_q) * T;
  const bool lag = timing_.drive_lag_s > 0.0;
  const double r = timing_.drive_lag_s / T;
  const double e = lag ? std::exp(-1.0 / r) : 0.0;
  const double g1 = lag ? r * (1.0 - e) : 0.0;
  const double g2 = lag ? r * (1.0 - g1) : 0.0;
  const int d = timing_.delay_ticks;
  const int plant = lag ? 3 * n : 2 * n;
  // u = −G y, y = [q, w] of d ticks ago: the current state (d = 0) or the
  // oldest copy. Coefficients of u in σ', w', q': (1 − e), (1 − g₁), (½ − g₂).
  const int y_at = d == 0 ? 0 : plant + 2 * n * (d - 1);
  auto& A = step_;
  A.setZero();
  A.block(0, 0, n, n).setIdentity();                          // q' = q + w + ...
  A.block(0, n, n, n).setIdentity();
  A.block(n, n, n, n).setIdentity();                          // w' = w + ...
  const double cu_q = 0.5 - g2, cu_w = 1.0 - g1, cu_s = 1.0 - e;
  A.block(0, y_at, n, n) -= cu_q * K_ticks_;
  A.block(0, y_at + n, n, n) -= cu_q * D_ticks_;
  A.block(n, y_at, n, n) -= cu_w * K_ticks_;
  A.block(n, y_at + n, n, n) -= cu_w * D_ticks_;
  if (lag) {
    A.block(0, 2 * n, n, n).diagonal().setConstant(g2);       // ... + g₂ σ
    A.block(n, 2 * n, n, n).diagonal().setConstant(g1);       // ... + g₁ σ
    A.block(2 * n, 2 * n, n, n).diagonal().setConstant(e);    // σ' = e σ + (1 − e) u
    A.block(2 * n, y_at, n, n) -= cu_s * K_ticks_;
    A.block(2 * n, y_at + n, n, n) -= cu_s * D_ticks_;
  }
  // The delay line: copy 1 is [q, w] now, copy j + 1 is copy j.
  for (int j = 0; j < d; ++j) {
    const int to = plant + 2 * n * j;
    const int from = j == 0 ? 0 : plant + 2 * n * (j - 1);
    A.block(to, from, 2 * n, 2 * n).setIdentity();
  }
}

double StiffnessStability::fast_spectral_radius() noexcept {
  eigen_.compute(step_, /*computeEigenvectors=*/false);
  if (eigen_.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
  double rho = 0.0;
  const auto& z = eigen_.eigenvalues();
  for (Eigen::Index i = 0; i < z.size(); ++i) {
    if (std::abs(z[i] - 1.0) > kSlowModeRadius) rho = std::max(rho, std::abs(z[i]));
  }
  return rho;
}

const LoopStability& StiffnessStability::evaluate(const JointVector& q, const EquilibriumPose* x0,
                                                  const TaskMatrix& Kc, double scale) noexcept {
  result_ = LoopStability{};
  if (q.size() != model_.dof() || Kc.rows() != model_.task_dim() || Kc.cols() != model_.task_dim() ||
      !q.allFinite() || !Kc.allFinite() || !std::isfinite(scale) || !(scale > 0.0) ||
      !loop_timing_valid(timing_) || !armature_kgm2_.allFinite()) {
    result_.status = FeasibilityStatus::kNonFinite;
    return result_;
  }
  law_gains(q, x0, Kc, scale);
  if (gains_.status == FeasibilityStatus::kOk && !(gains_.K_q.allFinite() && gains_.D_q.allFinite())) {
    gains_.status = FeasibilityStatus::kNonFinite;
  }
  if (gains_.status == FeasibilityStatus::kOk) {
    llt_plant_.compute(gains_.M);
    if (llt_plant_.info() != Eigen::Success) gains_.status = FeasibilityStatus::kSingular;
  }
  if (gains_.status != FeasibilityStatus::kOk) {
    result_.status = gains_.status;
    return result_;
  }
  build_step();
  result_.spectral_radius = fast_spectral_radius();
  return result_;
}

bool StiffnessStability::holds(const JointVector& q, const EquilibriumPose* x0, const TaskMatrix& Kc,
                               double margin) noexcept {
  if (!evaluate(q, x0, Kc).stable()) return false;
  return !(margin > 1.0) || evaluate(q, x0, Kc, margin).stable();
}

double StiffnessStability::critical_scale(const JointVector& q, const EquilibriumPose* x0,
                                          const TaskMatrix& Kc) noexcept {
  if (!evaluate(q, x0, Kc, kMinCheckedScale).stable()) return 0.0;
  if (evaluate(q, x0, Kc, kMaxCheckedScale).stable()) return std::numeric_limits<double>::infinity();
  double lo = std::log(kMinCheckedScale), hi = std::log(kMaxCheckedScale);
  for (int i = 0; i < kBisectionSteps; ++i) {
    const double mid = 0.5 * (lo + hi);
    (evaluate(q, x0, Kc, std::exp(mid)).stable() ? lo : hi) = mid;
  }
  return std::exp(lo);
}

}  // namespace stiffrt::core
