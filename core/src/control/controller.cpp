#include "stiffrt/core/control/controller.hpp"

#include <cmath>
#include <numbers>
#include <limits>

#include "stiffrt/core/model/dynamics.hpp"
#include "stiffrt/core/model/kinematics.hpp"
#include "stiffrt/core/control/orientation_error.hpp"

namespace stiffrt::core {
namespace {

bool pose_finite(const EquilibriumPose& p) { return p.position_m.allFinite() && p.rotation.allFinite(); }

JointVector or_zero(const JointVector& v, int n) { return v.size() == 0 ? JointVector::Zero(n) : v; }

}  // namespace

const char* to_string(ControllerStatus s) {
  switch (s) {
    case ControllerStatus::kOk:
      return "ok";
    case ControllerStatus::kNullspaceUnavailable:
      return "nullspace unavailable (M not SPD or J M^-1 J^T singular)";
    case ControllerStatus::kNonFiniteInput:
      return "non-finite input";
    case ControllerStatus::kBadTimeStep:
      return "time step not > 0";
    case ControllerStatus::kSizeMismatch:
      return "input size mismatch";
    case ControllerStatus::kInvalidStiffness:
      return "stiffness override not symmetric positive definite";
    case ControllerStatus::kNonFiniteOutput:
      return "non-finite torque computed";
  }
  return "unknown";
}

Controller::Controller(const RobotModel& model, const ControllerConfig& config)
    : model_((model.validate(), model)),
      config_((config.validate(model), config)),
      n_(model.dof()),
      m_(model.task_dim()),
      ws_(model_),
      nws_(n_, m_),
      sfe_ws_(n_, m_),
      torque_loop_(or_zero(config.torque_gain, n_), or_zero(config.torque_rate_gain_s, n_),
                   config.torque_rate_cutoff_Hz),
      estimator_(m_, config.disturbance_threshold, config.disturbance_time_constant_s) {
  config_.nullspace_damping = or_zero(config_.nullspace_damping, n_);
  torque_limits_ = model_.torque_limits();
  w_tau_ = torque_scaling(torque_limits_);
  zero_n_ = JointVector::Zero(n_);

  cost_.count = 0;
  for (auto& d : cost_.directions) d = TaskVector::Zero(m_);
  cost_.weights.fill(0.0);

  kc_applied_ = config_.stiffness;
  kc_from_ = config_.stiffness;
  kc_to_ = config_.stiffness;
  kc_ref_norm_sq_ = config_.stiffness.squaredNorm();

  q_prev_ = JointVector::Zero(n_);
  J_prev_ = TaskJacobian::Zero(m_, n_);
  f_prev_ = TaskVector::Zero(m_);
  dJtf_prev_ = JointMatrix::Zero(n_, n_);
  tau_c_ = JointVector::Zero(n_);

  e_ = TaskVector::Zero(m_);
  f_ = TaskVector::Zero(m_);
  deviation_ = TaskVector::Zero(m_);
  dJtf_now_ = JointMatrix::Zero(n_, n_);
  dJtf_neg_ = JointMatrix::Zero(n_, n_);
  N_ = JointMatrix::Zero(n_, n_);
  D_ = TaskMatrix::Zero(m_, m_);
  Lambda_ = TaskMatrix::Zero(m_, m_);
  // Until the first pose with an invertible J M⁻¹ Jᵀ: 1 kg / 1 kg·m² per axis.
  lambda_diag_ = TaskVector::Ones(m_);
  u_ = TaskVector::Zero(m_);
  grad_term_ = JointVector::Zero(n_);
  grad_V_ = JointVector::Zero(n_);
  tmp_n_ = JointVector::Zero(n_);
  tau_now_paper_ = JointVector::Zero(n_);
  tmp_m_ = TaskVector::Zero(m_);
  margin_dir_ = TaskVector::Zero(m_);
  push_deviation_ = TaskVector::Zero(m_);

  out_.tau_command_Nm = JointVector::Zero(n_);
  out_.tau_desired_Nm = JointVector::Zero(n_);
  out_.tau_stiffness_Nm = JointVector::Zero(n_);
  out_.tau_stiffness_direct_Nm = JointVector::Zero(n_);
  out_.tau_damping_Nm = JointVector::Zero(n_);
  out_.tau_gravity_Nm = JointVector::Zero(n_);
  out_.tau_nullspace_Nm = JointVector::Zero(n_);
  out_.tau_rate_Nm_s = JointVector::Zero(n_);
  out_.error = TaskVector::Zero(m_);
  out_.force = TaskVector::Zero(m_);
  out_.disturbance_direction = TaskVector::Zero(m_);
  out_.sfe.axes = TaskMatrix::Zero(m_, m_);
  out_.sfe.semi_axes_m = TaskVector::Zero(m_);
  out_.sfe.eigenvalues = TaskVector::Zero(m_);

  // Default spring rest pose: the tool at q = 0.
  forward_kinematics(model_, JointVector::Zero(n_), ws_);
  equilibrium_.position_m.setZero();
  equilibrium_.position_m.head(ws_.x.size()) = ws_.x;
  equilibrium_.rotation = ws_.X_W_tool.linear();
}

void Controller::task_error(TaskSpace task, const EquilibriumPose& x0, const Workspace& ws, TaskVector& e) {
  switch (task) {
    case TaskSpace::kPlanarXY:
      e.resize(2);
      e = x0.position_m.head<2>() - ws.x.head(2);
      return;
    case TaskSpace::kPosition3D:
      e.resize(3);
      e = x0.position_m - ws.x.head(3);
      return;
    case TaskSpace::kPose6D:
      e.resize(6);
      e.head<3>() = x0.position_m - ws.x.head(3);
      e.tail<3>() = orientation_error(x0.rotation, ws.X_W_tool.linear());
      return;
  }
}

void Controller::linearise(const JointVector& q, const EquilibriumPose& x0, const TaskMatrix& Kc) {
  forward_kinematics(model_, q, ws_);
  task_jacobian(model_, ws_);
  task_error(model_.task, x0, ws_, e_);
  f_.noalias() = Kc * e_;
  // The load term of eq. (3) for the next tick, taken at this tick's state.
  jacobian_transpose_force_derivative(model_, f_, ws_);
  dJtf_now_ = ws_.dJtf_dq;
}

void Controller::anchor(const JointVector& q) {
  tau_c_.noalias() = ws_.J.transpose() * f_;
  q_prev_ = q;
  J_prev_ = ws_.J;
  f_prev_ = f_;
  dJtf_prev_ = dJtf_now_;
  anchored_ = true;
}

ControllerStatus Controller::reset(const JointVector& q_rad) {
  if (q_rad.size() != n_) return ControllerStatus::kSizeMismatch;
  if (!q_rad.allFinite()) return ControllerStatus::kNonFiniteInput;
  linearise(q_rad, equilibrium_, config_.stiffness);
  anchor(q_rad);
  torque_loop_.reset();
  estimator_.reset();
  return ControllerStatus::kOk;
}

ControllerStatus Controller::capture_equilibrium(const JointVector& q_rad, EquilibriumPose* pose_out) {
  if (q_rad.size() != n_) return ControllerStatus::kSizeMismatch;
  if (!q_rad.allFinite()) return ControllerStatus::kNonFiniteInput;
  forward_kinematics(model_, q_rad, ws_);
  equilibrium_.position_m.setZero();
  equilibrium_.position_m.head(ws_.x.size()) = ws_.x;
  equilibrium_.rotation = ws_.X_W_tool.linear();
  if (pose_out != nullptr) *pose_out = equilibrium_;
  return reset(q_rad);
}

ControllerStatus Controller::fault(ControllerStatus s) {
  // Defined safe output: zero torques everywhere. The state of eq. (3) is
  // stale after a bad tick, so the next good tick re-anchors from its own q.
  out_.status = s;
  out_.tau_command_Nm.setZero();
  out_.tau_desired_Nm.setZero();
  out_.tau_stiffness_Nm.setZero();
  out_.tau_stiffness_direct_Nm.setZero();
  out_.tau_damping_Nm.setZero();
  out_.tau_gravity_Nm.setZero();
  out_.tau_nullspace_Nm.setZero();
  out_.reanchored = false;
  anchored_ = false;
  ++out_.counters.faults;
  if (s == ControllerStatus::kNonFiniteInput) ++out_.counters.non_finite_input;
  if (s == ControllerStatus::kNonFiniteOutput) ++out_.counters.non_finite_output;
  return s;
}

bool Controller::inputs_ok(const ControllerInputs& in, ControllerStatus& s) const {
  if (in.q_rad.size() != n_ || in.qd_rad_s.size() != n_ || in.tau_measured_Nm.size() != n_ ||
      (in.stiffness && (in.stiffness->rows() != m_ || in.stiffness->cols() != m_)) ||
      (in.disturbance_direction && in.disturbance_direction->size() != m_)) {
    s = ControllerStatus::kSizeMismatch;
    return false;
  }
  if (!in.q_rad.allFinite() || !in.qd_rad_s.allFinite() || !in.tau_measured_Nm.allFinite() ||
      !std::isfinite(in.dt_s) || (in.equilibrium && !pose_finite(*in.equilibrium)) ||
      (in.stiffness && !in.stiffness->allFinite()) ||
      (in.disturbance_direction && !in.disturbance_direction->allFinite())) {
    s = ControllerStatus::kNonFiniteInput;
    return false;
  }
  if (!(in.dt_s > 0.0)) {
    s = ControllerStatus::kBadTimeStep;
    return false;
  }
  if (in.stiffness && check_stiffness(*in.stiffness) != FeasibilityStatus::kOk) {
    s = ControllerStatus::kInvalidStiffness;
    return false;
  }
  return true;
}

void Controller::compute_damping(const TaskMatrix& Kc, bool have_lambda, const JointVector& qd) {
  if (config_.damping.size() != 0) {
    D_ = config_.damping;
  } else {
    if (have_lambda) {
      // Λ = (J M⁻¹ Jᵀ)⁻¹, computed by the projector.
      Lambda_ = nws_.Lambda;
      lambda_diag_ = Lambda_.diagonal();
    }
    D_.setZero();
    for (int i = 0; i < m_; ++i) {
      D_(i, i) = 2.0 * config_.damping_ratio * std::sqrt(std::max(0.0, Kc(i, i) * lambda_diag_(i)));
    }
  }
  tmp_m_.noalias() = ws_.J * qd;              // task velocity
  u_.noalias() = D_ * tmp_m_;                  // damping wrench magnitude
  out_.tau_damping_Nm.noalias() = -ws_.J.transpose() * u_;
}

const TaskMatrix& Controller::ramp_stiffness(const TaskMatrix& requested, double dt_s) {
  if (!(config_.stiffness_ramp_s > 0.0)) {
    kc_applied_ = requested;
    kc_from_ = requested;
    kc_to_ = requested;
    return kc_applied_;
  }
  if (requested != kc_to_) {  // a new target: blend from where we are
    kc_from_ = kc_applied_;
    kc_to_ = requested;
    kc_ramp_elapsed_s_ = 0.0;
  }
  if (kc_applied_ != kc_to_) {
    kc_ramp_elapsed_s_ += dt_s;
    const double s = std::min(1.0, kc_ramp_elapsed_s_ / config_.stiffness_ramp_s);
    if (s >= 1.0) {
      kc_applied_ = kc_to_;
    } else {
      kc_applied_ = kc_from_ + s * (kc_to_ - kc_from_);
    }
  }
  return kc_applied_;
}

void Controller::compute_nullspace(const TaskMatrix& Kc, const JointVector& q, const JointVector& qd) {
  // Terms of eq. (9): [disturbance direction], then the fixed ones.
  cost_.count = 0;
  if (out_.has_disturbance_direction && config_.disturbance_weight > 0.0) {
    cost_.directions[0] = out_.disturbance_direction;
    cost_.weights[0] = config_.disturbance_weight;
    cost_.count = 1;
  }
  for (const NullspaceTerm& t : config_.fixed_terms) {
    cost_.directions[cost_.count] = t.direction;
    cost_.weights[cost_.count] = t.weight;
    ++cost_.count;
  }

  out_.cost_V = 0.0;
  grad_V_.setZero();
  const bool projector_ok = out_.nullspace_status == FeasibilityStatus::kOk;
  const bool want_gradient = projector_ok && config_.nullspace_gain > 0.0;
  for (int t = 0; t < cost_.count; ++t) {
    double sigma_sq = 0.0;
    if (want_gradient) {
      if (sigma_gradient_force(Kc, cost_.directions[t], u_) != FeasibilityStatus::kOk) continue;
      jacobian_transpose_force_derivative(model_, u_, ws_);
      const FeasibilityStatus s =
          sigma_squared_gradient(ws_.J, Kc, w_tau_, cost_.directions[t], ws_.dJtf_dq, sigma_sq, grad_term_);
      if (s != FeasibilityStatus::kOk) continue;  // unbounded σ: no finite gradient to climb
      grad_V_ += cost_.weights[t] * grad_term_;
    } else {
      double sigma = 0.0;
      if (sfe_sigma(sfe_ws_.A, cost_.directions[t], sigma) != FeasibilityStatus::kOk) continue;
      sigma_sq = sigma * sigma;
    }
    out_.cost_V += cost_.weights[t] * sigma_sq;
  }

  // σ² and so ∂V/∂q scale as Kc⁻² (uniform Kc → c Kc gives σ → σ / c): a
  // commanded Kc ten times softer than the configured one would make the
  // gradient step a hundred times larger and drive the self-motion into the
  // velocity limit. Normalise it to the configured Kc, so that k_N means the
  // same step for any commanded stiffness (factor exactly 1 at Kc_config).
  if (kc_ref_norm_sq_ > 0.0) grad_V_ *= Kc.squaredNorm() / kc_ref_norm_sq_;
  if (!grad_V_.allFinite()) grad_V_.setZero();  // overflow (absurd Kc): no climb rather than inf torque

  // eq. (10) plus nullspace damping, both through the dynamically consistent
  // projector so neither accelerates the end effector. N = 0 when the
  // projector is unavailable.
  tmp_n_ = config_.nullspace_gain * grad_V_ - config_.nullspace_damping.cwiseProduct(qd);
  add_joint_limit_avoidance(q, qd);
  out_.tau_nullspace_Nm.noalias() = N_ * tmp_n_;
}

void Controller::add_joint_limit_avoidance(const JointVector& q, const JointVector& qd) {
  const double zone = config_.joint_limit_zone_rad;
  if (!(zone > 0.0)) return;
  const double w = 2.0 * std::numbers::pi * config_.joint_limit_frequency_Hz;
  for (int i = 0; i < n_; ++i) {
    const JointLimits& lim = model_.joints[static_cast<std::size_t>(i)].limits;
    const double hi = lim.position_max - zone, lo = lim.position_min + zone;
    double depth = 0.0;  // how far into the zone, signed toward the limit
    if (q[i] > hi) depth = q[i] - hi;
    if (q[i] < lo) depth = q[i] - lo;
    if (depth == 0.0) continue;
    // M_ii: the joint's inertia with the others held; critically damped.
    const double inertia = ws_.M(i, i);
    tmp_n_[i] -= w * w * inertia * depth + 2.0 * w * inertia * qd[i];
  }
}

// Cartesian stiffness torque, eq. (3), relinearised from the previous tick,
// and the direct form Jᵀ Kc e beside it (re-anchored to it when the two part).
void Controller::stiffness_torque(const JointVector& q, const EquilibriumPose& x0, const TaskMatrix& Kc) {
  const bool was_anchored = anchored_;
  linearise(q, x0, Kc);
  if (!was_anchored) {
    anchor(q);
    torque_loop_.reset();
  }
  out_.tau_stiffness_direct_Nm.noalias() = ws_.J.transpose() * f_;
  if (was_anchored) {
    u_ = f_ - f_prev_;  // = Kc δxk for a constant Kc and x0
    tmp_n_ = q - q_prev_;
    tau_c_.noalias() += J_prev_.transpose() * u_;
    tau_c_.noalias() += dJtf_prev_ * tmp_n_;
  }
  out_.incremental_difference_Nm = (tau_c_ - out_.tau_stiffness_direct_Nm).cwiseAbs().maxCoeff();
  out_.reanchored = out_.incremental_difference_Nm > config_.reanchor_bound_Nm;
  if (out_.reanchored) {
    tau_c_ = out_.tau_stiffness_direct_Nm;
    ++out_.counters.reanchors;
  }
  out_.tau_stiffness_Nm = tau_c_;
  out_.error = e_;
  out_.force = f_;
  deviation_ = -e_;
}

const ControllerOutput& Controller::step(const ControllerInputs& in) {
  ++out_.counters.ticks;
  ControllerStatus bad = ControllerStatus::kOk;
  if (!inputs_ok(in, bad)) {
    fault(bad);
    return out_;
  }
  const TaskMatrix& Kc = ramp_stiffness(in.stiffness ? *in.stiffness : config_.stiffness, in.dt_s);
  const EquilibriumPose& x0 = in.equilibrium ? *in.equilibrium : equilibrium_;
  const JointVector& q = in.q_rad;
  const JointVector& qd = in.qd_rad_s;

  stiffness_torque(q, x0, Kc);

  // Dynamics at q: M for the projector and Λ, g for compensation.
  // Reuses the kinematics linearise() left in ws_ (one pass per tick).
  mass_matrix_and_gravity(model_, ws_);
  if (config_.gravity_compensation) {
    out_.tau_gravity_Nm = ws_.g;
  } else {
    out_.tau_gravity_Nm.setZero();
  }
  out_.nullspace_status = nullspace_projector(ws_.J, ws_.M, nws_, N_);
  const bool projector_ok = out_.nullspace_status == FeasibilityStatus::kOk;
  if (!projector_ok) ++out_.counters.nullspace_unavailable;

  compute_damping(Kc, projector_ok, qd);

  update_disturbance_direction(in);

  compute_feasibility(Kc);
  compute_nullspace(Kc, q, qd);

  // eq. (6) with damping and gravity, then the torque loop eq. (12).
  out_.tau_desired_Nm = out_.tau_stiffness_Nm + out_.tau_nullspace_Nm + out_.tau_damping_Nm + out_.tau_gravity_Nm;
  torque_loop_.step(out_.tau_desired_Nm, in.tau_measured_Nm, in.dt_s, out_.tau_command_Nm);
  out_.tau_rate_Nm_s = torque_loop_.torque_rate();

  compute_sfr_margin(Kc, projector_ok);

  if (!out_.tau_command_Nm.allFinite() || !out_.tau_desired_Nm.allFinite()) {
    fault(ControllerStatus::kNonFiniteOutput);
    return out_;
  }

  // State of eq. (3) for the next tick.
  q_prev_ = q;
  J_prev_ = ws_.J;
  f_prev_ = f_;
  dJtf_prev_ = dJtf_now_;
  out_.status = projector_ok ? ControllerStatus::kOk : ControllerStatus::kNullspaceUnavailable;
  return out_;
}

}  // namespace stiffrt::core
