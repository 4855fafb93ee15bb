// core::Controller under a commanded stiffness that is not the configured
// one: the nullspace step of eq. (10) is normalised to the configured Kc (the
// raw gradient of eq. (9) grows as Kc⁻²), and a change of Kc is blended in
// over stiffness_ramp_s instead of in one tick.
#include <gtest/gtest.h>

#include <cmath>

#include "stiffrt/core/control/controller.hpp"
#include "stiffrt/core/control/nullspace.hpp"
#include "stiffrt/core/feasibility/sfe.hpp"
#include "stiffrt/core/model/workspace.hpp"
#include "test_models.hpp"

namespace stiffrt::core {
namespace {

ControllerInputs at(const JointVector& q, const TaskMatrix& Kc, const TaskVector& d) {
  ControllerInputs in;
  in.q_rad = q;
  in.qd_rad_s = JointVector::Zero(q.size());
  in.tau_measured_Nm = JointVector::Zero(q.size());
  in.dt_s = 1e-3;
  in.stiffness = Kc;
  in.disturbance_direction = d;
  return in;
}

JointVector pose_4link() {
  JointVector q(4);
  q << 0.3, 0.6, 0.6, 0.6;
  return q;
}

// The 4-link arm's config with Kc = 1000 N/m I, a pure nullspace climb (gain
// 1, no damping) and no joint-limit zone.
ControllerConfig climbing_config(const RobotModel& model) {
  ControllerConfig cfg = default_controller_config(model);
  cfg.stiffness = TaskMatrix::Identity(2, 2) * 1000.0;
  cfg.nullspace_gain = 1.0;
  cfg.nullspace_damping = JointVector::Zero(4);
  cfg.joint_limit_zone_rad = 0.0;
  return cfg;
}

TaskVector along_y() {
  TaskVector d = TaskVector::Zero(2);
  d(1) = 1.0;
  return d;
}

// Closed-form property of eq. (8)/(9) that makes the normalisation
// necessary: σ² = 1 / (dᵀ Kc J W² Jᵀ Kc d), so Kc → c Kc scales σ² and its
// gradient by 1/c². Computed with sigma_cost_gradient, independent of the
// controller.
TEST(ControllerStiffnessChange, RawSigmaGradientGrowsAsKcToTheMinusTwo) {
  const RobotModel model = test::make_paper_4link();
  Workspace ws(model);
  const JointVector q = pose_4link();
  const JointVector w = torque_scaling(model.torque_limits());
  SigmaCost cost;
  cost.count = 1;
  cost.directions[0] = TaskVector::Zero(2);
  cost.directions[0](1) = 1.0;
  cost.weights[0] = 1.0;
  const TaskMatrix K = TaskMatrix::Identity(2, 2) * 1000.0;
  double V1 = 0.0, V2 = 0.0;
  JointVector g1(4), g2(4);
  ASSERT_EQ(sigma_cost_gradient(model, q, K, w, cost, ws, V1, g1), FeasibilityStatus::kOk);
  ASSERT_EQ(sigma_cost_gradient(model, q, 0.1 * K, w, cost, ws, V2, g2), FeasibilityStatus::kOk);
  EXPECT_NEAR(V2, 100.0 * V1, 1e-9 * V2);
  EXPECT_LT((g2 - 100.0 * g1).norm(), 1e-9 * g2.norm());
}

// Property: with the normalisation, the nullspace torque for a uniformly
// ten times softer commanded Kc equals the one at the configured Kc (the
// projector N depends on J and M only).
TEST(ControllerStiffnessChange, NullspaceStepIsTheSameForAUniformlySofterCommandedKc) {
  const RobotModel model = test::make_paper_4link();
  ControllerConfig cfg = climbing_config(model);
  cfg.stiffness_ramp_s = 0.0;
  const TaskVector d = along_y();
  const JointVector q = pose_4link();
  Controller configured(model, cfg), softer(model, cfg);
  configured.capture_equilibrium(q);
  softer.capture_equilibrium(q);
  const JointVector tau_cfg = configured.step(at(q, cfg.stiffness, d)).tau_nullspace_Nm;
  const ControllerOutput& out = softer.step(at(q, 0.1 * cfg.stiffness, d));
  ASSERT_EQ(out.status, ControllerStatus::kOk) << to_string(out.status);
  ASSERT_GT(tau_cfg.norm(), 1e-9);
  EXPECT_LT((out.tau_nullspace_Nm - tau_cfg).norm(), 1e-9 * tau_cfg.norm());
}

// Property: an absurdly soft Kc (σ and its gradient overflow) gives finite
// torques and no nullspace climb, not inf/NaN.
TEST(ControllerStiffnessChange, OverflowingGradientGivesNoNullspaceClimb) {
  const RobotModel model = test::make_paper_4link();
  const ControllerConfig cfg = climbing_config(model);
  Controller ctl(model, cfg);
  const JointVector q = pose_4link();
  ctl.capture_equilibrium(q);
  const TaskVector d = along_y();
  const ControllerOutput& out = ctl.step(at(q, TaskMatrix::Identity(2, 2) * 1e-300, d));
  EXPECT_TRUE(out.tau_command_Nm.allFinite());
  EXPECT_TRUE(out.tau_nullspace_Nm.allFinite());
  EXPECT_LT(out.tau_nullspace_Nm.norm(), 1e-12);
}

// Property: a commanded Kc is reached along the straight line
// K(s) = K0 + s (K1 − K0), s = min(1, t / stiffness_ramp_s): the force
// f = K(s) e the controller reports follows it tick by tick, and after the
// ramp it is K1 e exactly.
TEST(ControllerStiffnessChange, StiffnessChangeRampsInsteadOfJumping) {
  const RobotModel model = test::make_paper_2link();
  ControllerConfig cfg = default_controller_config(model);
  cfg.stiffness = TaskMatrix::Identity(2, 2) * 1000.0;
  cfg.nullspace_gain = 0.0;
  cfg.damping_ratio = 0.0;
  cfg.joint_limit_zone_rad = 0.0;
  cfg.stiffness_ramp_s = 0.1;  // 100 ticks of 1 ms
  Controller ctl(model, cfg);
  JointVector q(2);
  q << 0.2, 1.9;
  EquilibriumPose x0;
  ctl.capture_equilibrium(q, &x0);
  x0.position_m.x() += 2e-3;  // a fixed displacement, so e is constant
  TaskVector d = TaskVector::Zero(2);
  d(0) = 1.0;
  ControllerInputs in = at(q, cfg.stiffness, d);
  in.equilibrium = x0;
  ctl.step(in);
  TaskMatrix K1(2, 2);
  K1 << 400.0, 50.0, 50.0, 300.0;
  in.stiffness = K1;
  for (int k = 1; k <= 120; ++k) {
    const ControllerOutput& out = ctl.step(in);
    ASSERT_EQ(out.status, ControllerStatus::kOk);
    const double s = std::min(1.0, k * 1e-3 / 0.1);
    const TaskMatrix K = cfg.stiffness + s * (K1 - cfg.stiffness);
    const TaskVector f = K * out.error;
    ASSERT_LT((out.force - f).norm(), 1e-9 * (1.0 + f.norm())) << "tick " << k << ", s " << s;
  }
  EXPECT_LT((ctl.output().force - K1 * ctl.output().error).norm(), 1e-12 * (1.0 + ctl.output().force.norm()));
}

}  // namespace
}  // namespace stiffrt::core
