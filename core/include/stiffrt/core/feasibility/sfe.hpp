#pragma once
// Stiffness feasibility ellipsoid (SFE), eq. (4)–(5) and (7)–(8):
//   δxᵀ A δx ≤ 1,  A = Kc J Wτ² Jᵀ Kc  (m x m, symmetric positive semi-definite),
// the set of displacements whose stiffness torque Jᵀ Kc δx stays inside the
// unit ball of scaled torques τ̂ = Wτ τ, Wτ = diag(1/τlim,i). Works unchanged
// for redundant arms (n > m). Per-tick capable: nothing here allocates,
// throws, locks or prints once the SfeWorkspace is built.
#include <Eigen/Eigenvalues>

#include "stiffrt/core/feasibility/feasibility_status.hpp"
#include "stiffrt/core/model/types.hpp"

namespace stiffrt::core {

// Scratch for sfe_axes(); build once (start-up) for n joints, m task rows.
struct SfeWorkspace {
  SfeWorkspace(int n, int m);
  TaskJacobian KJW;  // m x n: Kc J Wτ
  TaskMatrix A;      // m x m: eq. (5)
  Eigen::SelfAdjointEigenSolver<TaskMatrix> eig;  // m x m
  // sfe_axes_tracking: the previous call's axes (m x m) as the warm start,
  // whether they are valid, and calls since the last full decomposition.
  TaskMatrix V_warm;
  bool warm = false;
  int warm_calls = 0;
};

// Principal axes of the SFE, major first.
struct SfeAxes {
  TaskMatrix axes;         // m x m, column i = unit principal axis i
  TaskVector semi_axes_m;  // m, descending; 1/sqrt(eigenvalue i of A); +inf where
                           // the eigenvalue is ≤ 0 (J rank-deficient: unbounded axis)
  TaskVector eigenvalues;  // m, ascending eigenvalues of A (1/m²)
};

// Wτ diagonal, eq. (4): w_i = 1/τlim,i. Non-positive or non-finite limits
// give w_i = NaN, which every function below reports as kNonFinite.
JointVector torque_scaling(const JointVector& torque_limits_Nm);

// A = Kc J Wτ² Jᵀ Kc, eq. (5). J: m x n, Kc: m x m, w_tau: n (from torque_scaling).
// On size mismatch A is resized to 0 x 0 and kSizeMismatch returned.
FeasibilityStatus sfe_matrix(const TaskJacobian& J, const TaskMatrix& Kc, const JointVector& w_tau,
                             TaskMatrix& A);

// A, its principal axes and semi-axis lengths (eigen-decomposition of the m x m
// symmetric A instead of an SVD of Kc J Wτ: same axes, cheaper). ws.A holds A.
FeasibilityStatus sfe_axes(const TaskJacobian& J, const TaskMatrix& Kc, const JointVector& w_tau,
                           SfeWorkspace& ws, SfeAxes& out);

// As sfe_axes, for a per-tick caller whose A changes little from call to
// call: Jacobi sweeps warm-started from the previous call's axes (kept in
// ws), with the full decomposition on the first call, every 1024th call (so
// rounding in the carried basis cannot build up), and whenever the sweeps do
// not converge. Eigenvalues and semi-axes as sfe_axes to rounding, axes
// within 1e-9 sqrt(m − 1) rad of the exact ones (the sweeps stop once no
// rotation would turn them further; jacobi_eigen.cpp); an axis keeps its
// sign from call to call instead of following the solver's.
FeasibilityStatus sfe_axes_tracking(const TaskJacobian& J, const TaskMatrix& Kc, const JointVector& w_tau,
                                    SfeWorkspace& ws, SfeAxes& out);

// σ along a direction (need not be unit; it is normalised), eq. (8):
//   σ = (dᵀ A d)^(-1/2), d = δx/‖δx‖.
// Zero/NaN direction: sigma_m = 0 and kZeroDirection / kNonFinite.
// dᵀ A d ≤ 0 (direction in the kernel of Jᵀ Kc): sigma_m = +inf, kUnbounded.
FeasibilityStatus sfe_sigma(const TaskMatrix& A, const TaskVector& direction, double& sigma_m);

// Symmetric positive definite check for a stiffness matrix (allocation-free):
// kSizeMismatch unless square m x m, kNonFinite, kNotPositiveDefinite if not
// symmetric to 1e-9 relative or not positive definite.
FeasibilityStatus check_stiffness(const TaskMatrix& Kc);

}  // namespace stiffrt::core
