#pragma once
// Parameters of core::Controller: a plain struct with defaults, checked once at
// start-up by validate(), which throws ControllerConfigError naming the field,
// the element, the value and what was expected. Units are SI; the task space
// is the model's (m = 2 planar, 3 position, 6 pose: rows 4–6 are rotational).
#include "stiffrt/error.hpp"
#include <stdexcept>
#include <string>
#include <vector>

#include "stiffrt/core/model/robot_model.hpp"
#include "stiffrt/core/model/types.hpp"

namespace stiffrt::core {

class ControllerConfigError : public Error {
 public:
  explicit ControllerConfigError(const std::string& message, ErrorContext context = {})
      : Error(ErrorKind::kConfig, message, std::move(context)) {}
};

// One fixed term of the nullspace cost V = Σ wᵢ σᵢ² (eq. 9): a task direction
// (m, any non-zero length) whose SFE extent σᵢ (eq. 8) the nullspace grows.
struct NullspaceTerm {
  TaskVector direction;
  double weight = 1.0;  // wᵢ ≥ 0
};

struct ControllerConfig {
  // Kc: m x m, symmetric positive definite; N/m for translation, N·m/rad for
  // rotation (off-diagonal translation/rotation blocks in N/rad = N·m/m).
  TaskMatrix stiffness;
  // A Kc passed per tick (ControllerInputs::stiffness) that differs from the
  // one in force is reached by a straight-line blend over this time, not in
  // one step: a jump in Kc is a jump in f = Kc e. 0 applies it at once. Every
  // blend point is a convex combination of SPD matrices, so SPD itself.
  double stiffness_ramp_s = 0.0;  // ≥ 0 (s)

  // Cartesian damping D (m x m, symmetric positive semi-definite; N·s/m and
  // N·m·s/rad). Empty: D = diag(2 ζ sqrt(Kc_ii Λ_ii)) from damping_ratio ζ and
  // the task-space inertia Λ = (J M⁻¹ Jᵀ)⁻¹ of the current pose.
  TaskMatrix damping;
  double damping_ratio = 0.7;  // ζ ≥ 0, used when `damping` is empty

  // Nullspace, eq. (9)–(10): τN = N (k_N ∂V/∂q − Dn q̇).
  double nullspace_gain = 0.0;            // k_N ≥ 0 (N·m per m² of V per rad)
  double disturbance_weight = 1.0;        // w of the disturbance-direction term, ≥ 0
  std::vector<NullspaceTerm> fixed_terms;  // further terms of eq. (9); ≤ 5
  JointVector nullspace_damping;          // Dn diagonal, n, ≥ 0 (N·m·s/rad); empty = 0
  // Joint-limit avoidance (not in the paper, whose optimisation would climb V
  // into a joint limit and fault there): within joint_limit_zone_rad of a
  // position limit, a spring and damper of natural frequency
  // joint_limit_frequency_Hz on the joint's own inertia M_ii push it back,
  // added to the bracket of eq. (10) so that it too moves only the self-motion.
  // zone 0 switches it off.
  double joint_limit_zone_rad = 0.2;      // ≥ 0
  double joint_limit_frequency_Hz = 3.0;  // > 0

  // Torque loop, eq. (12): diagonal Kτ (dimensionless) and Kτ̇ (s), n each, ≥ 0;
  // empty = 0 (τm = τd). The derivative filter's cut-off in Hz, > 0.
  JointVector torque_gain;
  JointVector torque_rate_gain_s;
  double torque_rate_cutoff_Hz = 50.0;

  // Incremental law eq. (3): when ‖τc,incremental − Jᵀ Kc (x0 − x)‖∞ exceeds
  // this bound (N·m), the incremental torque is re-anchored to the direct one.
  double reanchor_bound_Nm = 0.05;

  // Disturbance-direction estimator: threshold on the norm of the filtered
  // deviation x − x0 (task units, m / rad) and the filter time constant (s).
  double disturbance_threshold = 0.005;
  double disturbance_time_constant_s = 0.05;

  bool gravity_compensation = true;
  // SFE axes per tick (one m x m symmetric eigen-decomposition).
  bool compute_sfe_axes = true;

  // Throws ControllerConfigError unless every field fits the model (sizes n and
  // m), is finite, and is in range: Kc SPD and symmetric, D symmetric PSD,
  // gains ≥ 0, cut-off > 0, bound > 0, threshold > 0, time constant > 0,
  // fixed-term directions non-zero.
  void validate(const RobotModel& model) const;
};

// A config whose vector/matrix fields have the model's sizes: Kc =
// diag(1000 N/m translational, 100 N·m/rad rotational), the rest zero/default.
ControllerConfig default_controller_config(const RobotModel& model);

}  // namespace stiffrt::core
