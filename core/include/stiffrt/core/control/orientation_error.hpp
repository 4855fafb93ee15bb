#pragma once
// Orientation errors for 6-D Cartesian stiffness: the rotation vector (log map
// of SO(3)) of the rotation that carries the current frame onto the target.
// Never Euler-angle differences: those are not a vector, depend on the order
// of axes and jump at gimbal lock. Pure, allocation-free, never throws.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace stiffrt::core {

// Rotation vector θ·u (rad) of a unit quaternion, for the shortest rotation:
// the quaternion is taken with w ≥ 0, so |θ| ≤ π. At exactly π the axis sign
// is whichever the quaternion carries (both are the same rotation).
Eigen::Vector3d rotation_vector(const Eigen::Quaterniond& q_unit);

// e_R = log(R_target · R_currentᵀ), in the world frame (rad): the rotation
// vector that turns R_current into R_target. For small errors it equals the
// world-frame angular displacement ω that, applied to R_current, reaches
// R_target — so it pairs with the angular rows of the geometric Jacobian,
// and the spring moment Kc_rot · e_R pulls the tool back toward R_target.
Eigen::Vector3d orientation_error(const Eigen::Matrix3d& R_target, const Eigen::Matrix3d& R_current);

}  // namespace stiffrt::core
