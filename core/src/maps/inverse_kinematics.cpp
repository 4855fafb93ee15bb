// Damped least-squares inverse kinematics within the joint limits (see
// inverse_kinematics.hpp).
#include "stiffrt/core/maps/inverse_kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "stiffrt/core/model/kinematics.hpp"
#include "stiffrt/core/model/workspace.hpp"

namespace stiffrt::core {
namespace {

// The range a seed spreads over: the joint's limits, or ±π (revolute) /
// ±1 m (prismatic) where the model gives none.
void seed_range(const Joint& j, double& lo, double& hi) {
  const double open = j.type == JointType::kRevolute ? M_PI : 1.0;
  lo = std::max(j.limits.position_min, -open);
  hi = std::min(j.limits.position_max, open);
  if (!(lo < hi)) {
    lo = j.limits.position_min;
    hi = j.limits.position_max;
  }
}

double halton(int index, int base) {
  double f = 1.0, r = 0.0;
  for (int i = index; i > 0; i /= base) {
    f /= base;
    r += f * (i % base);
  }
  return r;
}

void clamp_to_limits(const RobotModel& model, JointVector& q) {
  for (int i = 0; i < model.dof(); ++i) {
    q[i] = std::clamp(q[i], model.joints[i].limits.position_min, model.joints[i].limits.position_max);
  }
}

TaskVector pose_error(const RobotModel& model, const Workspace& ws, const TaskTarget& target) {
  TaskVector e(model.task_dim());
  switch (model.task) {
    case TaskSpace::kPlanarXY:
      e = target.position_m.head<2>() - ws.x;
      break;
    case TaskSpace::kPosition3D:
      e = target.position_m - ws.x;
      break;
    case TaskSpace::kPose6D: {
      e.head<3>() = target.position_m - ws.x.head<3>();
      const Eigen::AngleAxisd err(target.rotation * ws.X_W_tool.linear().transpose());
      e.tail<3>() = err.angle() * err.axis();
      break;
    }
  }
  return e;
}

// One seed: returns ‖e‖ at the end; q is the last iterate.
double solve_from(const RobotModel& model, const TaskTarget& target, const InverseKinematicsOptions& o, JointVector& q,
                  Workspace& ws, int& iterations) {
  clamp_to_limits(model, q);
  forward_kinematics(model, q, ws);
  TaskVector e = pose_error(model, ws, target);
  double err = e.norm(), err_mark = err;
  int mark = 0;
  for (int k = 0; k < o.max_iterations && err > o.tolerance; ++k) {
    ++iterations;
    task_jacobian(model, ws);
    TaskMatrix G = ws.J * ws.J.transpose();
    G.diagonal().array() += err * err + o.damping;
    const TaskVector y = Eigen::LLT<TaskMatrix>(G).solve(e);
    JointVector dq = JointVector::Zero(model.dof());
    dq.noalias() = ws.J.transpose() * y;
    const double big = dq.cwiseAbs().maxCoeff();
    if (!(big < 1e300)) break;  // NaN / inf: give this seed up
    if (big > o.max_step_rad) dq *= o.max_step_rad / big;
    q += dq;
    clamp_to_limits(model, q);
    forward_kinematics(model, q, ws);
    e = pose_error(model, ws, target);
    err = e.norm();
    if (err < 0.5 * err_mark) {
      err_mark = err;
      mark = k;
    } else if (k - mark >= o.stall_iterations) {
      break;  // stuck (at a limit, or the target is out of reach)
    }
  }
  return err;
}

}  // namespace

TaskVector task_pose_error(const RobotModel& model, const JointVector& q, const TaskTarget& target) {
  Workspace ws(model);
  forward_kinematics(model, q, ws);
  return pose_error(model, ws, target);
}

InverseKinematicsResult inverse_kinematics(const RobotModel& model, const TaskTarget& target,
                                           const std::vector<JointVector>& seeds, const InverseKinematicsOptions& o) {
  if (seeds.empty()) throw std::invalid_argument("inverse kinematics: no seed posture given");
  if (!target.position_m.allFinite() || !target.rotation.allFinite()) {
    throw std::invalid_argument("inverse kinematics: the target has NaN or inf entries");
  }
  Workspace ws(model);
  InverseKinematicsResult best;
  best.error = std::numeric_limits<double>::infinity();
  for (std::size_t s = 0; s < seeds.size(); ++s) {
    if (seeds[s].size() != model.dof()) {
      throw std::invalid_argument("inverse kinematics: seed " + std::to_string(s + 1) + " has " +
                                  std::to_string(seeds[s].size()) + " joint values; the model has " +
                                  std::to_string(model.dof()));
    }
    JointVector q = seeds[s];
    const double err = solve_from(model, target, o, q, ws, best.iterations);
    if (err < best.error) {
      best.error = err;
      best.q = q;
    }
    if (err <= o.tolerance) {
      best.converged = true;
      best.seed = static_cast<int>(s);
      best.q = q;
      best.error = err;
      return best;
    }
  }
  return best;
}

std::vector<JointVector> spread_seeds(const RobotModel& model, int count) {
  static constexpr int kPrimes[kMaxDof] = {2, 3, 5, 7, 11, 13, 17, 19};
  const int n = model.dof();
  std::vector<JointVector> seeds;
  JointVector mid(n);
  for (int i = 0; i < n; ++i) {
    double lo = 0.0, hi = 0.0;
    seed_range(model.joints[i], lo, hi);
    mid[i] = 0.5 * (lo + hi);
  }
  seeds.push_back(mid);
  for (int k = 1; k <= count; ++k) {
    JointVector q(n);
    for (int i = 0; i < n; ++i) {
      double lo = 0.0, hi = 0.0;
      seed_range(model.joints[i], lo, hi);
      q[i] = lo + halton(k, kPrimes[i]) * (hi - lo);
    }
    seeds.push_back(q);
  }
  return seeds;
}

double joint_limit_margin(const RobotModel& model, const JointVector& q) {
  double margin = std::numeric_limits<double>::infinity();
  for (int i = 0; i < model.dof(); ++i) {
    const JointLimits& l = model.joints[i].limits;
    margin = std::min({margin, q[i] - l.position_min, l.position_max - q[i]});
  }
  return margin;
}

}  // namespace stiffrt::core
