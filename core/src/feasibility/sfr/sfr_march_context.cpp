// The per-region context of the SFR march: input checks, the start pose, the
// task error to a point of the ray and the factored resolution of a step.
#include "sfr_march_context.hpp"

#include <stdexcept>

#include "stiffrt/core/model/dynamics.hpp"
#include "stiffrt/core/model/kinematics.hpp"
#include "stiffrt/core/feasibility/sfe.hpp"

namespace stiffrt::core::sfr_detail {

void bad(const std::string& what) { throw std::invalid_argument("SFR: " + what); }

namespace {

std::string number_text(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

void check_march_options(const SfrOptions& o) {
  if (!(o.step_m > 0.0) || !std::isfinite(o.step_m)) bad("step " + number_text(o.step_m) + " must be > 0");
  if (!(o.max_extent_m > 0.0) || !std::isfinite(o.max_extent_m)) bad("max_extent must be > 0 and finite");
  if (o.max_steps < 1) bad("max_steps " + std::to_string(o.max_steps) + " must be >= 1");
  if (o.mode == SfrMarchMode::kFixedStep && o.max_extent_m / o.step_m > o.max_steps) {
    // Bounded work per ray: a step of 1e-300 m would never end.
    bad("step " + number_text(o.step_m) + " m would take up to " + number_text(o.max_extent_m / o.step_m) +
        " steps to the " + number_text(o.max_extent_m) + " m range (at most " + std::to_string(o.max_steps) +
        "); use a step >= " + number_text(o.max_extent_m / o.max_steps) + " m");
  }
  if (o.mode == SfrMarchMode::kAdaptive && !(o.adaptive_fraction > 0.0 && o.max_step_m >= o.step_m)) {
    bad("adaptive step needs adaptive_fraction > 0 and max_step >= step");
  }
  if (o.mode == SfrMarchMode::kBracketed) {
    if (!(o.max_step_m > 0.0) || !std::isfinite(o.max_step_m)) bad("max_step " + number_text(o.max_step_m) + " must be > 0");
    if (!(o.tolerance >= 1e-12 && o.tolerance <= 1e-2)) {
      bad("tolerance " + number_text(o.tolerance) + " must be from 1e-12 to 1e-2 (relative width of the crossing's bracket)");
    }
  }
}

// The rotation vector θ·axis of R. Below 90° (every march step: the tool
// stays within micro-radians of its target) from the skew part directly,
// θ = atan2(|v|/2, (tr R − 1)/2) with v = vee(R − Rᵀ) = 2 sin θ · axis; the
// general conversion (a quaternion, then an axis and angle) was a tenth of
// the 6-D march. Beyond 90° the general one, which stays exact near 180°.
Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& R) {
  const Eigen::Vector3d v(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
  const double c = 0.5 * (R.trace() - 1.0);
  if (!(c > 0.0)) {
    const Eigen::AngleAxisd aa(R);
    return aa.angle() * aa.axis();
  }
  const double s = 0.5 * v.norm();
  // θ / (2 sin θ): its series below 1e-4 (error < 1e-17), where atan2 / s loses digits.
  const double theta = std::atan2(s, c);
  const double scale = s < 1e-4 ? 0.5 * (1.0 + theta * theta / 6.0) : 0.5 * theta / s;
  return scale * v;
}

}  // namespace

MarchContext::MarchContext(const RobotModel& mdl, const JointVector& q_start, const TaskMatrix& K,
                           const SfrOptions& opt)
    : model(mdl), q0(q_start), Kc(K), options(opt), ws(mdl) {
  const int n = model.dof();
  const int m = model.task_dim();
  if (q0.size() != n) bad("pose has " + std::to_string(q0.size()) + " joint angles; the model has " + std::to_string(n));
  if (!q0.allFinite()) bad("pose has NaN or inf entries");
  if (Kc.rows() != m || Kc.cols() != m) {
    bad("stiffness is " + std::to_string(Kc.rows()) + "x" + std::to_string(Kc.cols()) + "; expected " +
        std::to_string(m) + "x" + std::to_string(m));
  }
  const FeasibilityStatus ks = check_stiffness(Kc);
  if (ks != FeasibilityStatus::kOk) bad(std::string("stiffness: ") + to_string(ks));
  check_march_options(options);
  f0 = options.f0.size() == 0 ? TaskVector::Zero(m) : options.f0;
  if (f0.size() != m || !f0.allFinite()) bad("initial force must have " + std::to_string(m) + " finite entries");
  limits = model.torque_limits();
  forward_kinematics(model, q0, ws);
  task_jacobian(model, ws);
  x0 = ws.x;
  R0 = ws.X_W_tool.linear();
  tau0.noalias() = ws.J.transpose() * f0;
  TaskMatrix JJt = ws.J * ws.J.transpose();
  Eigen::LLT<TaskMatrix> llt(JJt);
  if (llt.info() != Eigen::Success || !(llt.rcond() > 1e-12)) bad("the start pose is singular (J Jᵀ is not invertible)");
}

void MarchContext::task_error(const TaskVector& d, double s, TaskVector& e) const {
  const int m = model.task_dim();
  e.resize(m);
  if (model.task == TaskSpace::kPose6D) {
    e.head<3>() = x0.head<3>() + s * d.head<3>() - ws.x.head<3>();
    const Eigen::Vector3d w = s * d.tail<3>();
    const double angle = w.norm();
    Eigen::Matrix3d R_target = R0;
    if (angle > 0.0) R_target = Eigen::AngleAxisd(angle, w / angle).toRotationMatrix() * R0;
    e.tail<3>() = rotation_vector(R_target * ws.X_W_tool.linear().transpose());
  } else {
    e = x0 + s * d - ws.x;
  }
}

bool MarchContext::update(const JointVector& q) {
  if (options.resolution == RedundancyResolution::kDynamicallyConsistent) mass_matrix(model, q, ws);
  forward_kinematics(model, q, ws);
  task_jacobian(model, ws);
  if (options.resolution == RedundancyResolution::kMoorePenrose) return resolution.factor(ws.J, ws.J.transpose());
  Eigen::LLT<JointMatrix> Mllt(ws.M);
  if (Mllt.info() != Eigen::Success) return false;
  JointTaskMatrix MinvJt = ws.J.transpose();
  Mllt.solveInPlace(MinvJt);
  return resolution.factor(ws.J, MinvJt);
}

}  // namespace stiffrt::core::sfr_detail
