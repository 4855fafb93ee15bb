// The model-level cost of eq. (9); split from nullspace.cpp so that the
// matrix-level functions do not pull in the kinematics.
#include "stiffrt/core/model/kinematics.hpp"
#include "stiffrt/core/control/nullspace.hpp"

namespace stiffrt::core {

FeasibilityStatus sigma_cost_gradient(const RobotModel& model, const JointVector& q, const TaskMatrix& Kc,
                                      const JointVector& w_tau, const SigmaCost& cost, Workspace& ws,
                                      double& V_m2, JointVector& grad) {
  const int n = model.dof();
  V_m2 = 0.0;
  grad.setZero(n);
  if (q.size() != n || ws.n != n || Kc.rows() != ws.m || cost.count < 0 || cost.count > kMaxCostTerms) {
    return FeasibilityStatus::kSizeMismatch;
  }
  if (!q.allFinite()) return FeasibilityStatus::kNonFinite;
  forward_kinematics(model, q, ws);
  task_jacobian(model, ws);
  JointVector g_term;
  TaskVector u;
  for (int i = 0; i < cost.count; ++i) {
    FeasibilityStatus st = sigma_gradient_force(Kc, cost.directions[i], u);
    if (st != FeasibilityStatus::kOk) {
      V_m2 = 0.0;
      grad.setZero(n);
      return st;
    }
    jacobian_transpose_force_derivative(model, u, ws);
    double s2 = 0.0;
    st = sigma_squared_gradient(ws.J, Kc, w_tau, cost.directions[i], ws.dJtf_dq, s2, g_term);
    if (st != FeasibilityStatus::kOk) {
      V_m2 = 0.0;
      grad.setZero(n);
      return st;
    }
    V_m2 += cost.weights[i] * s2;  // eq. (9)
    grad += cost.weights[i] * g_term;
  }
  return FeasibilityStatus::kOk;
}

}  // namespace stiffrt::core
