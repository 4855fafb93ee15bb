#pragma once
// Quasi-static nullspace optimisation (Sec. IV, used by `stiffrt-analyze
// optimize`): climb V(q) = Σ wᵢ σᵢ² of eq. (9) on the self-motion manifold
// while the end effector stays put. Each iteration projects ∂V/∂q into the
// nullspace — kinematic (I − J⁺J) or the motion that the torque of eq. (10)
// produces, M⁻¹(I − Jᵀ J̃ᵀ) ∂V/∂q — takes a step of at most max_step_rad,
// then corrects the task error with Newton steps on FK (δq = J⁺ e). A step
// that does not raise V is halved (backtracking).
// Analysis only: allocates; throws std::invalid_argument on bad input.
#include "stiffrt/core/control/nullspace.hpp"
#include "stiffrt/core/model/robot_model.hpp"
#include "stiffrt/core/feasibility/sfr.hpp"
#include "stiffrt/core/model/types.hpp"

namespace stiffrt::core {

struct NullspaceOptimizerOptions {
  int max_iterations = 200;
  double max_step_rad = 0.05;       // largest joint change per iteration
  double gradient_tolerance = 1e-9; // stop when the projected gradient (scaled by V) is this small
  double relative_improvement_tolerance = 1e-9;  // stop when V grows by less than this fraction
  int newton_iterations = 10;       // task-error corrections per iteration
  double task_tolerance = 1e-12;    // m (rad for 6-D rotation), Newton stops below
  RedundancyResolution metric = RedundancyResolution::kDynamicallyConsistent;
};

struct NullspaceOptimizerResult {
  JointVector q_initial;
  JointVector q_final;
  double V_initial_m2 = 0.0;
  double V_final_m2 = 0.0;
  double sigma_initial_m = 0.0;  // σ along the first cost direction, eq. (8)
  double sigma_final_m = 0.0;
  double ee_drift_m = 0.0;       // ‖task error‖ of the final pose from the initial one
  int iterations = 0;
  bool converged = false;        // stopped on a tolerance (not max_iterations)
};

// Needs cost.count ≥ 1 and a redundant arm (n > m).
NullspaceOptimizerResult optimize_nullspace(const RobotModel& model, const JointVector& q0, const TaskMatrix& Kc,
                                            const SigmaCost& cost, const NullspaceOptimizerOptions& options = {});

}  // namespace stiffrt::core
