#pragma once
// The analysis behind `stiffrt-analyze model|region|optimize --json`, as
// functions: compute the results from checked inputs, and turn them into the
// JSON object the CLI prints. The CLI (cmd_*.cpp) and the Python module
// (python/) both call these, so the two cannot drift apart.
// Analysis only: allocates; throws UsageError / std::invalid_argument with a
// message naming the input and what was expected.
#include <string>

#include <nlohmann/json.hpp>

#include "stiffrt/core/feasibility/force_polytope.hpp"
#include "stiffrt/core/control/nullspace_optimizer.hpp"
#include "stiffrt/core/model/robot_model.hpp"
#include "stiffrt/core/feasibility/sfe.hpp"
#include "stiffrt/core/feasibility/sfr.hpp"
#include "stiffrt/core/model/types.hpp"

namespace stiffrt::core::cli {

// ---- model: the robot model at one pose --------------------------------

struct ModelTerms {
  Eigen::Vector3d p_m;   // tool point, world frame
  Eigen::Matrix3d R;     // tool orientation, world frame
  TaskJacobian J;        // m x n, world frame at the tool point
  JointMatrix M;         // mass matrix
  JointVector g_Nm;      // gravity torque
};
ModelTerms compute_model_terms(const RobotModel& model, const JointVector& q);

// Task row names: x, y (planar), x, y, z, or vx..wz (6-D).
std::vector<std::string> jacobian_row_names(TaskSpace task);

nlohmann::json model_json(const RobotModel& model, const JointVector& q, const ModelTerms& terms,
                          const std::string& config);

// ---- region: SFR, SFP and SFE of one pose --------------------------------

struct RegionRequest {
  JointVector q0;
  TaskMatrix Kc;           // checked SPD (check_stiffness_input)
  TaskVector direction;    // unit (checked_direction)
  RedundancyResolution resolution = RedundancyResolution::kMoorePenrose;
  int directions = 360;    // SFR directions of the whole region (check_direction_count)
  double step_m = 1e-4;    // SFR march step (check_step)
};

struct RegionReport {
  bool planar = true;      // m = 2: the region is a polygon; else the translational 3-D body
  TaskVector x0_m;         // tool point (x, y) or (x, y, z)
  SfrOptions options;      // of every march
  SfrRay ray;              // along the direction (eq. 3)
  double sfp_extent_m = 0.0;
  int sfp_joint = -1;      // 0-based
  SfeAxes axes;            // eq. (5)
  double sigma_m = 0.0;    // eq. (8)
  SfrRegion region;        // whole SFR
  Polytope sfp;            // whole SFP
};
RegionReport compute_region(const RobotModel& model, const RegionRequest& request);

// `pose_name` empty: no "pose" key (the pose was given as angles).
nlohmann::json region_json(const RobotModel& model, const RegionRequest& request, const RegionReport& report,
                           const std::string& config, const std::string& pose_name);

// ---- optimize: nullspace climb of sigma (Sec. IV) ------------------------

struct OptimizeRequest {
  JointVector q0;
  TaskMatrix Kc;
  TaskVector direction;
  RedundancyResolution resolution = RedundancyResolution::kMoorePenrose;  // of the SFR marches
  int max_iterations = 200;  // check_iterations
};

struct OptimizeReport {
  NullspaceOptimizerOptions options;
  NullspaceOptimizerResult result;
  SfrOptions sfr_options;
  SfrRay before, after;  // SFR along the direction at q_initial / q_final
};
// Throws UsageError for an arm that is not redundant (n <= m).
void check_redundant(const RobotModel& model);
// Calls check_redundant first.
OptimizeReport compute_optimize(const RobotModel& model, const OptimizeRequest& request);

nlohmann::json optimize_json(const RobotModel& model, const OptimizeRequest& request, const OptimizeReport& report,
                             const std::string& config, const std::string& pose_name);

// ---- input checks shared by the CLI flags and the Python arguments ------
// `what` names the input in the message ("--kc", "Kc", ...).

// Throws UsageError unless K is m x m, finite, symmetric and positive definite.
void check_stiffness_input(const TaskMatrix& K, int m, const std::string& what);

// m components (or 3 for a 6-D task: translation, zero rotation), non-zero
// and finite; returns it normalised.
TaskVector checked_direction(const std::vector<double>& d, const RobotModel& model, const std::string& what);

// Throws UsageError when J loses rank at q (smallest singular value <= 1e-6).
void check_not_singular(const RobotModel& model, const JointVector& q);

// Whole number from 8 to 100000 (`text` is what the user gave, for the message).
void check_direction_count(double v, const std::string& what, const std::string& text);
// 0 < step <= 0.1 m.
void check_step(double v, const std::string& what, const std::string& text);
// Whole number from 1 to 100000.
void check_iterations(double v, const std::string& what, const std::string& text);

}  // namespace stiffrt::core::cli
