// The controller's per-tick view of its own feasibility (the paper's Sec.
// III evaluated at the current pose): the SFE and σ along the disturbance
// direction (eq. 4-5, 7-8), the direction itself, and the predicted SFR
// margin. Split from controller.cpp, which holds the law: these only read
// what the law computed this tick. No heap, no exceptions.
#include <cmath>

#include "stiffrt/core/control/controller.hpp"
#include "stiffrt/core/feasibility/sfe.hpp"
#include "stiffrt/core/feasibility/sfp.hpp"

namespace stiffrt::core {

// Disturbance direction: given, or estimated from the filtered x − x0.
// The push is a force at the tool point: for a 6-D task only the
// translational part of x − x0 says where it comes from (the rotational
// error under a soft rotational stiffness is torque ripple in rad, and a
// direction made of it sends the σ gradient of eq. 10 chasing noise).
void Controller::update_disturbance_direction(const ControllerInputs& in) {
  push_deviation_ = deviation_;
  if (model_.task == TaskSpace::kPose6D) push_deviation_.tail(3).setZero();
  estimator_.update(push_deviation_, in.dt_s);
  if (in.disturbance_direction) {
    const double norm = in.disturbance_direction->norm();
    out_.has_disturbance_direction = norm > kMinDirectionNorm;
    if (out_.has_disturbance_direction) out_.disturbance_direction = *in.disturbance_direction / norm;
  } else {
    out_.has_disturbance_direction = estimator_.has_estimate();
    if (out_.has_disturbance_direction) out_.disturbance_direction = estimator_.direction();
  }
  if (!out_.has_disturbance_direction) out_.disturbance_direction.setZero();
}

void Controller::compute_feasibility(const TaskMatrix& Kc) {
  // SFE of eq. (5); its A is reused for σ of eq. (8).
  if (config_.compute_sfe_axes) {
    out_.sfe_status = sfe_axes_tracking(ws_.J, Kc, w_tau_, sfe_ws_, out_.sfe);  // warm-started from the last tick
  } else {
    out_.sfe_status = sfe_matrix(ws_.J, Kc, w_tau_, sfe_ws_.A);
  }
  if (out_.has_disturbance_direction) {
    out_.sigma_status = sfe_sigma(sfe_ws_.A, out_.disturbance_direction, out_.sigma_m);
  } else {
    out_.sigma_m = 0.0;
    out_.sigma_status = FeasibilityStatus::kZeroDirection;
  }
}

void Controller::compute_sfr_margin(const TaskMatrix& Kc, bool projector_ok) {
  // Predicted SFR margin: how much further the tool can be pushed before a
  // joint saturates. Three choices keep it the paper's quantity, not noise:
  //  - along the translational part of x − x0 (see the estimator above): a
  //    6-D direction mixing rad and m would swing with every torque ripple;
  //  - below the estimator's threshold that displacement is sensor noise, so
  //    the disturbance direction (given or last estimated) is used if known;
  //  - on the quasi-static load the spring law and gravity hold, τK + g:
  //    damping and the nullspace torque are transients (zero at rest), while
  //    the SFR of eq. (3) bounds the static spring torque.
  // predicted_sfr_margin follows the paper's sign (τ = Jᵀ Kc δx grows as the
  // arm is pushed along δx): ours is the negative of that, so the torque and
  // the load term go in negated; the limits are symmetric.
  const double push_norm = push_deviation_.norm();
  bool have_margin_dir = true;
  if (push_norm > config_.disturbance_threshold || (!out_.has_disturbance_direction && push_norm > kMinDirectionNorm)) {
    margin_dir_ = push_deviation_;
  } else if (out_.has_disturbance_direction) {
    margin_dir_ = out_.disturbance_direction;
  } else {
    have_margin_dir = false;
  }
  if (have_margin_dir) {
    tau_now_paper_ = -(out_.tau_stiffness_Nm + out_.tau_gravity_Nm);
    dJtf_neg_ = -dJtf_now_;
    out_.sfr_margin_status = predicted_sfr_margin(ws_.J, Kc, torque_limits_, tau_now_paper_, margin_dir_,
                                                  &dJtf_neg_, projector_ok ? &nws_.J_tilde : nullptr,
                                                  out_.sfr_margin);
  } else {
    out_.sfr_margin = SfrMargin{};
    out_.sfr_margin_status = FeasibilityStatus::kZeroDirection;
  }
}

}  // namespace stiffrt::core
