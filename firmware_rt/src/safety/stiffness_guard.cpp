#include "stiffness_guard.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "stiffrt/firmware_rt/configuration/controller_settings.hpp"

namespace stiffrt::firmware_rt {

StiffnessGuard::StiffnessGuard(const RuntimeConfig& config, const core::Controller& controller)
    : check_(controller.model(), controller.config(), loop_timing(config)),
      margin_(config.limits.stiffness_stability_margin) {}

bool StiffnessGuard::holds(const core::JointVector& q, const core::EquilibriumPose& x0, const core::TaskMatrix& Kc,
                           ReasonText& why) noexcept {
  last_ = check_.evaluate(q, x0, Kc);
  return verdict(why);
}

bool StiffnessGuard::holds_at_rest(const core::JointVector& q, const core::TaskMatrix& Kc, ReasonText& why) noexcept {
  last_ = check_.evaluate_at_rest(q, Kc);
  return verdict(why);
}

bool StiffnessGuard::verdict(ReasonText& why) noexcept {
  if (last_.holds(margin_)) return true;
  if (last_.status != core::FeasibilityStatus::kOk) {
    why.assign("Kc cannot be checked at this pose (");
    why.append(core::to_string(last_.status));
    why.append(")");
    return false;
  }
  // E.g. "the loop holds only 0.92 x this Kc at this pose (mode w 583 rad/s,
  // zeta 0.62); need 1.5 (limits.stiffness_stability_margin)".
  why.assign("the loop holds only ");
  why.append_number(last_.critical_scale);
  why.append(" x this Kc at this pose (mode w ");
  why.append_int(static_cast<long long>(last_.omega_rad_s + 0.5));
  why.append(" rad/s, zeta ");
  why.append_number(static_cast<double>(static_cast<long long>(last_.damping_ratio * 100.0 + 0.5)) / 100.0);
  why.append("); need ");
  why.append_number(margin_);
  why.append(" (limits.stiffness_stability_margin)");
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

std::string describe_stiffness_refusal(const RuntimeConfig& config, const core::TaskMatrix& Kc,
                                       const core::JointVector& q, const core::LoopStability& s,
                                       const core::LoopTiming& timing, double margin) {
  std::ostringstream os;
  os << config.source_file << ": controller.stiffness: value " << matrix_text(Kc) << ": " << std::setprecision(3);
  std::ostringstream pose;
  pose << std::setprecision(3);
  for (Eigen::Index i = 0; i < q.size(); ++i) pose << (i ? ", " : "") << q[i];
  if (s.status != core::FeasibilityStatus::kOk) {
    os << "the loop's stability cannot be checked at the start pose q = (" << pose.str()
       << ") rad: " << core::to_string(s.status) << "; expected a start pose away from singularities";
    return os.str();
  }
  const double largest = Eigen::SelfAdjointEigenSolver<core::TaskMatrix>(Kc, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
  os << "the loop cannot hold it at the start pose q = (" << pose.str() << ") rad: its mode of "
     << std::lround(s.omega_rad_s) << " rad/s (damping ratio " << s.damping_ratio << ") is stable only up to "
     << s.critical_scale
     << " x this Kc with a " << timing.period_s * 1e3 << " ms tick, " << timing.delay_ticks
     << " tick of feedback delay and a " << timing.drive_lag_s * 1e3
     << " ms drive torque lag (limits.drive_torque_lag_s); expected at most " << s.critical_scale / margin
     << " x this Kc (largest eigenvalue <= " << std::lround(largest * s.critical_scale / margin)
     << " N/m), the stability margin being " << margin << " (limits.stiffness_stability_margin)";
  return os.str();
}

}  // namespace stiffrt::firmware_rt
