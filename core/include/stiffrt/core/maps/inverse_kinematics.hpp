#pragma once
// Inverse kinematics for the capability maps: damped least squares
// (Levenberg–Marquardt) from a seed posture, every iterate clamped to the
// joint position limits, so that an answer always respects them. A point the
// arm cannot reach within its limits is an answer (converged = false), not
// an error. Analysis only (allocates).
//
//   δq = Jᵀ (J Jᵀ + μ I)⁻¹ e,   μ = ‖e‖² + μ0
// (the damping of Sugihara, "Solvability-unconcerned inverse kinematics by
// the Levenberg–Marquardt method", IEEE T-RO 2011: large far from the
// target, vanishing at it, so the last iterations are Gauss–Newton), with
// e the task error: position (planar: x, y), and for a 6-D task the
// rotation vector of R_target Rᵀ.
#include <vector>

#include <Eigen/Core>

#include "stiffrt/core/model/robot_model.hpp"
#include "stiffrt/core/model/types.hpp"

namespace stiffrt::core {

struct TaskTarget {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // planar tasks: z unused
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // 6-D tasks only
};

struct InverseKinematicsOptions {
  int max_iterations = 100;        // per seed
  double tolerance = 1e-10;        // ‖e‖ (m, rad) below which the target is reached
  double damping = 1e-9;           // μ0 (m²): keeps J Jᵀ + μ I invertible at a singularity
  double max_step_rad = 0.3;       // largest joint change per iteration
  // A seed is abandoned when ‖e‖ has not halved over this many iterations.
  int stall_iterations = 15;
};

struct InverseKinematicsResult {
  bool converged = false;
  int seed = -1;              // index of the seed that reached the target (−1: none)
  JointVector q;              // the posture (the best one found if none converged)
  double error = 0.0;         // final ‖e‖
  int iterations = 0;         // over all seeds tried
};

// Task error from the tool pose of q to the target (size task_dim).
TaskVector task_pose_error(const RobotModel& model, const JointVector& q, const TaskTarget& target);

// Tries the seeds in order; the first that converges is the answer (the
// result is a pure function of the inputs: no state between calls).
// Throws std::invalid_argument for an empty seed list or a seed of the wrong size.
InverseKinematicsResult inverse_kinematics(const RobotModel& model, const TaskTarget& target,
                                           const std::vector<JointVector>& seeds,
                                           const InverseKinematicsOptions& options = {});

// Seeds when none are configured: the middle of every joint's range
// (0 for an unlimited joint), then `count` postures spread over the ranges
// by a Halton sequence (an unlimited revolute joint spans ±π), fixed for a
// given model, so maps are reproducible.
std::vector<JointVector> spread_seeds(const RobotModel& model, int count);

// Smallest distance of q to a position limit (rad or m); negative when q is
// beyond one.
double joint_limit_margin(const RobotModel& model, const JointVector& q);

}  // namespace stiffrt::core
