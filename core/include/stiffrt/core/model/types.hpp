#pragma once
// Fixed-capacity Eigen types: a runtime number of joints up to kMaxDof and a
// task dimension up to kMaxTaskDim, stored inline (no heap), so that every
// per-tick computation can run without allocating.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace stiffrt::core {

inline constexpr int kMaxDof = 8;
inline constexpr int kMaxTaskDim = 6;

using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDof, 1>;
using JointMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDof, kMaxDof>;
using TaskVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxTaskDim, 1>;
using TaskMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxTaskDim, kMaxTaskDim>;
// m x n: task rows, joint columns (J).
using TaskJacobian = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxTaskDim, kMaxDof>;
// n x m: joint rows, task columns (Jᵀ, J̃).
using JointTaskMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDof, kMaxTaskDim>;

// Which end-effector coordinates the task space holds.
//  kPlanarXY:   [x, y] of the tool point in the world frame (m = 2).
//  kPosition3D: [x, y, z] of the tool point (m = 3).
//  kPose6D:     [x, y, z, ωx, ωy, ωz]: position and, for velocities, forces
//               and Jacobian rows, the angular part in the world frame (m = 6).
enum class TaskSpace { kPlanarXY, kPosition3D, kPose6D };

constexpr int task_dimension(TaskSpace t) {
  switch (t) {
    case TaskSpace::kPlanarXY:
      return 2;
    case TaskSpace::kPosition3D:
      return 3;
    case TaskSpace::kPose6D:
      return 6;
  }
  return 0;
}

}  // namespace stiffrt::core
