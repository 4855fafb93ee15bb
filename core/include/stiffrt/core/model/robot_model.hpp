#pragma once
// The constant description of a serial arm (pinocchio's Model): built once at
// start-up by a loader, validated, then only read. Every per-tick temporary
// lives in a separate Workspace.
//
// Frames and conventions (URDF's):
//  - Link 0 is the base, fixed to the world by X_W_base.
//  - Joint i (0-based) connects link i (its parent) to link i+1 (its child).
//    X_parent_joint is the joint frame in the parent link frame at q = 0; the
//    child link frame equals the joint frame moved by the joint: a rotation of
//    q about `axis` (revolute) or a translation q·axis (prismatic), axis given
//    in the joint frame.
//  - links[k] is the inertia of link k+1, the link moved by joint k, in that
//    link's frame. The base's inertia never matters and is not stored.
//  - The tool point/frame is X_last_tool in the frame of the last link.
#include "stiffrt/error.hpp"
#include <stdexcept>
#include <string>
#include <vector>

#include "stiffrt/core/model/types.hpp"

namespace stiffrt::core {

enum class JointType { kRevolute, kPrismatic };

struct JointLimits {
  double position_min = -1e9;  // rad (revolute) or m (prismatic)
  double position_max = 1e9;
  double velocity_max = 1e9;   // rad/s or m/s, > 0
  double torque_max_Nm = 0.0;  // |τ_i| ≤ torque_max_Nm (N for prismatic), > 0
};

struct Joint {
  std::string name;
  JointType type = JointType::kRevolute;
  Eigen::Isometry3d X_parent_joint = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // unit, in the joint frame
  JointLimits limits;
  double viscous_friction = 0.0;   // N·m·s/rad (sim_bus plant)
  double coulomb_friction_Nm = 0.0;
};

struct LinkInertia {
  std::string name;
  double mass_kg = 0.0;
  Eigen::Vector3d com_m = Eigen::Vector3d::Zero();                // in the link frame
  Eigen::Matrix3d inertia_com_kgm2 = Eigen::Matrix3d::Zero();     // about the COM, link-frame axes
};

// Thrown by loaders and validate() with a message naming the source, the
// element and the offending value. Never thrown on the per-tick path.
class ModelError : public Error {
 public:
  explicit ModelError(const std::string& message, ErrorContext context = {})
      : Error(ErrorKind::kModel, message, std::move(context)) {}
};

struct RobotModel {
  std::string name;
  std::string source;  // file it was loaded from, for error messages
  std::vector<Joint> joints;        // n
  std::vector<LinkInertia> links;   // n: links[k] is moved by joints[k]
  Eigen::Isometry3d X_W_base = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_last_tool = Eigen::Isometry3d::Identity();
  Eigen::Vector3d gravity_W{0.0, 0.0, -9.81};  // m/s²
  TaskSpace task = TaskSpace::kPosition3D;

  int dof() const { return static_cast<int>(joints.size()); }
  int task_dim() const { return task_dimension(task); }

  // Torque limits as a vector (τlim,i of eq. (4)).
  JointVector torque_limits() const;

  // Throws ModelError unless: 1 ≤ n ≤ kMaxDof, links.size() == n, unit axes,
  // finite gravity, finite base/tool/joint frames with proper rotations,
  // positive finite masses, finite COMs, symmetric positive semi-definite
  // inertias that satisfy the triangle inequality, finite torque limits > 0,
  // velocity limits > 0, position_min < position_max, finite friction ≥ 0,
  // and n ≥ 2 for kPlanarXY. The message names the source, the element
  // (1-based joint/link number and name) and the offending value.
  void validate() const;
};

}  // namespace stiffrt::core
