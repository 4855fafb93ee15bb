#include "stiffrt/core/control/orientation_error.hpp"

#include <cmath>

namespace stiffrt::core {

Eigen::Vector3d rotation_vector(const Eigen::Quaterniond& q_unit) {
  // q and −q are the same rotation; w ≥ 0 picks the one with angle ≤ π.
  double w = q_unit.w();
  Eigen::Vector3d v = q_unit.vec();
  if (w < 0.0) {
    w = -w;
    v = -v;
  }
  const double s = v.norm();  // = sin(θ/2)
  // θ = 2 atan2(s, w). Below ~1e-8 the series θ/s → 2/w avoids 0/0 and is
  // exact to machine precision (the next term is O(s²)).
  if (s < 1e-8) return (2.0 / w) * v;
  const double theta = 2.0 * std::atan2(s, w);
  return (theta / s) * v;
}

Eigen::Vector3d orientation_error(const Eigen::Matrix3d& R_target, const Eigen::Matrix3d& R_current) {
  Eigen::Quaterniond q_err(R_target * R_current.transpose());
  q_err.normalize();  // guards against slightly non-orthonormal inputs
  return rotation_vector(q_err);
}

}  // namespace stiffrt::core
