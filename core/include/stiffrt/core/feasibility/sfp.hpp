#pragma once
// Stiffness feasibility polytope (SFP): the linearised region
//   {δx : |Wτ Jᵀ(q0) Kc δx|∞ ≤ 1},
// and a fast predicted SFR margin for the controller. The functions in this
// header are per-tick capable (no allocation, throw, lock or print).
#include "stiffrt/core/feasibility/feasibility_status.hpp"
#include "stiffrt/core/model/types.hpp"

namespace stiffrt::core {

// Extent of the SFP along a direction (normalised here), closed form:
//   s = min_i 1/|(Wτ Jᵀ Kc d)_i|,
// and the 0-based joint that limits it. kUnbounded: extent +inf, joint −1.
// Zero/NaN direction: extent 0, joint −1, kZeroDirection / kNonFinite.
FeasibilityStatus sfp_extent(const TaskJacobian& J, const TaskMatrix& Kc, const JointVector& w_tau,
                             const TaskVector& direction, double& extent_m, int& limiting_joint);

// How much further (m) the end effector can be pushed along `direction` from
// the current state before the first joint torque reaches its limit, to first
// order in the current configuration:
//   dτ/ds = Jᵀ(q) Kc d + ∂(Jᵀ f)/∂q · dq/ds      (the rate of eq. (3)),
//   margin = min_i { (±τlim,i − τ_now,i)/(dτ/ds)_i  for the limit the joint moves toward }.
// The load term is included when dJtf_dq (n x n, ∂(Jᵀ f)/∂q at the current
// task force f) and dq_dx (n x m, the joint motion per task displacement,
// e.g. J⁻¹, J⁺ or J̃ of eq. (11)) are both non-null.
// With tau_now = Jᵀ Kc δx, d = δx/‖δx‖ and no load term, this equals
// sfp_extent(d) − ‖δx‖ (the SFP extent minus the current displacement).
struct SfrMargin {
  double margin_m = 0.0;  // ≥ 0; 0 when already at/over a limit; +inf if no limit is approached
  int joint = -1;         // 0-based joint that saturates first (−1: none)
};
FeasibilityStatus predicted_sfr_margin(const TaskJacobian& J, const TaskMatrix& Kc,
                                       const JointVector& torque_limits_Nm, const JointVector& tau_now_Nm,
                                       const TaskVector& direction, const JointMatrix* dJtf_dq,
                                       const JointTaskMatrix* dq_dx, SfrMargin& out);

// As predicted_sfr_margin, with the load term's joint motion given as the
// vector dq_ds = dq_dx · d/‖d‖ (n: joint motion per unit displacement along
// the direction) for a caller that has it without the n x m matrix (the SFR
// march keeps its resolution factored). Same statuses; the load term is
// included when dJtf_dq and dq_ds are both non-null.
FeasibilityStatus predicted_sfr_margin_for_motion(const TaskJacobian& J, const TaskMatrix& Kc,
                                                  const JointVector& torque_limits_Nm, const JointVector& tau_now_Nm,
                                                  const TaskVector& direction, const JointMatrix* dJtf_dq,
                                                  const JointVector* dq_ds, SfrMargin& out);

}  // namespace stiffrt::core
