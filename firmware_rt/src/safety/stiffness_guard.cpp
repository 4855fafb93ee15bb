#include "stiffness_guard.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "stiffrt/firmware_rt/configuration/controller_settings.hpp"

namespace stiffrt::firmware_rt {

StiffnessGuard::StiffnessGuard(const RuntimeConfig& config, const core::Controller& controller)
    : check_(controller.model(), controller.config(), loop_timing(config),
             drive_armature(config, controller.model())),
      margin_(config.limits.stiffness_stability_margin) {}

bool StiffnessGuard::holds(const core::JointVector& q, const core::EquilibriumPose* x0, const core::TaskMatrix& Kc,
                           ReasonText& why) noexcept {
  const core::LoopStability& at_kc = check_.evaluate(q, x0, Kc);
  if (at_kc.status != core::FeasibilityStatus::kOk) {
    why.assign("Kc cannot be checked at this pose (");
    why.append(core::to_string(at_kc.status));
    why.append(")");
    return false;
  }
  // E.g. "the sampled loop is unstable at 1.5 x this Kc at this pose
  // (spectral radius 1.04); need it stable there (limits.stiffness_stability_margin)".
  const double radius_at_kc = at_kc.spectral_radius;
  const double scale = radius_at_kc < 1.0 ? margin_ : 1.0;
  const double radius = scale == 1.0 ? radius_at_kc : check_.evaluate(q, x0, Kc, margin_).spectral_radius;
  if (radius < 1.0) return true;
  why.assign("the sampled loop is unstable at ");
  why.append_number(scale);
  why.append(" x this Kc at this pose (spectral radius ");
  why.append_number(std::round(radius * 1000.0) / 1000.0);
  why.append("); need it stable at ");
  why.append_number(margin_);
  why.append(" x (limits.stiffness_stability_margin)");
  return false;
}

namespace {

std::string matrix_text(const core::TaskMatrix& K) {
  std::ostringstream os;
  os << "[";
  for (Eigen::Index r = 0; r < K.rows(); ++r) {
    os << (r ? ", [" : "[");
    for (Eigen::Index c = 0; c < K.cols(); ++c) os << (c ? ", " : "") << K(r, c);
    os << "]";
  }
  os << "]";
  return os.str();
}

}  // namespace

std::string describe_stiffness_refusal(const RuntimeConfig& config, const core::Controller& controller,
                                       const core::TaskMatrix& Kc, const core::JointVector& q) {
  const core::LoopTiming timing = loop_timing(config);
  const double margin = config.limits.stiffness_stability_margin;
  core::StiffnessStability check(controller.model(), controller.config(), timing,
                                 drive_armature(config, controller.model()));
  std::ostringstream os;
  os << config.source_file << ": controller.stiffness: value " << matrix_text(Kc) << ": " << std::setprecision(3);
  std::ostringstream pose;
  pose << std::setprecision(3);
  for (Eigen::Index i = 0; i < q.size(); ++i) pose << (i ? ", " : "") << q[i];
  const core::LoopStability& at_kc = check.evaluate(q, nullptr, Kc);
  if (at_kc.status != core::FeasibilityStatus::kOk) {
    os << "the loop's stability cannot be checked at the start pose q = (" << pose.str()
       << ") rad: " << core::to_string(at_kc.status) << "; expected a start pose away from singularities";
    return os.str();
  }
  const double critical = check.critical_scale(q, nullptr, Kc);
  const double largest = Eigen::SelfAdjointEigenSolver<core::TaskMatrix>(Kc, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
  os << "the loop cannot hold it at the start pose q = (" << pose.str() << ") rad: the sampled loop is stable only up to "
     << critical << " x this Kc with a " << timing.period_s * 1e3 << " ms tick, " << timing.delay_ticks
     << " tick of feedback delay, a " << timing.drive_lag_s * 1e3
     << " ms drive torque lag (limits.drive_torque_lag_s) and the drives' armature (limits.drive_armature_kgm2)"
     << "; expected at most " << critical / margin << " x this Kc (largest eigenvalue <= "
     << std::lround(largest * critical / margin) << " N/m), the stability margin being " << margin
     << " (limits.stiffness_stability_margin)";
  return os.str();
}

}  // namespace stiffrt::firmware_rt
