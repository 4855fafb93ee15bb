// The discrete-time stability check of loop_stability.hpp.
#include "stiffrt/core/control/loop_stability.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>

#include "stiffrt/core/model/dynamics.hpp"
#include "stiffrt/core/model/kinematics.hpp"

namespace stiffrt::core {

namespace {

constexpr int kMaxModalStates = 3 + kMaxLoopDelayTicks;
// |ω²| below this share of the largest: the self-motion of a redundant arm.
constexpr double kSelfMotionFraction = 1e-3;
using ModalMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxModalStates, kMaxModalStates>;
using Coefficients = std::array<double, kMaxModalStates + 1>;

// The one-tick step of the modal loop (header), in tick units.
void modal_matrix(double alpha, double beta, const LoopTiming& t, ModalMatrix& A) noexcept {
  const int d = t.delay_ticks;
  const int n = 3 + d;
  const double r = t.drive_lag_s / t.period_s;
  // r = 0: the torque follows the command at once (the τ state is then inert).
  const double e = r > 0.0 ? std::exp(-1.0 / r) : 0.0;
  const double g1 = r > 0.0 ? -std::expm1(-1.0 / r) * r : 0.0;
  const double g2 = r > 0.0 ? (1.0 - g1) * r : 0.0;
  const double h1 = 1.0 - g1, h2 = 0.5 - g2, h3 = 1.0 - e;
  A.setZero(n, n);
  A(0, 0) = 1.0;
  A(0, 1) = 1.0;
  A(0, 2) = g2;
  A(1, 1) = 1.0;
  A(1, 2) = g1;
  A(2, 2) = e;
  if (d == 0) {  // u = −(α x + β v) of this very tick
    A(0, 0) -= h2 * alpha;
    A(0, 1) -= h2 * beta;
    A(1, 0) -= h1 * alpha;
    A(1, 1) -= h1 * beta;
    A(2, 0) -= h3 * alpha;
    A(2, 1) -= h3 * beta;
    return;
  }
  const int y_last = 3 + d - 1;  // u = −y_d
  A(0, y_last) = -h2;
  A(1, y_last) = -h1;
  A(2, y_last) = -h3;
  A(3, 0) = alpha;
  A(3, 1) = beta;
  for (int j = 1; j < d; ++j) A(3 + j, 3 + j - 1) = 1.0;
}

// Characteristic polynomial z^n + c[1] z^(n-1) + ... + c[n] (Faddeev–LeVerrier;
// exact in exact arithmetic, and well conditioned for these small matrices
// with entries of order one).
void characteristic_polynomial(const ModalMatrix& A, Coefficients& c) noexcept {
  const auto n = static_cast<int>(A.rows());
  ModalMatrix Mk = ModalMatrix::Zero(n, n);
  ModalMatrix AM(n, n);
  c.fill(0.0);
  c[0] = 1.0;
  for (int k = 1; k <= n; ++k) {
    Mk.diagonal().array() += c[static_cast<std::size_t>(k - 1)];
    AM.noalias() = A * Mk;
    c[static_cast<std::size_t>(k)] = -AM.trace() / k;
    Mk = AM;
  }
}

// Schur–Cohn–Jury: every root of a[0] z^n + ... + a[n] strictly inside the
// unit circle. Each step needs |a[n]| < |a[0]| and recurses on
// (a[0] p(z) − a[n] z^n p(1/z)) / z, one degree less.
bool schur_stable(Coefficients a, int n) noexcept {
  for (int k = n; k > 0; --k) {
    const auto last = static_cast<std::size_t>(k);
    if (!(std::abs(a[last]) < std::abs(a[0]))) return false;
    Coefficients b{};
    for (std::size_t i = 0; i < last; ++i) b[i] = a[0] * a[i] - a[last] * a[last - i];
    const double lead = b[0];
    for (std::size_t i = 0; i < last; ++i) a[i] = b[i] / lead;  // keep the numbers near one
  }
  return true;
}

// The largest s in [kMinCheckedScale, kMaxCheckedScale] up to which the mode
// (α s, β s^p) stays stable, by bisection in log s: the stable scales of a
// damped mode are one interval from 0 (tests/core scans it).
double critical_scale(double alpha, double beta, double p, const LoopTiming& t) noexcept {
  const auto stable_at = [&](double s) { return modal_loop_stable(alpha * s, beta * std::pow(s, p), t); };
  if (stable_at(kMaxCheckedScale)) return std::numeric_limits<double>::infinity();
  if (!stable_at(kMinCheckedScale)) return 0.0;
  double lo = std::log(kMinCheckedScale), hi = std::log(kMaxCheckedScale);
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (stable_at(std::exp(mid)) ? lo : hi) = mid;
  }
  return std::exp(lo);
}

bool timing_ok(const LoopTiming& t) noexcept {
  return std::isfinite(t.period_s) && t.period_s > 0.0 && t.delay_ticks >= 0 && t.delay_ticks <= kMaxLoopDelayTicks &&
         std::isfinite(t.drive_lag_s) && t.drive_lag_s >= 0.0 && t.drive_lag_s <= kMaxDriveLagTicks * t.period_s;
}

}  // namespace

bool modal_loop_stable(double alpha, double beta, const LoopTiming& timing) noexcept {
  if (!timing_ok(timing) || !std::isfinite(alpha) || !std::isfinite(beta)) return false;
  ModalMatrix A;
  modal_matrix(alpha, beta, timing, A);
  Coefficients c;
  characteristic_polynomial(A, c);
  return schur_stable(c, static_cast<int>(A.rows()));
}

LoopStability modal_stability(const JointMatrix& M, const JointMatrix& K_q, const JointMatrix& D_q,
                              const LoopTiming& timing, bool damping_scales_with_root) noexcept {
  LoopStability out;
  if (!timing_ok(timing) || !M.allFinite() || !K_q.allFinite() || !D_q.allFinite()) {
    out.status = FeasibilityStatus::kNonFinite;
    out.critical_scale = 0.0;
    return out;
  }
  const Eigen::GeneralizedSelfAdjointEigenSolver<JointMatrix> modes(K_q, M, Eigen::ComputeEigenvectors | Eigen::Ax_lBx);
  if (modes.info() != Eigen::Success) {
    out.status = FeasibilityStatus::kSingular;
    out.critical_scale = 0.0;
    return out;
  }
  const auto& w2 = modes.eigenvalues();  // ascending
  const double w2_max = w2.maxCoeff();
  const double T = timing.period_s;
  for (Eigen::Index i = 0; i < w2.size(); ++i) {
    // The redundancy (self-motion) has no spring: the load term alone moves
    // its ω² a little either way, and the nullspace terms, not Kc, hold it.
    if (std::abs(w2[i]) <= kSelfMotionFraction * w2_max) continue;
    if (w2[i] < 0.0) {  // the load term outweighs the spring along this mode
      out.status = FeasibilityStatus::kNotPositiveDefinite;
      out.critical_scale = 0.0;
      out.mode = static_cast<int>(i);
      return out;
    }
    // Eigen returns unit eigenvectors here, not M-normalised ones.
    const auto phi = modes.eigenvectors().col(i);
    const double c = phi.dot(D_q * phi) / phi.dot(M * phi);
    const double omega = std::sqrt(w2[i]);
    const double s = critical_scale(w2[i] * T * T, std::max(0.0, c) * T, damping_scales_with_root ? 0.5 : 0.0, timing);
    if (s < out.critical_scale || out.mode < 0) {
      out.critical_scale = std::min(out.critical_scale, s);
      out.mode = static_cast<int>(i);
      out.omega_rad_s = omega;
      out.damping_ratio = c / (2.0 * omega);
    }
  }
  return out;
}

StiffnessStability::StiffnessStability(const RobotModel& model, const ControllerConfig& config,
                                       const LoopTiming& timing)
    : model_(model),
      fixed_damping_(config.damping),
      damping_ratio_(config.damping_ratio),
      timing_(timing),
      ws_(model_) {
  const int n = model_.dof(), m = model_.task_dim();
  gains_.M = JointMatrix::Zero(n, n);
  gains_.K_q = JointMatrix::Zero(n, n);
  gains_.D_q = JointMatrix::Zero(n, n);
  e_ = TaskVector::Zero(m);
  f_ = TaskVector::Zero(m);
  D_ = TaskMatrix::Zero(m, m);
  A_ = TaskMatrix::Zero(m, m);
  MinvJt_ = JointTaskMatrix::Zero(n, m);
}

void StiffnessStability::law_gains(const JointVector& q, const EquilibriumPose* x0, const TaskMatrix& Kc) noexcept {
  const int m = model_.task_dim();
  gains_.status = FeasibilityStatus::kOk;
  // As Controller::linearise and step do it: kinematics, e, f = Kc e, the
  // load term of eq. (3), then M(q).
  forward_kinematics(model_, q, ws_);
  task_jacobian(model_, ws_);
  if (x0 != nullptr) {
    Controller::task_error(model_.task, *x0, ws_, e_);
  } else {
    e_.setZero(m);
  }
  f_.noalias() = Kc * e_;
  jacobian_transpose_force_derivative(model_, f_, ws_);
  mass_matrix_and_gravity(model_, ws_);
  gains_.M = ws_.M;
  gains_.K_q.noalias() = ws_.J.transpose() * Kc * ws_.J;
  gains_.K_q -= 0.5 * (ws_.dJtf_dq + ws_.dJtf_dq.transpose());
  if (fixed_damping_.size() != 0) {
    D_ = fixed_damping_;
  } else {
    // Controller::compute_damping: D_ii = 2ζ √(Kc_ii Λ_ii), Λ = (J M⁻¹ Jᵀ)⁻¹.
    const Eigen::LLT<JointMatrix> llt_M(gains_.M);
    if (llt_M.info() != Eigen::Success) {
      gains_.status = FeasibilityStatus::kSingular;
      return;
    }
    MinvJt_ = llt_M.solve(ws_.J.transpose());
    A_.noalias() = ws_.J * MinvJt_;
    const Eigen::LDLT<TaskMatrix> ldlt(A_);
    const double pivot_max = ldlt.vectorD().cwiseAbs().maxCoeff();
    if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 1e-12 * pivot_max)) {
      gains_.status = FeasibilityStatus::kSingular;
      return;
    }
    D_.setZero();
    for (int i = 0; i < m; ++i) {
      // Λ_ii = e_iᵀ A⁻¹ e_i, without forming A⁻¹.
      e_.setZero();
      e_[i] = 1.0;
      const double lambda_ii = e_.dot(ldlt.solve(e_));
      D_(i, i) = 2.0 * damping_ratio_ * std::sqrt(std::max(0.0, Kc(i, i) * lambda_ii));
    }
  }
  gains_.D_q.noalias() = ws_.J.transpose() * D_ * ws_.J;
}

const LoopStability& StiffnessStability::evaluate(const JointVector& q, const EquilibriumPose& x0,
                                                  const TaskMatrix& Kc) noexcept {
  return run(q, &x0, Kc);
}

const LoopStability& StiffnessStability::evaluate_at_rest(const JointVector& q, const TaskMatrix& Kc) noexcept {
  return run(q, nullptr, Kc);
}

const LoopStability& StiffnessStability::run(const JointVector& q, const EquilibriumPose* x0,
                                             const TaskMatrix& Kc) noexcept {
  result_ = LoopStability{};
  if (q.size() != model_.dof() || Kc.rows() != model_.task_dim() || Kc.cols() != model_.task_dim() ||
      !q.allFinite() || !Kc.allFinite()) {
    result_.status = FeasibilityStatus::kNonFinite;
    result_.critical_scale = 0.0;
    return result_;
  }
  law_gains(q, x0, Kc);
  if (gains_.status != FeasibilityStatus::kOk) {
    result_.status = gains_.status;
    result_.critical_scale = 0.0;
    return result_;
  }
  result_ = modal_stability(gains_.M, gains_.K_q, gains_.D_q, timing_, fixed_damping_.size() == 0);
  return result_;
}

}  // namespace stiffrt::core
