#include "stiffrt/core/robot_model.hpp"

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

}  // namespace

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
  if (!gravity_W.allFinite()) fail(*this, "gravity", "is not finite");
  for (int i = 0; i < n; ++i) {
    const Joint& j = joints[i];
    const std::string label = joint_label(*this, i);
    if (!j.axis.allFinite() || std::abs(j.axis.norm() - 1.0) > 1e-9) {
      std::ostringstream os;
      os << "axis (" << j.axis.transpose() << ") is not a unit vector";
      fail(*this, label, os.str());
    }
    if (!j.X_parent_joint.matrix().allFinite()) fail(*this, label, "origin is not finite");
    if (!(j.limits.torque_max_Nm > 0.0) || !std::isfinite(j.limits.torque_max_Nm)) {
      fail(*this, label, "torque limit " + std::to_string(j.limits.torque_max_Nm) + " must be > 0 and finite");
    }
    if (!(j.limits.velocity_max > 0.0)) {
      fail(*this, label, "velocity limit " + std::to_string(j.limits.velocity_max) + " must be > 0");
    }
    if (!(j.limits.position_min < j.limits.position_max)) {
      fail(*this, label, "position limits [" + std::to_string(j.limits.position_min) + ", " +
                             std::to_string(j.limits.position_max) + "] are empty");
    }
    if (j.viscous_friction < 0.0 || j.coulomb_friction_Nm < 0.0) fail(*this, label, "friction must be >= 0");
  }
  for (int i = 0; i < n; ++i) {
    const LinkInertia& l = links[i];
    const std::string label = link_label(*this, i);
    if (!(l.mass_kg > 0.0) || !std::isfinite(l.mass_kg)) {
      fail(*this, label, "mass " + std::to_string(l.mass_kg) + " kg must be > 0");
    }
    if (!l.com_m.allFinite()) fail(*this, label, "centre of mass is not finite");
    const Eigen::Matrix3d& I = l.inertia_com_kgm2;
    if (!I.allFinite() || (I - I.transpose()).cwiseAbs().maxCoeff() > 1e-12 * (1.0 + I.cwiseAbs().maxCoeff())) {
      fail(*this, label, "inertia tensor is not symmetric");
    }
    const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
    const double tol = 1e-12 * (1.0 + ev.cwiseAbs().maxCoeff());
    if (ev.minCoeff() < -tol) fail(*this, label, "inertia tensor is not positive semi-definite");
    if (ev[0] + ev[1] < ev[2] - tol) fail(*this, label, "principal inertias violate the triangle inequality");
  }
}

}  // namespace stiffrt::core
