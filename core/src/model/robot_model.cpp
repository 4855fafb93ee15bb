#include "stiffrt/core/model/robot_model.hpp"

#include <cmath>
#include <sstream>

#include <Eigen/Eigenvalues>

namespace stiffrt::core {

JointVector RobotModel::torque_limits() const {
  JointVector lim(dof());
  for (int i = 0; i < dof(); ++i) lim[i] = joints[i].limits.torque_max_Nm;
  return lim;
}

namespace {

[[noreturn]] void fail(const RobotModel& m, const std::string& element, const std::string& what) {
  std::ostringstream os;
  os << (m.source.empty() ? std::string("<model>") : m.source) << ": " << element << ": " << what;
  throw ModelError(os.str());
}

std::string joint_label(const RobotModel& m, int i) {
  std::ostringstream os;
  os << "joint " << (i + 1);
  if (!m.joints[i].name.empty()) os << " '" << m.joints[i].name << "'";
  return os.str();
}

std::string link_label(const RobotModel& m, int i) {
  std::ostringstream os;
  os << "link " << (i + 1);
  if (!m.links[i].name.empty()) os << " '" << m.links[i].name << "'";
  return os.str();
}

std::string num_text(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

std::string str(const Eigen::Vector3d& v) {
  std::ostringstream os;
  os << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return os.str();
}

std::string str(const Eigen::Matrix3d& M) {
  std::ostringstream os;
  os << "[";
  for (int r = 0; r < 3; ++r) {
    os << (r ? "; " : "") << M(r, 0) << ", " << M(r, 1) << ", " << M(r, 2);
  }
  os << "]";
  return os.str();
}

// A rigid transform: finite, with an orthonormal right-handed rotation.
void check_frame(const RobotModel& m, const std::string& element, const Eigen::Isometry3d& X) {
  if (!X.matrix().allFinite()) fail(m, element, "is not finite");
  const Eigen::Matrix3d R = X.linear();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-9 || R.determinant() < 0.0) {
    fail(m, element, "rotation " + str(R) + " is not a proper rotation matrix");
  }
}

}  // namespace

// Plausibility bounds on physical quantities. A value past them is a typo or
// an attack, never a robot: a torque limit of 1e300 N·m makes every torque
// check vacuous. The bounds are generous (a 1000 kg-payload industrial arm
// has joint torques near 3e4 N·m; Jupiter's surface gravity is 24.8 m/s²).
constexpr double kMaxGravity_mps2 = 100.0;
constexpr double kMaxTorqueLimit_Nm = 1e5;
constexpr double kMaxLinkMass_kg = 1e4;

void RobotModel::validate() const {
  const int n = dof();
  if (n < 1 || n > kMaxDof) {
    fail(*this, "chain", "has " + std::to_string(n) + " joints; expected 1.." + std::to_string(kMaxDof));
  }
  if (static_cast<int>(links.size()) != n) {
    fail(*this, "chain", "has " + std::to_string(links.size()) + " link inertias for " + std::to_string(n) +
                             " joints; expected one per joint");
  }
  if (task == TaskSpace::kPlanarXY && n < 2) fail(*this, "task", "planar_xy needs at least 2 joints");
  if (!gravity_W.allFinite()) fail(*this, "gravity", str(gravity_W) + " is not finite");
  if (gravity_W.norm() > kMaxGravity_mps2) {
    fail(*this, "gravity", str(gravity_W) + " m/s² is implausible; expected a norm <= " + num_text(kMaxGravity_mps2) +
                               " m/s²");
  }
  check_frame(*this, "base frame", X_W_base);
  check_frame(*this, "tool frame", X_last_tool);
  for (int i = 0; i < n; ++i) {
    const Joint& j = joints[i];
    const std::string label = joint_label(*this, i);
    if (!j.axis.allFinite() || std::abs(j.axis.norm() - 1.0) > 1e-9) {
      fail(*this, label, "axis " + str(j.axis) + " is not a unit vector");
    }
    check_frame(*this, label + " origin", j.X_parent_joint);
    if (!(j.limits.torque_max_Nm > 0.0) || !std::isfinite(j.limits.torque_max_Nm)) {
      fail(*this, label, "torque limit " + std::to_string(j.limits.torque_max_Nm) + " must be > 0 and finite");
    }
    if (j.limits.torque_max_Nm > kMaxTorqueLimit_Nm) {
      fail(*this, label, "torque limit " + num_text(j.limits.torque_max_Nm) + " N·m is implausible; expected <= " +
                             num_text(kMaxTorqueLimit_Nm) + " N·m");
    }
    if (!(j.limits.velocity_max > 0.0)) {
      fail(*this, label, "velocity limit " + std::to_string(j.limits.velocity_max) + " must be > 0");
    }
    if (!(j.limits.position_min < j.limits.position_max)) {
      fail(*this, label, "position limits [" + std::to_string(j.limits.position_min) + ", " +
                             std::to_string(j.limits.position_max) + "] are empty");
    }
    if (!(j.viscous_friction >= 0.0) || !std::isfinite(j.viscous_friction)) {
      fail(*this, label, "viscous friction " + std::to_string(j.viscous_friction) + " must be >= 0 and finite");
    }
    if (!(j.coulomb_friction_Nm >= 0.0) || !std::isfinite(j.coulomb_friction_Nm)) {
      fail(*this, label,
           "Coulomb friction " + std::to_string(j.coulomb_friction_Nm) + " N·m must be >= 0 and finite");
    }
  }
  for (int i = 0; i < n; ++i) {
    const LinkInertia& l = links[i];
    const std::string label = link_label(*this, i);
    if (!(l.mass_kg > 0.0) || !std::isfinite(l.mass_kg)) {
      fail(*this, label, "mass " + std::to_string(l.mass_kg) + " kg must be > 0");
    }
    if (l.mass_kg > kMaxLinkMass_kg) {
      fail(*this, label, "mass " + num_text(l.mass_kg) + " kg is implausible; expected <= " +
                             num_text(kMaxLinkMass_kg) + " kg");
    }
    if (!l.com_m.allFinite()) fail(*this, label, "centre of mass " + str(l.com_m) + " is not finite");
    const Eigen::Matrix3d& I = l.inertia_com_kgm2;
    if (!I.allFinite() || (I - I.transpose()).cwiseAbs().maxCoeff() > 1e-12 * (1.0 + I.cwiseAbs().maxCoeff())) {
      fail(*this, label, "inertia tensor " + str(I) + " is not finite and symmetric");
    }
    const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
    const double tol = 1e-12 * (1.0 + ev.cwiseAbs().maxCoeff());
    if (ev.minCoeff() < -tol) {
      fail(*this, label, "inertia tensor " + str(I) + " is not positive semi-definite (principal moments " +
                             str(ev) + ")");
    }
    if (ev[0] + ev[1] < ev[2] - tol) {
      fail(*this, label, "principal inertias " + str(ev) + " violate the triangle inequality");
    }
  }
}

}  // namespace stiffrt::core
