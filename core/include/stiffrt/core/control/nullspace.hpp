#pragma once
// Nullspace redundancy resolution, eq. (9)–(11).
//  - V(q) = Σ wᵢ σᵢ²(q), σᵢ the SFE extent (eq. 8) along task direction dᵢ
//    (typically the one disturbance direction), eq. (9);
//  - ∂V/∂q analytically: with uᵢ = Kc dᵢ (dᵢ unit) and vᵢ = Wτ² Jᵀ uᵢ,
//      ∂(dᵢᵀ A dᵢ)/∂q = 2 [∂(Jᵀ uᵢ)/∂q]ᵀ vᵢ,   ∂σᵢ²/∂q = −σᵢ⁴ ∂(dᵢᵀ A dᵢ)/∂q,
//    where ∂(Jᵀ u)/∂q (u constant) is exactly jacobian_transpose_force_derivative;
//  - the dynamically consistent projector, eq. (10)–(11):
//      J̃ = M⁻¹ Jᵀ (J M⁻¹ Jᵀ)⁻¹   (n x m),
//      N = I − Jᵀ J̃ᵀ            (n x n), δτN = N ∂V/∂q.
//    N maps any joint torque to one that produces no end-effector
//    acceleration: J M⁻¹ N = 0.
// Per-tick capable: nothing here allocates, throws, locks or prints once the
// workspaces are built.
#include <array>

#include <Eigen/Cholesky>

#include "stiffrt/core/feasibility/feasibility_status.hpp"
#include "stiffrt/core/model/robot_model.hpp"
#include "stiffrt/core/model/types.hpp"
#include "stiffrt/core/model/workspace.hpp"

namespace stiffrt::core {

inline constexpr int kMaxCostTerms = 6;

// The terms of eq. (9): `count` task directions (need not be unit) and weights.
struct SigmaCost {
  int count = 0;
  std::array<TaskVector, kMaxCostTerms> directions{};
  std::array<double, kMaxCostTerms> weights{};
};

// Scratch for the projector; build once for n joints, m task rows.
struct NullspaceWorkspace {
  NullspaceWorkspace(int n, int m);
  Eigen::LLT<JointMatrix> M_llt;        // n x n
  JointTaskMatrix Minv_Jt;              // n x m: M⁻¹ Jᵀ
  TaskMatrix Lambda_inv;                // m x m: J M⁻¹ Jᵀ
  Eigen::LLT<TaskMatrix> Lambda_inv_llt;
  TaskMatrix Lambda;                    // m x m: Λ = (J M⁻¹ Jᵀ)⁻¹
  JointTaskMatrix J_tilde;              // n x m: eq. (11)
};

// J̃ of eq. (11) into ws.J_tilde (and M⁻¹ Jᵀ, J M⁻¹ Jᵀ, its factor and Λ
// into the other fields). kNotPositiveDefinite if M is not SPD,
// kSingular if J M⁻¹ Jᵀ is (J loses rank); ws.J_tilde is then zero.
FeasibilityStatus dynamically_consistent_inverse(const TaskJacobian& J, const JointMatrix& M,
                                                 NullspaceWorkspace& ws);

// N = I − Jᵀ J̃ᵀ of eq. (10) (also fills ws.J_tilde). On error N = 0 (a safe
// reaction: no nullspace torque) and the status says why.
FeasibilityStatus nullspace_projector(const TaskJacobian& J, const JointMatrix& M, NullspaceWorkspace& ws,
                                      JointMatrix& N);

// σ² along one direction and its gradient ∂σ²/∂q from a given
// dJtu_dq = ∂(Jᵀ u)/∂q with u = Kc d/‖d‖ (n x n). Matrix-level building block
// of sigma_cost_gradient; also usable with any Jacobian source.
// kUnbounded (sigma_sq = +inf, grad = 0) if dᵀ A d ≤ 0.
FeasibilityStatus sigma_squared_gradient(const TaskJacobian& J, const TaskMatrix& Kc, const JointVector& w_tau,
                                         const TaskVector& direction, const JointMatrix& dJtu_dq,
                                         double& sigma_sq_m2, JointVector& grad);

// Force u = Kc d/‖d‖ whose ∂(Jᵀ u)/∂q the gradient needs (to call
// jacobian_transpose_force_derivative with). kZeroDirection for d ≈ 0.
FeasibilityStatus sigma_gradient_force(const TaskMatrix& Kc, const TaskVector& direction, TaskVector& u);

// V of eq. (9) and ∂V/∂q for the model at q. Calls forward_kinematics,
// task_jacobian and jacobian_transpose_force_derivative (once per term) on
// `ws`, so ws.dJtf_dq is overwritten. V and grad are 0 on error.
FeasibilityStatus sigma_cost_gradient(const RobotModel& model, const JointVector& q, const TaskMatrix& Kc,
                                      const JointVector& w_tau, const SigmaCost& cost, Workspace& ws,
                                      double& V_m2, JointVector& grad);

}  // namespace stiffrt::core
