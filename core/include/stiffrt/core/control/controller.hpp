#pragma once
// core::Controller — the composed Cartesian stiffness law of the paper, one
// call per control tick:
//
//   e   = x0 ⊖ x                      task error: position x0 − x; for 6-D the
//                                      rotation vector log(R0 Rᵀ) (world frame)
//   f   = Kc e                        the spring wrench the end effector exerts
//                                      on its surroundings (it pulls toward x0)
//   τc  : eq. (3), relinearised from the previous tick k−1:
//         τc,k = τc,k−1 + Jᵀ(qk−1)(fk − fk−1) + ∂(Jᵀ fk−1)/∂q|qk−1 (qk − qk−1)
//         (with Kc constant, fk − fk−1 = Kc δxk as in the paper); the direct
//         form Jᵀ(q) Kc e is computed alongside, and τc is re-anchored to it
//         when ‖τc − Jᵀ Kc e‖∞ exceeds config.reanchor_bound_Nm
//   τD  = −Jᵀ D J q̇                   Cartesian damping
//   τN  = N (k_N ∂V/∂q − Dn q̇)        eq. (9)–(11), N = I − Jᵀ J̃ᵀ dynamically consistent
//   g   = g(q)                        gravity compensation (optional)
//   τd  = τc + τN + τD + g            eq. (6)
//   τm  = τd − Kτ (τ − τd) − Kτ̇ τ̇     eq. (12), τ̇ filtered
//
// Sign convention: δx = x − x0 is the displacement the environment imposes;
// the restoring wrench is f = −Kc δx = Kc e and τc ≈ Jᵀ f. Paper formulas
// written for τ = Jᵀ Kc δx (eq. 2, 5, 8) hold with δx → −δx; the SFE is
// symmetric, so σ and the SFE axes are unchanged.
//
// Pure: no I/O, threads or clocks; the time step comes in. Every buffer is
// sized at construction; step(), reset() and capture_equilibrium() never
// allocate, throw, lock or print. Numerical problems are reported in the
// status and counted.
#include <cstdint>
#include <optional>

#include "stiffrt/core/control/controller_config.hpp"
#include "stiffrt/core/control/disturbance_estimator.hpp"
#include "stiffrt/core/feasibility/feasibility_status.hpp"
#include "stiffrt/core/control/nullspace.hpp"
#include "stiffrt/core/model/robot_model.hpp"
#include "stiffrt/core/feasibility/sfe.hpp"
#include "stiffrt/core/feasibility/sfp.hpp"
#include "stiffrt/core/control/torque_loop.hpp"
#include "stiffrt/core/model/types.hpp"
#include "stiffrt/core/model/workspace.hpp"

namespace stiffrt::core {

// The equilibrium (spring rest) pose x0 of the tool, world frame.
struct EquilibriumPose {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // planar tasks use x, y
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // R0, kPose6D only
};

struct ControllerInputs {
  JointVector q_rad;            // n, measured joint positions
  JointVector qd_rad_s;         // n, measured joint velocities
  JointVector tau_measured_Nm;  // n, measured joint torques (eq. 12's τ)
  double dt_s = 1e-3;           // time since the previous tick, > 0
  // Empty: the pose from capture_equilibrium()/set_equilibrium(). A moving x0
  // is fine: eq. (3) takes its motion through fk − fk−1.
  std::optional<EquilibriumPose> equilibrium;
  // Empty: config.stiffness. Must be m x m SPD (checked per tick, no alloc).
  std::optional<TaskMatrix> stiffness;
  // Empty: estimated from the filtered deviation (DisturbanceEstimator).
  // Given: any non-zero m-vector (normalised here).
  std::optional<TaskVector> disturbance_direction;
};

// What a tick did. Values from kNonFiniteInput on are faults: the outputs hold
// zero torques (tau_command_Nm = 0, see ControllerOutput), the controller's
// state is left untouched but marked for a re-anchor on the next good tick,
// and the runtime's safety state machine decides the safe action (the
// controller cannot know a safe torque for a state it cannot read).
enum class ControllerStatus {
  kOk,
  kNullspaceUnavailable,  // M not SPD or J M⁻¹ Jᵀ singular: τN = 0 this tick, rest valid
  kNonFiniteInput,        // NaN/inf in q, q̇, τ, dt, x0, Kc or direction
  kBadTimeStep,           // dt_s ≤ 0
  kSizeMismatch,          // an input vector/matrix has the wrong size
  kInvalidStiffness,      // the Kc override is not symmetric positive definite
  kNonFiniteOutput,       // the law produced NaN/inf (e.g. a singular M)
};
constexpr bool is_fault(ControllerStatus s) { return s >= ControllerStatus::kNonFiniteInput; }
const char* to_string(ControllerStatus s);

struct ControllerCounters {
  std::uint64_t ticks = 0;
  std::uint64_t reanchors = 0;               // eq. (3) re-anchored to the direct law
  std::uint64_t nullspace_unavailable = 0;
  std::uint64_t faults = 0;                  // ticks with is_fault(status)
  std::uint64_t non_finite_input = 0;
  std::uint64_t non_finite_output = 0;
};

struct ControllerOutput {
  ControllerStatus status = ControllerStatus::kOk;

  JointVector tau_command_Nm;          // n, τm of eq. (12) — before the runtime clamps it
  JointVector tau_desired_Nm;          // n, τd = τc + τN + τD + g (eq. 6)
  JointVector tau_stiffness_Nm;        // n, τc by the incremental law eq. (3)
  JointVector tau_stiffness_direct_Nm; // n, Jᵀ(q) Kc e, the direct form
  JointVector tau_damping_Nm;          // n, −Jᵀ D J q̇
  JointVector tau_gravity_Nm;          // n, g(q) (zero when compensation is off)
  JointVector tau_nullspace_Nm;        // n, τN = N (k_N ∂V/∂q − Dn q̇), eq. (10)
  JointVector tau_rate_Nm_s;           // n, filtered τ̇ used by eq. (12)

  TaskVector error;                    // m, e = x0 ⊖ x (m; rad for rows 4–6)
  TaskVector force;                    // m, f = Kc e (N; N·m)
  double incremental_difference_Nm = 0.0;  // ‖τc,eq.(3) − Jᵀ Kc e‖∞ before any re-anchor
  bool reanchored = false;             // this tick

  // Feasibility along the disturbance direction (eq. 8) and of the SFE (eq. 5).
  bool has_disturbance_direction = false;
  TaskVector disturbance_direction;    // m, unit when has_disturbance_direction
  double sigma_m = 0.0;                // σ along it, eq. (8) (0 without a direction)
  FeasibilityStatus sigma_status = FeasibilityStatus::kZeroDirection;
  double cost_V = 0.0;                 // V of eq. (9) (m²)
  SfeAxes sfe;                         // axes (m x m), semi_axes_m (m), eigenvalues
  FeasibilityStatus sfe_status = FeasibilityStatus::kOk;
  // Predicted SFR margin along the current displacement direction (the
  // translational part of x − x0; the disturbance direction while that is
  // ~0), counted on the quasi-static torque τK + g (spring law and gravity,
  // not the transient damping and nullspace torques) against the model's
  // torque limits.
  SfrMargin sfr_margin;
  FeasibilityStatus sfr_margin_status = FeasibilityStatus::kZeroDirection;
  FeasibilityStatus nullspace_status = FeasibilityStatus::kOk;

  ControllerCounters counters;
};

class Controller {
 public:
  // Validates the model and the config (throws ModelError /
  // ControllerConfigError with a clear message) and sizes every buffer.
  // The equilibrium starts at the model's pose for q = 0; call
  // capture_equilibrium() before the first step to hold the current pose.
  Controller(const RobotModel& model, const ControllerConfig& config);

  // Re-anchor the incremental law at q (τc = Jᵀ(q) Kc e(q)) and forget the
  // filters (torque derivative, disturbance estimate): no jump in τc on the
  // next tick. kNonFiniteInput / kSizeMismatch leave everything as it was.
  ControllerStatus reset(const JointVector& q_rad);
  // x0 := the tool pose at q, then reset(q): τc starts at zero. Returns the
  // pose in `pose_out` (for the runtime to log or pass back in inputs).
  ControllerStatus capture_equilibrium(const JointVector& q_rad, EquilibriumPose* pose_out = nullptr);
  // Set x0 without resetting (the next tick takes the jump through eq. (3)'s
  // fk − fk−1, so it is a step in force, bounded only by Kc).
  void set_equilibrium(const EquilibriumPose& pose) { equilibrium_ = pose; }

  // One control tick. Never allocates, throws, locks or prints.
  const ControllerOutput& step(const ControllerInputs& in);

  const ControllerOutput& output() const { return out_; }
  const EquilibriumPose& equilibrium() const { return equilibrium_; }
  const ControllerConfig& config() const { return config_; }
  const RobotModel& model() const { return model_; }
  int dof() const { return n_; }
  int task_dim() const { return m_; }

  // Task error e = x0 ⊖ x for the tool pose currently in ws (used by step and
  // reset; exposed for tests). Fills e (size m).
  static void task_error(TaskSpace task, const EquilibriumPose& x0, const Workspace& ws, TaskVector& e);

 private:
  ControllerStatus fault(ControllerStatus s);
  bool inputs_ok(const ControllerInputs& in, ControllerStatus& s) const;
  // FK + J at q, e and f for (x0, Kc), and ∂(Jᵀ f)/∂q into dJtf_now_.
  void linearise(const JointVector& q, const EquilibriumPose& x0, const TaskMatrix& Kc);
  void anchor(const JointVector& q);
  void compute_damping(const TaskMatrix& Kc, bool have_lambda, const JointVector& qd);
  void compute_nullspace(const TaskMatrix& Kc, const JointVector& q, const JointVector& qd);
  const TaskMatrix& ramp_stiffness(const TaskMatrix& requested, double dt_s);
  void add_joint_limit_avoidance(const JointVector& q, const JointVector& qd);
  // eq. (3) and the direct law beside it (controller.cpp).
  void stiffness_torque(const JointVector& q, const EquilibriumPose& x0, const TaskMatrix& Kc);
  // The per-tick feasibility view (controller_monitoring.cpp): the disturbance
  // direction, SFE and σ (eq. 4-5, 7-8), the predicted SFR margin.
  void update_disturbance_direction(const ControllerInputs& in);
  void compute_feasibility(const TaskMatrix& Kc);
  void compute_sfr_margin(const TaskMatrix& Kc, bool projector_ok);

  // Below this a displacement or direction has no usable direction (m / rad).
  static constexpr double kMinDirectionNorm = 1e-9;

  RobotModel model_;
  ControllerConfig config_;
  int n_ = 0;
  int m_ = 0;

  Workspace ws_;
  NullspaceWorkspace nws_;
  SfeWorkspace sfe_ws_;
  TorqueLoop torque_loop_;
  DisturbanceEstimator estimator_;
  EquilibriumPose equilibrium_;

  JointVector w_tau_;          // n, Wτ diagonal (eq. 4)
  JointVector torque_limits_;  // n
  JointVector zero_n_;         // n, for absent gains
  SigmaCost cost_;             // eq. (9) terms: [0] disturbance, then fixed

  // Eq. (3) state of the previous tick.
  bool anchored_ = false;
  JointVector q_prev_;
  TaskJacobian J_prev_;
  TaskVector f_prev_;
  JointMatrix dJtf_prev_;
  JointVector tau_c_;

  // This tick.
  TaskVector e_;
  TaskVector f_;
  TaskVector deviation_;  // x − x0 = −e
  JointMatrix dJtf_now_;
  JointMatrix dJtf_neg_;  // −∂(Jᵀ f)/∂q, the paper-sign load term for the margin
  JointMatrix N_;
  TaskMatrix D_;
  TaskMatrix Lambda_;
  TaskVector lambda_diag_;  // last valid diag(Λ), for damping_ratio
  TaskVector u_;
  JointVector grad_term_;
  JointVector grad_V_;
  // Kc in force and its ramp (config_.stiffness_ramp_s) toward the last
  // requested one: applied = from + s (to − from), s = min(1, t / ramp).
  TaskMatrix kc_applied_;
  TaskMatrix kc_from_;
  TaskMatrix kc_to_;
  double kc_ramp_elapsed_s_ = 0.0;
  // ‖Kc_config‖_F², the reference the nullspace gradient is normalised to.
  double kc_ref_norm_sq_ = 1.0;
  JointVector tmp_n_;
  JointVector tau_now_paper_;
  TaskVector tmp_m_;
  TaskVector margin_dir_;
  TaskVector push_deviation_;  // translational part of x − x0 (all of it for position tasks)

  ControllerOutput out_;
};

}  // namespace stiffrt::core
