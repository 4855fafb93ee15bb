#pragma once
// Whether the loop can hold a stiffness: the discrete-time stability of the
// stiffness law at the loop's tick, with the latency the loop has.
//
// Linearised at a pose, the arm under the law is
//   M δq̈ = −K_q δq − D_q δq̇,
//   K_q = Jᵀ Kc J − ∂(Jᵀ f)/∂q     eq. (2)/(3): the spring and its load term, f = Kc e
//   D_q = Jᵀ D J                   the Cartesian damping of the Controller,
//                                  D_ii = 2ζ √(Kc_ii Λ_ii), Λ = (J M⁻¹ Jᵀ)⁻¹
// where the gains are the controller's (its model's M in Λ), and the M the
// torque accelerates is the plant's: the links plus the drives' reflected
// rotor inertia on the diagonal (limits.drive_armature_kgm2; a gear of ratio
// N shows a rotor's J at the joint as N² J). Leaving the armature out
// under-estimates the inertia, so the check errs on the safe side.
//
// The loop samples that law: the torque of tick k is computed from feedback
// sampled delay_ticks earlier (a drive's reply is read in the tick after the
// command that asked for it), held for one tick, and reaches the joint
// through the drive's first-order torque lag τa. In tick units (w = T q̇,
// σ = T² M⁻¹ τ, K̃ = T² M⁻¹ K_q, D̃ = T M⁻¹ D_q, r = τa / T) the exact
// zero-order-hold step is
//   σ' = e σ + (1 − e) u,  w' = w + g₁ σ + (1 − g₁) u,
//   q' = q + w + g₂ σ + (½ − g₂) u,   u = −(K̃ q + D̃ w) of delay_ticks ago,
// e = exp(−1/r), g₁ = r (1 − e), g₂ = r (1 − g₁) (r = 0: σ is u itself).
// The state is [q, w, σ] and delay_ticks old copies of [q, w]; the loop is
// stable when every eigenvalue of that step lies inside the unit circle.
// tests/core/control/loop_stability_test.cpp builds the same loop from its
// continuous form by a matrix exponential and compares.
//
// Eigenvalues within kSlowModeRadius of z = 1 are left out: modes slower
// than 1 rad/s at 1 kHz. Those are a redundant arm's self-motion (no spring
// along it; the nullspace terms hold it) and the load term's slow drift; a
// sampled-loop instability is fast (ω T of order one).
//
// A stiffness is accepted with a margin μ ≥ 1 when the loop is stable both
// at Kc and at μ·Kc (the damping grows with √μ when it comes from a damping
// ratio): that covers the model's errors and the pose moving away from where
// it was checked. The critical scale s* (stable for Kc·s, s < s*) is found by
// bisection for messages and tests; the loop itself only asks holds().
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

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
// |z − 1| below this: a slow mode, not the sampled loop's concern (above).
inline constexpr double kSlowModeRadius = 0.05;

struct LoopTiming {
  double period_s = 1e-3;    // T, the tick
  int delay_ticks = 1;       // 0..kMaxLoopDelayTicks: feedback age when its torque starts
  double drive_lag_s = 0.0;  // τa, the drives' first-order torque time constant
};

// True when the timing is one the check models (finite, T > 0, delay and
// lag within their bounds above).
bool loop_timing_valid(const LoopTiming& timing) noexcept;

struct LoopStability {
  FeasibilityStatus status = FeasibilityStatus::kOk;  // kNonFinite (inputs, timing), kSingular (M or J M⁻¹ Jᵀ)
  double spectral_radius = std::numeric_limits<double>::infinity();  // largest |z| of the fast modes
  bool stable() const noexcept { return status == FeasibilityStatus::kOk && spectral_radius < 1.0; }
};

// The law's linearised gains at a pose, as Controller applies them.
struct LawGains {
  JointMatrix M;    // n x n, the plant's inertia: M(q) + diag(armature)
  JointMatrix K_q;  // n x n, Jᵀ Kc J − ∂(Jᵀ f)/∂q
  JointMatrix D_q;  // n x n, Jᵀ D J
  FeasibilityStatus status = FeasibilityStatus::kOk;
};

inline constexpr double kMinCheckedScale = 1e-4;
inline constexpr double kMaxCheckedScale = 1e4;

// The check for one model and controller configuration: its workspace is
// sized once here (start-up); evaluate() and holds() then never allocate or
// throw. armature_kgm2: the drives' reflected inertia per joint (empty: none).
class StiffnessStability {
 public:
  StiffnessStability(const RobotModel& model, const ControllerConfig& config, const LoopTiming& timing,
                     const JointVector& armature_kgm2 = JointVector());

  // The loop at scale·Kc at the pose q. x0 == nullptr: the equilibrium at q
  // itself (e = 0: no load term), as entering active captures it; else the
  // load term uses f = scale·Kc·e.
  const LoopStability& evaluate(const JointVector& q, const EquilibriumPose* x0, const TaskMatrix& Kc,
                                double scale = 1.0) noexcept;
  // Stable at Kc and at margin·Kc (two evaluations).
  bool holds(const JointVector& q, const EquilibriumPose* x0, const TaskMatrix& Kc, double margin) noexcept;
  // s* by bisection in log scale over [kMinCheckedScale, kMaxCheckedScale]
  // (about 25 evaluations: start-up and messages, not every tick); 0 when
  // even the smallest scale is unstable or cannot be checked, +inf when the
  // largest is still stable.
  double critical_scale(const JointVector& q, const EquilibriumPose* x0, const TaskMatrix& Kc) noexcept;

  const LawGains& gains() const noexcept { return gains_; }
  const LoopTiming& timing() const noexcept { return timing_; }

 private:
  void law_gains(const JointVector& q, const EquilibriumPose* x0, const TaskMatrix& Kc, double scale) noexcept;
  void build_step() noexcept;  // step_ from gains_ and timing_
  double fast_spectral_radius() noexcept;

  RobotModel model_;
  TaskMatrix fixed_damping_;  // config.damping (empty: from the ratio)
  double damping_ratio_;
  LoopTiming timing_;
  JointVector armature_kgm2_;
  Workspace ws_;
  LawGains gains_;
  LoopStability result_;
  TaskVector e_, f_;
  TaskMatrix Kc_scaled_, D_, A_;
  JointTaskMatrix MinvJt_;
  Eigen::LLT<JointMatrix> llt_controller_, llt_plant_;
  Eigen::LDLT<TaskMatrix> ldlt_task_;
  JointMatrix K_ticks_, D_ticks_;  // K̃, D̃
  Eigen::MatrixXd step_;
  Eigen::EigenSolver<Eigen::MatrixXd> eigen_;
};

}  // namespace stiffrt::core
