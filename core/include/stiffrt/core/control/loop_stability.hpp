#pragma once
// Whether the loop can hold a stiffness: the discrete-time stability of the
// stiffness law at the loop's tick, with the latency the loop has.
//
// Linearised at a pose, the arm under the law is
//   M δq̈ = −K_q δq − D_q δq̇,
//   K_q = Jᵀ Kc J − ∂(Jᵀ f)/∂q     eq. (2)/(3): the spring and its load term, f = Kc e
//   D_q = Jᵀ D J                   the Cartesian damping of the Controller,
//                                  D_ii = 2ζ √(Kc_ii Λ_ii), Λ = (J M⁻¹ Jᵀ)⁻¹
// Per mode of K_q φ = ω² M φ (φᵀ M φ = 1) that is a unit mass with the gains
// ω² and c = φᵀ D_q φ. The loop samples it: the torque of tick k is computed
// from feedback sampled delay_ticks earlier (a drive's reply is read in the
// tick after the command that asked for it), held for one tick, and reaches
// the joint through the drive's first-order torque lag τa. In tick units
// (α = ω²T², β = cT, r = τa/T) the modal loop has the state
// [x, v, τ, y₁ … y_d] and the exact zero-order-hold step
//   τ' = e τ + (1 − e) u,  v' = v + g₁ τ + (1 − g₁) u,
//   x' = x + v + g₂ τ + (½ − g₂) u,
//   y₁' = α x + β v,  yⱼ₊₁' = yⱼ,  u = −y_d,
// e = exp(−1/r), g₁ = r (1 − e), g₂ = r (1 − g₁) (r = 0: e = g₁ = g₂ = 0).
// It is stable when every root of its characteristic polynomial lies inside
// the unit circle: the Schur–Cohn–Jury test, a finite test on the
// coefficients. For r = 0 and one tick of delay the polynomial is
//   z³ − 2z² + (1 + α/2 + β) z + (α/2 − β)
// and the region is α > 0, |α/2 − β| < 1, 1 − (α/2 − β)² > |β − 1 − 3α/2|:
// an undamped spring (β = 0) is never stable behind a delay, and too much
// damping is not either.
//
// The decoupling into modes is exact when D_q is a combination of M and K_q
// and close otherwise; tests/core/loop_stability_test.cpp compares it with
// the eigenvalues of the full discrete closed loop.
//
// The critical scale s*: Kc·s is stable for every s < s* (the damping grows
// with √s when it comes from a damping ratio). A stiffness is accepted with
// a margin μ ≥ 1 when s* ≥ μ: then Kc·μ would still be stable, which covers
// the model's errors and the pose moving away from where it was checked.
#include <limits>

#include "stiffrt/core/control/controller.hpp"
#include "stiffrt/core/control/controller_config.hpp"
#include "stiffrt/core/feasibility/feasibility_status.hpp"
#include "stiffrt/core/model/robot_model.hpp"
#include "stiffrt/core/model/types.hpp"
#include "stiffrt/core/model/workspace.hpp"

namespace stiffrt::core {

inline constexpr int kMaxLoopDelayTicks = 4;
// The drive lag a check accepts, in ticks (the discrete step stays accurate).
inline constexpr double kMaxDriveLagTicks = 100.0;

struct LoopTiming {
  double period_s = 1e-3;    // T, the tick
  int delay_ticks = 1;       // 0..kMaxLoopDelayTicks: feedback age when its torque starts
  double drive_lag_s = 0.0;  // τa, the drives' first-order torque time constant
};

// The modal loop above with α = ω²T² ≥ 0 and β = cT ≥ 0: true when it is
// stable (all roots strictly inside the unit circle). No heap, no throw.
bool modal_loop_stable(double alpha, double beta, const LoopTiming& timing) noexcept;

struct LoopStability {
  FeasibilityStatus status = FeasibilityStatus::kOk;  // kNonFinite, kSingular (M or J M⁻¹ Jᵀ), kNotPositiveDefinite (K_q)
  // s*: stable for Kc·s, s < s*; +inf when still stable at kMaxCheckedScale.
  double critical_scale = std::numeric_limits<double>::infinity();
  int mode = -1;               // the mode that sets s* (0-based, ascending ω)
  double omega_rad_s = 0.0;    // its ω at the given Kc
  double damping_ratio = 0.0;  // its ζ = c / (2ω)
  bool holds(double margin) const noexcept { return status == FeasibilityStatus::kOk && critical_scale >= margin; }
};

inline constexpr double kMinCheckedScale = 1e-4;
inline constexpr double kMaxCheckedScale = 1e4;

// Per mode of (K_q, M) with the damping D_q: the critical scale. The damping
// scales with √s when damping_scales_with_root, else it stays. Modes with
// |ω²| ≤ 1e-3 ω²max are the arm's self-motion (no spring along them; the
// load term moves them a little either way, the nullspace terms hold them)
// and are skipped; a larger negative ω² (the load term outweighs the spring)
// is kNotPositiveDefinite with s* = 0. No heap, no throw.
LoopStability modal_stability(const JointMatrix& M, const JointMatrix& K_q, const JointMatrix& D_q,
                              const LoopTiming& timing, bool damping_scales_with_root) noexcept;

// The law's linearised gains at a pose, as Controller applies them.
struct LawGains {
  JointMatrix M;    // n x n, M(q)
  JointMatrix K_q;  // n x n, symmetric part of Jᵀ Kc J − ∂(Jᵀ f)/∂q
  JointMatrix D_q;  // n x n, Jᵀ D J
  FeasibilityStatus status = FeasibilityStatus::kOk;
};

// The check for one model and controller configuration: its workspace is
// sized once here (start-up), evaluate() then never allocates or throws.
class StiffnessStability {
 public:
  StiffnessStability(const RobotModel& model, const ControllerConfig& config, const LoopTiming& timing);

  // Kc at the pose q with the equilibrium x0 (the load term uses f = Kc e).
  const LoopStability& evaluate(const JointVector& q, const EquilibriumPose& x0, const TaskMatrix& Kc) noexcept;
  // The same with x0 at q itself (e = 0: no load term), as entering active
  // captures it.
  const LoopStability& evaluate_at_rest(const JointVector& q, const TaskMatrix& Kc) noexcept;
  const LawGains& gains() const noexcept { return gains_; }
  const LoopTiming& timing() const noexcept { return timing_; }

 private:
  // x0 == nullptr: at rest at q.
  void law_gains(const JointVector& q, const EquilibriumPose* x0, const TaskMatrix& Kc) noexcept;
  const LoopStability& run(const JointVector& q, const EquilibriumPose* x0, const TaskMatrix& Kc) noexcept;

  RobotModel model_;
  TaskMatrix fixed_damping_;  // config.damping (empty: from the ratio)
  double damping_ratio_;
  LoopTiming timing_;
  Workspace ws_;
  LawGains gains_;
  LoopStability result_;
  TaskVector e_, f_;
  TaskMatrix D_, A_;
  JointTaskMatrix MinvJt_;
};

}  // namespace stiffrt::core
