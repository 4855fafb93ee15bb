#pragma once
// Builds a validated RobotModel from a file at start-up. Three formats:
//  - URDF (urdfdom): the serial chain from a base link to a tip link;
//    fixed joints are merged, their inertias lumped into the moving parent.
//  - A compact chain YAML (`kinematics: planar` or `kinematics: dh`).
//  - A YAML that names a URDF (`urdf: file.urdf`, relative to the YAML) and
//    chooses base/tip link, task space, gravity and limit overrides.
// The schema is documented in docs/configuration.md (## Robot model files);
// the URDF rules (frames, base/tip choice, tolerated elements, limits) in
// docs/robots.md.
//
// Every function throws ModelError naming the file, the element (link, joint
// or YAML key, with its line) and the offending value; nothing partially
// built is ever returned. Every returned model has passed validate().
#include <optional>
#include <string>
#include <vector>

#include "stiffrt/core/model/robot_model.hpp"

namespace stiffrt::core {

// How a URDF becomes a chain. Defaults suit a bare URDF file.
struct UrdfChainOptions {
  std::string base_link;   // empty: the URDF's root link
  std::string tip_link;    // empty: the unique leaf below base_link
  TaskSpace task = TaskSpace::kPose6D;
  Eigen::Vector3d gravity_W{0.0, 0.0, -9.81};  // m/s²
  Eigen::Isometry3d X_W_base = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_tip_tool = Eigen::Isometry3d::Identity();  // extra tool offset after tip_link
  // Per-joint overrides of the URDF's <limit> values (size n when present).
  // A torque_limits_Nm override also stands in for a missing <limit effort>.
  std::optional<std::vector<double>> torque_limits_Nm;
  std::optional<std::vector<double>> velocity_limits;
};

// Which part of a branching URDF tree is the chain, chosen from outside the
// model file (stiffrt-analyze --base/--tip, robot.base_link/tip_link of the
// runtime config). An empty name keeps the model file's own choice (the
// `base_link:`/`tip_link:` of a model YAML, else the URDF's root / unique leaf).
// Only URDF-based models have links to choose; a planar/DH chain YAML with a
// non-empty choice is an error. `origin` names where the choice came from
// (e.g. "--tip") in error messages.
struct ChainChoice {
  std::string base_link;
  std::string tip_link;
  std::string base_origin = "base_link";
  std::string tip_origin = "tip_link";
  bool empty() const { return base_link.empty() && tip_link.empty(); }
};

// Reads `path` and dispatches: a `.urdf`/`.xml` name or content that starts
// with '<' is URDF, anything else is YAML (chain or URDF-referencing).
RobotModel load_robot_model(const std::string& path, const ChainChoice& choice = {});

// URDF from a file or from text. `source` names the text in error messages.
RobotModel load_urdf_model(const std::string& path, const UrdfChainOptions& options = {});
RobotModel parse_urdf_model(const std::string& xml, const std::string& source,
                            const UrdfChainOptions& options = {});

// YAML from text. `base_dir` resolves a relative `urdf:` path.
RobotModel parse_yaml_model(const std::string& yaml, const std::string& source, const std::string& base_dir = ".",
                            const ChainChoice& choice = {});

}  // namespace stiffrt::core
