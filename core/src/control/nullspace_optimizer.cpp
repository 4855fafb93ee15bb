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

}  // namespace

NullspaceOptimizerResult optimize_nullspace(const RobotModel& model, const JointVector& q0, const TaskMatrix& Kc,
                                            const SigmaCost& cost, const NullspaceOptimizerOptions& o) {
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

  const JointVector w = torque_scaling(model.torque_limits());
  Workspace ws(model);
  NullspaceWorkspace nws(n, m);
  forward_kinematics(model, q0, ws);
  const TaskVector x0 = ws.x;
  const Eigen::Matrix3d R0 = ws.X_W_tool.linear();

  NullspaceOptimizerResult r;
  r.q_initial = q0;
  JointVector q = q0;
  double V = 0.0;
  JointVector grad;
  if (sigma_cost_gradient(model, q, Kc, w, cost, ws, V, grad) != FeasibilityStatus::kOk) {
    bad("the cost is undefined at the start pose (singular or unbounded σ)");
  }
  r.V_initial_m2 = V;
  for (r.iterations = 0; r.iterations < o.max_iterations; ++r.iterations) {
    // ws.J is at q (sigma_cost_gradient ran last).
    JointVector dir(n);
    if (o.metric == RedundancyResolution::kMoorePenrose) {
      const TaskMatrix JJt = ws.J * ws.J.transpose();
      dir = grad - ws.J.transpose() * Eigen::LLT<TaskMatrix>(JJt).solve(ws.J * grad);  // (I − J⁺J) ∂V/∂q
    } else {
      const TaskJacobian J = ws.J;
      mass_matrix(model, q, ws);
      JointMatrix N;
      if (nullspace_projector(J, ws.M, nws, N) != FeasibilityStatus::kOk) break;
      dir = nws.M_llt.solve(N * grad);  // M⁻¹ (I − Jᵀ J̃ᵀ) ∂V/∂q, eq. (10)
    }
    const double dmax = dir.cwiseAbs().maxCoeff();
    if (!(dmax > 0.0) || dmax * o.max_step_rad < o.gradient_tolerance * V) {
      r.converged = true;
      break;
    }
    double alpha = o.max_step_rad / dmax;
    bool accepted = false;
    for (int tries = 0; tries < 30 && !accepted; ++tries, alpha *= 0.5) {
      JointVector q_try = q + alpha * dir;
      hold(model, q_try, x0, R0, o, ws);
      double V_try = 0.0;
      JointVector g_try;
      if (sigma_cost_gradient(model, q_try, Kc, w, cost, ws, V_try, g_try) != FeasibilityStatus::kOk) continue;
      if (V_try > V) {
        accepted = true;
        const double gain = (V_try - V) / V;
        q = q_try;
        V = V_try;
        grad = g_try;
        if (gain < o.relative_improvement_tolerance) r.converged = true;
      }
    }
    if (!accepted) {
      r.converged = true;
      // restore ws.J at q for consistency
      sigma_cost_gradient(model, q, Kc, w, cost, ws, V, grad);
      break;
    }
    if (r.converged) break;
  }
  r.q_final = q;
  r.V_final_m2 = V;
  r.sigma_initial_m = sigma_along(model, q0, Kc, w, cost.directions[0], ws);
  r.sigma_final_m = sigma_along(model, q, Kc, w, cost.directions[0], ws);
  forward_kinematics(model, q, ws);
  r.ee_drift_m = hold_error(model, ws, x0, R0).norm();
  return r;
}

}  // namespace stiffrt::core
