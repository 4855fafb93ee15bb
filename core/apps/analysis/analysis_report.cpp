// The analysis of model/region/optimize and its JSON form, shared by the CLI
// and the Python module.
#include "analysis/analysis_report.hpp"

#include <cmath>
#include <sstream>

#include "analysis/analysis_setup.hpp"
#include "cli.hpp"
#include "stiffrt/core/model/dynamics.hpp"
#include "stiffrt/core/model/kinematics.hpp"
#include "stiffrt/core/feasibility/sfp.hpp"
#include "stiffrt/core/model/workspace.hpp"

namespace stiffrt::core::cli {

ModelTerms compute_model_terms(const RobotModel& model, const JointVector& q) {
  Workspace ws(model);
  forward_kinematics(model, q, ws);
  task_jacobian(model, ws);
  mass_matrix(model, q, ws);
  gravity_torque(model, q, ws);
  ModelTerms t;
  t.p_m = ws.X_W_tool.translation();
  t.R = ws.X_W_tool.linear();
  t.J = ws.J;
  t.M = ws.M;
  t.g_Nm = ws.g;
  return t;
}

std::vector<std::string> jacobian_row_names(TaskSpace task) {
  switch (task) {
    case TaskSpace::kPlanarXY:
      return {"x", "y"};
    case TaskSpace::kPosition3D:
      return {"x", "y", "z"};
    case TaskSpace::kPose6D:
      return {"vx", "vy", "vz", "wx", "wy", "wz"};
  }
  return {};
}

nlohmann::json model_json(const RobotModel& model, const JointVector& q, const ModelTerms& terms,
                          const std::string& config) {
  nlohmann::json out;
  out["command"] = "model";
  out["config"] = config;
  out["model"] = model.name;
  out["dof"] = model.dof();
  out["task"] = task_name(model.task);
  out["q_rad"] = to_json(q);
  out["pose"]["p_m"] = to_json(terms.p_m);
  out["pose"]["R"] = to_json(terms.R);
  if (model.task == TaskSpace::kPlanarXY) out["pose"]["xy_m"] = to_json(terms.p_m.head<2>());
  out["jacobian_rows"] = jacobian_row_names(model.task);
  out["jacobian"] = to_json(terms.J);
  out["mass_matrix"] = to_json(terms.M);
  out["gravity_Nm"] = to_json(terms.g_Nm);
  out["torque_limits_Nm"] = to_json(model.torque_limits());
  return out;
}

RegionReport compute_region(const RobotModel& model, const RegionRequest& in) {
  RegionReport r;
  const int m = model.task_dim();
  r.planar = m == 2;
  r.options.step_m = in.step_m;
  r.options.resolution = in.resolution;

  Workspace ws(model);
  forward_kinematics(model, in.q0, ws);
  task_jacobian(model, ws);
  const JointVector limits = model.torque_limits();
  const JointVector w = torque_scaling(limits);

  // Along the direction.
  r.ray = sfr_march(model, in.q0, in.Kc, in.direction, r.options);
  sfp_extent(ws.J, in.Kc, w, in.direction, r.sfp_extent_m, r.sfp_joint);
  SfeWorkspace sws(model.dof(), m);
  sfe_axes(ws.J, in.Kc, w, sws, r.axes);
  sfe_sigma(sws.A, in.direction, r.sigma_m);  // eq. (8)

  // Whole regions: planar (2-D), or the translational 3-D part.
  const std::vector<int> trans = {0, 1, 2};
  r.region = r.planar ? sfr_region_plane(model, in.q0, in.Kc, in.directions, {0, 1}, r.options)
                      : sfr_region_3d(model, in.q0, in.Kc, in.directions, trans, r.options);
  r.sfp = r.planar || m == 3 ? sfp_polytope(ws.J, in.Kc, limits) : sfp_polytope(ws.J, in.Kc, limits, trans);
  const Eigen::Vector3d p = ws.X_W_tool.translation();
  r.x0_m = r.planar ? TaskVector(p.head<2>()) : TaskVector(p);
  return r;
}

nlohmann::json region_json(const RobotModel& model, const RegionRequest& in, const RegionReport& r,
                           const std::string& config, const std::string& pose_name) {
  const char* measure_key = r.planar ? "area_m2" : "volume_m3";
  const int sat = r.ray.saturating_joint >= 0 ? r.ray.saturating_joint + 1 : 0;
  nlohmann::json out;
  out["command"] = "region";
  out["config"] = config;
  out["model"] = model.name;
  out["task"] = task_name(model.task);
  if (!pose_name.empty()) out["pose"] = pose_name;
  out["q_rad"] = to_json(in.q0);
  out["x0_m"] = to_json(r.x0_m);
  out["Kc_N_per_m"] = to_json(in.Kc);
  out["direction"] = to_json(in.direction);
  out["resolution"] = to_string(in.resolution);
  out["step_m"] = r.options.step_m;
  out["extent_m"] = {{"sfr", r.ray.extent_m}, {"sfp", r.sfp_extent_m}, {"sfe", r.sigma_m}};
  out["saturating_joint"] = sat;  // 1-based; 0: none within the march range
  out["sfr_status"] = to_string(r.ray.status);
  out["sfp_limiting_joint"] = r.sfp_joint + 1;
  out["sfe"] = {{"semi_axes_m", to_json(r.axes.semi_axes_m)}, {"axes", to_json(r.axes.axes)}};
  out["sfr"] = {{measure_key, r.region.measure},
                {"min_extent_m", r.region.min_extent_m},
                {"max_extent_m", r.region.max_extent_m},
                {"directions", static_cast<int>(r.region.rays.size())}};
  if (r.region.min_ray >= 0) out["sfr"]["min_direction"] = to_json(r.region.rays[r.region.min_ray].direction);
  if (r.region.max_ray >= 0) out["sfr"]["max_direction"] = to_json(r.region.rays[r.region.max_ray].direction);
  out["sfp"] = {{measure_key, r.sfp.measure}, {"vertices", static_cast<int>(r.sfp.vertices.size())}};
  return out;
}

void check_redundant(const RobotModel& model) {
  const int m = model.task_dim();
  if (model.dof() <= m) {
    throw UsageError("optimize needs a redundant arm: " + model.name + " has " + std::to_string(model.dof()) +
                     " joints for a task of dimension " + std::to_string(m) + " (no nullspace)");
  }
}

OptimizeReport compute_optimize(const RobotModel& model, const OptimizeRequest& in) {
  check_redundant(model);
  OptimizeReport r;
  r.options.max_iterations = in.max_iterations;
  SigmaCost cost;
  cost.count = 1;
  cost.directions[0] = in.direction;
  cost.weights[0] = 1.0;
  r.result = optimize_nullspace(model, in.q0, in.Kc, cost, r.options);
  r.sfr_options.resolution = in.resolution;
  r.before = sfr_march(model, r.result.q_initial, in.Kc, in.direction, r.sfr_options);
  r.after = sfr_march(model, r.result.q_final, in.Kc, in.direction, r.sfr_options);
  return r;
}

nlohmann::json optimize_json(const RobotModel& model, const OptimizeRequest& in, const OptimizeReport& r,
                             const std::string& config, const std::string& pose_name) {
  const NullspaceOptimizerResult& res = r.result;
  nlohmann::json out;
  out["command"] = "optimize";
  out["config"] = config;
  out["model"] = model.name;
  if (!pose_name.empty()) out["pose"] = pose_name;
  out["direction"] = to_json(in.direction);
  out["resolution"] = to_string(in.resolution);
  out["nullspace_metric"] = to_string(r.options.metric);
  out["q_initial_rad"] = to_json(res.q_initial);
  out["q_final_rad"] = to_json(res.q_final);
  out["sigma_initial_m"] = res.sigma_initial_m;
  out["sigma_final_m"] = res.sigma_final_m;
  out["V_initial_m2"] = res.V_initial_m2;
  out["V_final_m2"] = res.V_final_m2;
  out["sfr_extent_initial_m"] = r.before.extent_m;
  out["sfr_extent_final_m"] = r.after.extent_m;
  out["saturating_joint_initial"] = r.before.saturating_joint + 1;
  out["saturating_joint_final"] = r.after.saturating_joint + 1;
  out["ee_drift_m"] = res.ee_drift_m;
  out["iterations"] = res.iterations;
  out["converged"] = res.converged;
  return out;
}

void check_stiffness_input(const TaskMatrix& K, int m, const std::string& what) {
  if (K.rows() != m || K.cols() != m) {
    throw UsageError(what + ": Kc is " + std::to_string(K.rows()) + "x" + std::to_string(K.cols()) +
                     ", the task space needs " + std::to_string(m) + "x" + std::to_string(m));
  }
  const FeasibilityStatus s = check_stiffness(K);
  if (s != FeasibilityStatus::kOk) {
    std::ostringstream os;
    os << what << ": Kc must be symmetric positive definite (" << to_string(s) << "), got [";
    for (int r = 0; r < m; ++r) {
      os << (r ? "; " : "");
      for (int c = 0; c < m; ++c) os << (c ? ", " : "") << K(r, c);
    }
    os << "] N/m";
    throw UsageError(os.str());
  }
}

TaskVector checked_direction(const std::vector<double>& dir, const RobotModel& model, const std::string& what) {
  const int m = model.task_dim();
  const int k = static_cast<int>(dir.size());
  const bool ok = k == m || (m == 6 && k == 3);
  if (!ok) {
    throw UsageError(what + ": got " + std::to_string(k) + " components, the task space (" + task_name(model.task) +
                     ") needs " + std::to_string(m) + (m == 6 ? " (or 3: translation)" : ""));
  }
  TaskVector d = TaskVector::Zero(m);
  for (int i = 0; i < k; ++i) d[i] = dir[i];
  const double norm = d.norm();
  if (!(norm > 1e-12) || !std::isfinite(norm)) {
    throw UsageError(what + ": the direction has zero length (expected a non-zero vector)");
  }
  return d / norm;
}

void check_not_singular(const RobotModel& model, const JointVector& q) {
  // A singular pose has no finite SFE/SFP and no unique joint motion.
  const double smin = smallest_singular_value(model, q);
  if (!(smin > 1e-6)) {
    std::ostringstream os;
    os << "the pose is singular: the task Jacobian loses rank at q0 (smallest singular value " << smin
       << ", expected > 1e-6); choose a pose away from the singularity";
    throw UsageError(os.str());
  }
}

void check_direction_count(double v, const std::string& what, const std::string& text) {
  if (v != std::floor(v) || v < 8 || v > 100000) {
    throw UsageError(what + ": expected one whole number from 8 to 100000, got '" + text + "'");
  }
}

void check_step(double v, const std::string& what, const std::string& text) {
  if (!(v > 0.0) || v > 0.1) {
    throw UsageError(what + ": expected one step in metres, 0 < step <= 0.1, got '" + text + "'");
  }
}

void check_iterations(double v, const std::string& what, const std::string& text) {
  if (v != std::floor(v) || v < 1 || v > 100000) {
    throw UsageError(what + ": expected one whole number from 1 to 100000, got '" + text + "'");
  }
}

}  // namespace stiffrt::core::cli
