#include "stiffrt/core/control/nullspace_optimizer.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "stiffrt/core/model/dynamics.hpp"
#include "stiffrt/core/model/kinematics.hpp"
#include "stiffrt/core/feasibility/sfe.hpp"
#include "stiffrt/core/model/workspace.hpp"

namespace stiffrt::core {

namespace {

[[noreturn]] void bad(const std::string& what) { throw std::invalid_argument("nullspace optimisation: " + what); }

// Task error of the pose in ws from the held pose (x0, R0): translation and,
// for 6-D tasks, the rotation vector of R0 Rᵀ.
TaskVector hold_error(const RobotModel& model, const Workspace& ws, const TaskVector& x0, const Eigen::Matrix3d& R0) {
  TaskVector e(model.task_dim());
  if (model.task == TaskSpace::kPose6D) {
    e.head<3>() = x0.head<3>() - ws.x.head<3>();
    const Eigen::AngleAxisd err(R0 * ws.X_W_tool.linear().transpose());
    e.tail<3>() = err.angle() * err.axis();
  } else {
    e = x0 - ws.x;
  }
  return e;
}

// Newton steps on FK back onto the held pose (δq = J⁺ e).
void hold(const RobotModel& model, JointVector& q, const TaskVector& x0, const Eigen::Matrix3d& R0,
          const NullspaceOptimizerOptions& o, Workspace& ws) {
  for (int k = 0; k < o.newton_iterations; ++k) {
    forward_kinematics(model, q, ws);
    const TaskVector e = hold_error(model, ws, x0, R0);
    if (e.norm() < o.task_tolerance) return;
    task_jacobian(model, ws);
    const TaskMatrix JJt = ws.J * ws.J.transpose();
    q += ws.J.transpose() * Eigen::LLT<TaskMatrix>(JJt).solve(e);
  }
}

bool within_joint_limits(const RobotModel& model, const JointVector& q) {
  for (int i = 0; i < model.dof(); ++i) {
    if (!(q[i] >= model.joints[i].limits.position_min && q[i] <= model.joints[i].limits.position_max)) return false;
  }
  return true;
}

double sigma_along(const RobotModel& model, const JointVector& q, const TaskMatrix& Kc, const JointVector& w,
                   const TaskVector& d, Workspace& ws) {
  forward_kinematics(model, q, ws);
  task_jacobian(model, ws);
  TaskMatrix A;
  sfe_matrix(ws.J, Kc, w, A);
  double s = 0.0;
  sfe_sigma(A, d, s);
  return s;
}

void check_inputs(const RobotModel& model, const JointVector& q0, const TaskMatrix& Kc, const SigmaCost& cost,
                  const NullspaceOptimizerOptions& o) {
  const int n = model.dof();
  const int m = model.task_dim();
  if (q0.size() != n) bad("pose has " + std::to_string(q0.size()) + " joint angles; the model has " + std::to_string(n));
  if (!q0.allFinite()) bad("pose has NaN or inf entries");
  if (n <= m) bad("the arm has " + std::to_string(n) + " joints for a task of dimension " + std::to_string(m) + "; no redundancy to optimise");
  if (Kc.rows() != m || Kc.cols() != m) bad("stiffness must be " + std::to_string(m) + "x" + std::to_string(m));
  const FeasibilityStatus ks = check_stiffness(Kc);
  if (ks != FeasibilityStatus::kOk) bad(std::string("stiffness: ") + to_string(ks));
  if (cost.count < 1 || cost.count > kMaxCostTerms) bad("cost needs 1.." + std::to_string(kMaxCostTerms) + " directions");
  for (int i = 0; i < cost.count; ++i) {
    if (cost.directions[i].size() != m || !cost.directions[i].allFinite() || !(cost.directions[i].norm() > 1e-12)) {
      bad("cost direction " + std::to_string(i + 1) + " must have " + std::to_string(m) + " finite entries and non-zero length");
    }
  }
  if (!(o.max_step_rad > 0.0) || o.max_iterations < 0) bad("max_step must be > 0 and max_iterations >= 0");
}

// The climb: what stays fixed over it and the point reached so far.
struct Climb {
  const RobotModel& model;
  const TaskMatrix& Kc;
  const SigmaCost& cost;
  const NullspaceOptimizerOptions& o;
  JointVector w;         // torque scaling of the SFE
  Workspace ws;          // ws.J is at q after every step (sigma_cost_gradient ran last)
  NullspaceWorkspace nws;
  TaskVector x0;         // the held pose
  Eigen::Matrix3d R0;
  JointVector q;
  double V = 0.0;
  JointVector grad;

  // The ascent direction at q, projected on the nullspace; false when the
  // dynamically consistent projector is undefined there.
  bool ascent_direction(JointVector& dir) {
    if (o.metric == RedundancyResolution::kMoorePenrose) {
      const TaskMatrix JJt = ws.J * ws.J.transpose();
      dir = grad - ws.J.transpose() * Eigen::LLT<TaskMatrix>(JJt).solve(ws.J * grad);  // (I − J⁺J) ∂V/∂q
      return true;
    }
    const TaskJacobian J = ws.J;
    mass_matrix(model, q, ws);
    JointMatrix N;
    if (nullspace_projector(J, ws.M, nws, N) != FeasibilityStatus::kOk) return false;
    dir = nws.M_llt.solve(N * grad);  // M⁻¹ (I − Jᵀ J̃ᵀ) ∂V/∂q, eq. (10)
    return true;
  }

  // Backtracking line search along dir from the largest step: the first
  // step, held on the pose, that raises V is taken. Sets converged when V
  // grew by less than the tolerance; false when no step raised V.
  bool line_search(const JointVector& dir, double dmax, bool& converged) {
    double alpha = o.max_step_rad / dmax;
    bool accepted = false;
    for (int tries = 0; tries < 30 && !accepted; ++tries, alpha *= 0.5) {
      JointVector q_try = q + alpha * dir;
      hold(model, q_try, x0, R0, o, ws);
      if (o.respect_joint_limits && !within_joint_limits(model, q_try)) continue;
      double V_try = 0.0;
      JointVector g_try;
      if (sigma_cost_gradient(model, q_try, Kc, w, cost, ws, V_try, g_try) != FeasibilityStatus::kOk) continue;
      if (V_try > V) {
        accepted = true;
        const double gain = (V_try - V) / V;
        q = q_try;
        V = V_try;
        grad = g_try;
        if (gain < o.relative_improvement_tolerance) converged = true;
      }
    }
    return accepted;
  }
};

}  // namespace

NullspaceOptimizerResult optimize_nullspace(const RobotModel& model, const JointVector& q0, const TaskMatrix& Kc,
                                            const SigmaCost& cost, const NullspaceOptimizerOptions& o) {
  check_inputs(model, q0, Kc, cost, o);
  const int n = model.dof();
  Climb c{model, Kc, cost, o, torque_scaling(model.torque_limits()), Workspace(model), NullspaceWorkspace(n, model.task_dim()),
          TaskVector(), Eigen::Matrix3d(), q0, 0.0, JointVector()};
  forward_kinematics(model, q0, c.ws);
  c.x0 = c.ws.x;
  c.R0 = c.ws.X_W_tool.linear();

  NullspaceOptimizerResult r;
  r.q_initial = q0;
  if (sigma_cost_gradient(model, c.q, Kc, c.w, cost, c.ws, c.V, c.grad) != FeasibilityStatus::kOk) {
    bad("the cost is undefined at the start pose (singular or unbounded σ)");
  }
  r.V_initial_m2 = c.V;
  for (r.iterations = 0; r.iterations < o.max_iterations; ++r.iterations) {
    JointVector dir(n);
    if (!c.ascent_direction(dir)) break;
    const double dmax = dir.cwiseAbs().maxCoeff();
    if (!(dmax > 0.0) || dmax * o.max_step_rad < o.gradient_tolerance * c.V) {
      r.converged = true;
      break;
    }
    if (!c.line_search(dir, dmax, r.converged)) {
      r.converged = true;
      // restore ws.J at q for consistency
      sigma_cost_gradient(model, c.q, Kc, c.w, cost, c.ws, c.V, c.grad);
      break;
    }
    if (r.converged) break;
  }
  r.q_final = c.q;
  r.V_final_m2 = c.V;
  r.sigma_initial_m = sigma_along(model, q0, Kc, c.w, cost.directions[0], c.ws);
  r.sigma_final_m = sigma_along(model, c.q, Kc, c.w, cost.directions[0], c.ws);
  forward_kinematics(model, c.q, c.ws);
  r.ee_drift_m = hold_error(model, c.ws, c.x0, c.R0).norm();
  return r;
}

}  // namespace stiffrt::core
