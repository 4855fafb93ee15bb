// core::Controller: the composed law, checked against closed forms built from
// the model functions (kinematics/dynamics) and the paper's equations.
#include "resting_inputs.hpp"
#include "stiffrt/core/control/controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "alloc_counter.hpp"
#include "stiffrt/core/model/dynamics.hpp"
#include "stiffrt/core/model/kinematics.hpp"
#include "stiffrt/core/control/nullspace.hpp"
#include "test_models.hpp"

namespace stiffrt::core {
namespace {

constexpr double kPi = std::numbers::pi;

using test::make_lwr4_like;
using test::make_paper_2link;
using test::make_paper_4link;

// Stiffness only: no damping, nullspace (nor joint-limit avoidance) or torque
// loop, so τd = τc + g.
ControllerConfig stiffness_only(const RobotModel& model) {
  ControllerConfig c = default_controller_config(model);
  c.damping_ratio = 0.0;
  c.nullspace_gain = 0.0;
  c.joint_limit_zone_rad = 0.0;
  c.reanchor_bound_Nm = 1e9;
  return c;
}

ControllerInputs inputs_at(const JointVector& q) { return stiffrt::test_support::resting_inputs(q); }

// Jᵀ(q) Kc (x0 − x(q)) + g(q) from the model functions, with the orientation
// error from Eigen's angle-axis (independent of orientation_error()).
JointVector closed_form_torque(const RobotModel& model, const TaskMatrix& Kc, const EquilibriumPose& x0,
                               const JointVector& q, bool gravity) {
  Workspace ws(model);
  forward_kinematics(model, q, ws);
  task_jacobian(model, ws);
  const int m = model.task_dim();
  TaskVector e(m);
  if (model.task == TaskSpace::kPlanarXY) {
    e = x0.position_m.head<2>() - ws.x.head(2);
  } else {
    e.head<3>() = x0.position_m - ws.x.head(3);
    if (m == 6) {
      const Eigen::AngleAxisd aa(x0.rotation * ws.X_W_tool.linear().transpose());
      e.tail<3>() = aa.angle() * aa.axis();
    }
  }
  JointVector tau = ws.J.transpose() * (Kc * e);
  if (gravity) {
    gravity_torque(model, q, ws);
    tau += ws.g;
  }
  return tau;
}

std::vector<RobotModel> named_models() { return {make_paper_2link(), make_paper_4link(), make_lwr4_like()}; }

// A config that exercises every part of the law.
ControllerConfig everything_on(const RobotModel& model) {
  ControllerConfig c = default_controller_config(model);
  const int n = model.dof();
  const int m = model.task_dim();
  c.damping_ratio = 0.7;
  c.nullspace_gain = 0.5;
  c.nullspace_damping = JointVector::Constant(n, 0.2);
  c.torque_gain = JointVector::Constant(n, 0.3);
  c.torque_rate_gain_s = JointVector::Constant(n, 0.001);
  NullspaceTerm t;
  t.direction = TaskVector::Zero(m);
  t.direction(0) = 1.0;
  t.weight = 0.5;
  c.fixed_terms.push_back(t);
  c.reanchor_bound_Nm = 1e-3;  // re-anchors now and then: that path must not allocate either
  c.disturbance_threshold = 1e-4;
  return c;
}

// Property: step() never touches the heap, with every part of the law on,
// estimated and given disturbance directions and a stiffness override.
TEST(Controller, StepDoesNotAllocate) {
  for (const RobotModel& model : named_models()) {
    std::mt19937 rng(5);
    Controller ctl(model, everything_on(model));
    const JointVector q0 = test::random_q(model, rng);
    ASSERT_EQ(ctl.capture_equilibrium(q0), ControllerStatus::kOk);
    ControllerInputs in = inputs_at(q0);
    const JointVector dq = test::random_joint_vector(model.dof(), 1e-4, rng);
    const JointVector qd = test::random_joint_vector(model.dof(), 0.1, rng);
    TaskVector dir = TaskVector::Ones(model.task_dim());
    TaskMatrix Kc = ctl.config().stiffness * 1.5;
    in.qd_rad_s = qd;
    test::AllocationCounter counter;
    for (int k = 0; k < 1500; ++k) {
      in.q_rad += dq;
      in.tau_measured_Nm = ctl.output().tau_command_Nm * 0.9;
      if (k == 500) in.disturbance_direction = dir;
      if (k == 1000) in.stiffness = Kc;
      const ControllerOutput& out = ctl.step(in);
      ASSERT_FALSE(is_fault(out.status)) << model.name << " tick " << k << ": " << to_string(out.status);
    }
    ctl.reset(in.q_rad);
    ctl.capture_equilibrium(in.q_rad);
    EXPECT_EQ(counter.count(), 0u) << model.name;
    EXPECT_TRUE(ctl.output().has_disturbance_direction) << model.name;
  }
}

// Property: for a small displacement from the captured equilibrium the
// command is Jᵀ(q) Kc (x0 − x(q)) + g(q): the direct form exactly, the
// incremental law eq. (3) to second order in the displacement.
TEST(Controller, SmallDisplacementTorqueIsJtKcErrorPlusGravity) {
  for (const RobotModel& model : named_models()) {
    std::mt19937 rng(17);
    for (int trial = 0; trial < 5; ++trial) {
      Controller ctl(model, stiffness_only(model));
      const JointVector q0 = test::random_q(model, rng);
      EquilibriumPose x0;
      ASSERT_EQ(ctl.capture_equilibrium(q0, &x0), ControllerStatus::kOk);
      const JointVector dq = test::random_joint_vector(model.dof(), 1e-3, rng);
      ControllerInputs in = inputs_at(q0);
      // Ten ticks to the displaced pose.
      for (int k = 1; k <= 10; ++k) {
        in.q_rad = q0 + dq * (k / 10.0);
        ctl.step(in);
      }
      const ControllerOutput& out = ctl.output();
      ASSERT_EQ(out.status, ControllerStatus::kOk) << to_string(out.status);
      const JointVector expected = closed_form_torque(model, ctl.config().stiffness, x0, in.q_rad, true);
      const JointVector expected_stiffness = closed_form_torque(model, ctl.config().stiffness, x0, in.q_rad, false);
      const double scale = expected_stiffness.cwiseAbs().maxCoeff();
      ASSERT_GT(scale, 0.0);
      EXPECT_LT((out.tau_stiffness_direct_Nm - expected_stiffness).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + scale))
          << model.name;
      // Second-order error of eq. (3): |δq|² ~ 1e-6 against a first-order torque.
      EXPECT_LT((out.tau_command_Nm - expected).cwiseAbs().maxCoeff(), 2e-3 * scale) << model.name;
      EXPECT_LT((out.tau_desired_Nm - out.tau_command_Nm).norm(), 1e-12);  // Kτ = Kτ̇ = 0
      EXPECT_EQ(out.counters.reanchors, 0u);
    }
  }
}

// Property: at the captured equilibrium the stiffness torque is zero and the
// command is the gravity torque alone.
TEST(Controller, CaptureEquilibriumHoldsWithGravityOnly) {
  const RobotModel model = make_lwr4_like();
  std::mt19937 rng(2);
  Controller ctl(model, stiffness_only(model));
  const JointVector q = test::random_q(model, rng);
  ASSERT_EQ(ctl.capture_equilibrium(q), ControllerStatus::kOk);
  const ControllerOutput& out = ctl.step(inputs_at(q));
  Workspace ws(model);
  gravity_torque(model, q, ws);
  EXPECT_LT(out.tau_stiffness_Nm.norm(), 1e-9);
  EXPECT_LT(out.error.norm(), 1e-12);
  EXPECT_LT((out.tau_command_Nm - ws.g).norm(), 1e-9);
}

// Runs the controller along a straight joint path q_a → q_b in `ticks` steps
// with x0 held at x(q_eq) and returns the largest ‖τc,eq.(3) − Jᵀ Kc e‖∞.
double max_incremental_error(const RobotModel& model, const JointVector& q_eq, const JointVector& q_a,
                             const JointVector& q_b, int ticks, double bound, std::uint64_t* reanchors,
                             double* max_torque) {
  ControllerConfig cfg = stiffness_only(model);
  cfg.reanchor_bound_Nm = bound;
  Controller ctl(model, cfg);
  ctl.capture_equilibrium(q_eq);
  ctl.reset(q_a);
  ControllerInputs in = inputs_at(q_a);
  double worst = 0.0;
  double largest = 0.0;
  for (int k = 1; k <= ticks; ++k) {
    in.q_rad = q_a + (q_b - q_a) * (static_cast<double>(k) / ticks);
    const ControllerOutput& out = ctl.step(in);
    worst = std::max(worst, out.incremental_difference_Nm);
    largest = std::max(largest, out.tau_stiffness_direct_Nm.cwiseAbs().maxCoeff());
  }
  if (reanchors != nullptr) *reanchors = ctl.output().counters.reanchors;
  if (max_torque != nullptr) *max_torque = largest;
  return worst;
}

// Property: over a slow, large path (with a large load f, so the ∂(Jᵀf)/∂q
// term of eq. (3) matters) the incremental law tracks the direct law, and its
// drift shrinks with the step size (first order in the step).
TEST(Controller, IncrementalLawTracksDirectLawOnASlowLargePath) {
  for (const RobotModel& model : {make_paper_4link(), make_lwr4_like()}) {
    std::mt19937 rng(23);
    const JointVector q_eq = test::random_q(model, rng);
    const JointVector q_a = q_eq + test::random_joint_vector(model.dof(), 0.1, rng);
    const JointVector q_b = q_a + test::random_joint_vector(model.dof(), 0.3, rng);
    std::uint64_t reanchors = 1;
    double torque = 0.0;
    const double err_coarse = max_incremental_error(model, q_eq, q_a, q_b, 2000, 1e9, &reanchors, &torque);
    const double err_fine = max_incremental_error(model, q_eq, q_a, q_b, 4000, 1e9, nullptr, nullptr);
    EXPECT_EQ(reanchors, 0u);
    ASSERT_GT(torque, 1.0) << model.name;
    EXPECT_LT(err_coarse, 1e-2 * torque) << model.name;
    EXPECT_LT(err_fine, 0.7 * err_coarse) << model.name;
  }
}

// Property: the re-anchor fires exactly when the difference crosses the bound,
// and then the stiffness torque equals the direct form.
TEST(Controller, ReanchorsWhenTheDifferenceExceedsTheBound) {
  const RobotModel model = make_lwr4_like();
  std::mt19937 rng(29);
  const JointVector q_eq = test::random_q(model, rng);
  const JointVector q_a = q_eq + test::random_joint_vector(model.dof(), 0.1, rng);
  const JointVector q_b = q_a + test::random_joint_vector(model.dof(), 0.3, rng);
  // A fast path (50 ticks) drifts well beyond a 1e-3 N·m bound.
  const double err_unbounded = max_incremental_error(model, q_eq, q_a, q_b, 50, 1e9, nullptr, nullptr);
  ASSERT_GT(err_unbounded, 1e-2);
  std::uint64_t reanchors = 0;
  const double err_bounded = max_incremental_error(model, q_eq, q_a, q_b, 50, 1e-3, &reanchors, nullptr);
  EXPECT_GT(reanchors, 0u);
  EXPECT_LT(reanchors, 50u + 1u);
  // The reported difference is the pre-re-anchor one, so it may exceed the
  // bound on the tick it fires, but never by the unbounded drift.
  EXPECT_LT(err_bounded, err_unbounded);

  ControllerConfig cfg = stiffness_only(model);
  cfg.reanchor_bound_Nm = 1e-3;
  Controller ctl(model, cfg);
  ctl.capture_equilibrium(q_eq);
  ControllerInputs in = inputs_at(q_eq);
  in.q_rad = q_b;  // one large jump
  const ControllerOutput& out = ctl.step(in);
  EXPECT_TRUE(out.reanchored);
  EXPECT_GT(out.incremental_difference_Nm, 1e-3);
  EXPECT_EQ(out.tau_stiffness_Nm, out.tau_stiffness_direct_Nm);
  EXPECT_EQ(out.counters.reanchors, 1u);
}

// Property: a 6-D equilibrium rotated by a small angle θ about u gives the
// rotational error θu and a moment Kc_rot θu; a half-turn stays finite.
TEST(Controller, OrientationErrorIsTheRotationVector) {
  const RobotModel model = make_lwr4_like();
  std::mt19937 rng(31);
  Controller ctl(model, stiffness_only(model));
  const JointVector q = test::random_q(model, rng);
  EquilibriumPose x0;
  ctl.capture_equilibrium(q, &x0);
  const Eigen::Vector3d u = Eigen::Vector3d(0.2, -0.5, 0.7).normalized();
  for (double theta : {1e-4, 0.05, 3.14159}) {
    ControllerInputs in = inputs_at(q);
    EquilibriumPose rotated = x0;
    rotated.rotation = Eigen::AngleAxisd(theta, u).toRotationMatrix() * x0.rotation;
    in.equilibrium = rotated;
    ctl.reset(q);
    const ControllerOutput& out = ctl.step(in);
    ASSERT_FALSE(is_fault(out.status));
    EXPECT_LT(out.error.head<3>().norm(), 1e-12);
    EXPECT_LT((out.error.tail<3>() - theta * u).norm(), 1e-9) << theta;
    EXPECT_LT((out.force.tail<3>() - 100.0 * theta * u).norm(), 1e-6) << theta;
    EXPECT_TRUE(out.tau_command_Nm.allFinite());
  }
}

// Property: the nullspace torque (gradient and damping parts) produces no
// end-effector acceleration, J M⁻¹ τN = 0, and is not trivially zero.
TEST(Controller, NullspaceTorqueProducesNoEndEffectorAcceleration) {
  for (const RobotModel& model : {make_paper_4link(), make_lwr4_like()}) {
    std::mt19937 rng(37);
    ControllerConfig cfg = default_controller_config(model);
    cfg.nullspace_gain = 1.0;
    cfg.nullspace_damping = JointVector::Constant(model.dof(), 0.5);
    Controller ctl(model, cfg);
    for (int trial = 0; trial < 5; ++trial) {
      const JointVector q = test::random_q(model, rng);
      ctl.capture_equilibrium(q);
      ControllerInputs in = inputs_at(q);
      in.qd_rad_s = test::random_joint_vector(model.dof(), 0.5, rng);
      TaskVector d = TaskVector::Zero(model.task_dim());
      d(0) = 1.0;
      d(1) = 0.5;
      in.disturbance_direction = d;
      const ControllerOutput& out = ctl.step(in);
      ASSERT_EQ(out.status, ControllerStatus::kOk) << to_string(out.status);
      Workspace ws(model);
      forward_kinematics(model, q, ws);
      task_jacobian(model, ws);
      mass_matrix(model, q, ws);
      const JointVector qdd = ws.M.llt().solve(out.tau_nullspace_Nm);
      const TaskVector xdd = ws.J * qdd;
      ASSERT_GT(qdd.norm(), 1e-6) << model.name;
      EXPECT_LT(xdd.norm(), 1e-9 * qdd.norm() * (1.0 + ws.J.norm())) << model.name;
    }
  }
}

// Property: Cartesian damping with a given D is −Jᵀ D J q̇.
TEST(Controller, CartesianDampingIsMinusJtDJqd) {
  const RobotModel model = make_lwr4_like();
  std::mt19937 rng(41);
  ControllerConfig cfg = stiffness_only(model);
  cfg.damping = TaskMatrix::Identity(6, 6) * 20.0;
  cfg.damping(0, 1) = cfg.damping(1, 0) = 3.0;
  Controller ctl(model, cfg);
  const JointVector q = test::random_q(model, rng);
  ctl.capture_equilibrium(q);
  ControllerInputs in = inputs_at(q);
  in.qd_rad_s = test::random_joint_vector(7, 0.4, rng);
  const ControllerOutput& out = ctl.step(in);
  Workspace ws(model);
  forward_kinematics(model, q, ws);
  task_jacobian(model, ws);
  const Eigen::MatrixXd J = ws.J;
  const Eigen::MatrixXd D = cfg.damping;
  const Eigen::VectorXd qd = in.qd_rad_s;
  const Eigen::VectorXd expected = -J.transpose() * (D * (J * qd));
  const Eigen::VectorXd got = out.tau_damping_Nm;
  EXPECT_LT((got - expected).norm(), 1e-9);
}

// Property: σ reported along the disturbance direction is eq. (8) evaluated by
// hand, σ = (dᵀ Kc J Wτ² Jᵀ Kc d)^(-1/2), and an estimated direction follows a push.
TEST(Controller, SigmaAlongTheDisturbanceIsEquation8) {
  const RobotModel model = make_paper_2link();
  ControllerConfig cfg = stiffness_only(model);
  cfg.stiffness << 1000.0, 200.0, 200.0, 2000.0;  // the paper's Kc
  cfg.disturbance_threshold = 1e-4;
  cfg.disturbance_time_constant_s = 0.01;
  Controller ctl(model, cfg);
  JointVector q(2);
  q << 10.0 * kPi / 180.0, 110.0 * kPi / 180.0;  // configuration A
  EquilibriumPose x0;
  ctl.capture_equilibrium(q, &x0);
  // Push the arm: move x0 along +x relative to the arm, i.e. x − x0 along −x.
  EquilibriumPose pushed = x0;
  pushed.position_m.x() += 1e-3;
  ControllerInputs in = inputs_at(q);
  in.equilibrium = pushed;
  for (int k = 0; k < 200; ++k) ctl.step(in);
  const ControllerOutput& out = ctl.output();
  ASSERT_TRUE(out.has_disturbance_direction);
  TaskVector d(2);
  d << -1.0, 0.0;
  EXPECT_LT((out.disturbance_direction - d).norm(), 1e-9);
  Workspace ws(model);
  forward_kinematics(model, q, ws);
  task_jacobian(model, ws);
  JointVector w(2);
  w << 1.0 / 3.0, 1.0 / 2.0;
  const TaskMatrix A = cfg.stiffness * ws.J * w.cwiseAbs2().asDiagonal() * ws.J.transpose() * cfg.stiffness;
  const double sigma = 1.0 / std::sqrt(d.dot(A * d));
  EXPECT_NEAR(out.sigma_m, sigma, 1e-9 * sigma);
  // The SFE semi-axes are the eigenvalues of A to the power −1/2.
  const Eigen::Matrix2d A2 = A;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(A2);
  EXPECT_NEAR(out.sfe.semi_axes_m(0), 1.0 / std::sqrt(eig.eigenvalues()(0)), 1e-9);
  EXPECT_NEAR(out.sfe.semi_axes_m(1), 1.0 / std::sqrt(eig.eigenvalues()(1)), 1e-9);
}

// Property: the predicted SFR margin along the displacement is, to first
// order, the SFP extent minus the displacement already taken (2-link, no
// gravity): min_i τlim,i / |(Jᵀ Kc d)_i| − ‖δx‖.
TEST(Controller, PredictedMarginIsTheRemainingExtent) {
  const RobotModel model = make_paper_2link();
  ControllerConfig cfg = stiffness_only(model);
  cfg.stiffness << 1000.0, 200.0, 200.0, 2000.0;
  Controller ctl(model, cfg);
  JointVector q(2);
  q << 31.0 * kPi / 180.0, 59.0 * kPi / 180.0;  // configuration B
  EquilibriumPose x0;
  ctl.capture_equilibrium(q, &x0);
  const double push_m = 1e-3;
  EquilibriumPose moved = x0;
  moved.position_m.y() += push_m;  // x − x0 = −push along y
  ControllerInputs in = inputs_at(q);
  in.equilibrium = moved;
  ctl.reset(q);
  const ControllerOutput& out = ctl.step(in);
  ASSERT_EQ(out.sfr_margin_status, FeasibilityStatus::kOk);
  Workspace ws(model);
  forward_kinematics(model, q, ws);
  task_jacobian(model, ws);
  TaskVector d(2);
  d << 0.0, -1.0;
  const JointVector rate = ws.J.transpose() * (cfg.stiffness * d);
  const JointVector lim = model.torque_limits();
  double extent = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 2; ++i) extent = std::min(extent, lim(i) / std::abs(rate(i)));
  EXPECT_NEAR(out.sfr_margin.margin_m, extent - push_m, 0.01 * extent);
}

// Property: on a 6-D task the margin is taken along the translational part of
// x − x0 and on the quasi-static torque τK + g — the rotational error, the
// damping and the nullspace torque do not enter. Expected value: the
// linearised margin min_i (τlim,i ∓ τi)/rate_i with τ = −(Jᵀ Kc e + g) (the
// paper's sign) and rate = Jᵀ Kc d + ∂(Jᵀ f)/∂q J̃ d, where ∂(Jᵀ f)/∂q comes
// from central differences and J̃ = M⁻¹Jᵀ(J M⁻¹ Jᵀ)⁻¹ from Eigen.
TEST(Controller, PredictedMarginOfA6DTaskUsesTheTranslationalPushAndTheStaticLoad) {
  const RobotModel model = make_lwr4_like();
  ControllerConfig cfg = everything_on(model);
  cfg.reanchor_bound_Nm = 1e9;
  Controller ctl(model, cfg);
  JointVector q(7);
  q << 0.1, 0.5, -0.2, -1.2, 0.3, 0.6, 0.1;
  EquilibriumPose x0;
  ctl.capture_equilibrium(q, &x0);
  x0.position_m.z() += 0.02;  // x − x0 = −20 mm along z: the push is along −z
  x0.rotation = Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitX()).toRotationMatrix() * x0.rotation;
  ControllerInputs in = inputs_at(q);
  in.equilibrium = x0;
  in.qd_rad_s << 0.3, -0.2, 0.4, 0.1, -0.3, 0.2, 0.5;  // damping and nullspace torques are non-zero
  ctl.reset(q);
  const ControllerOutput& out = ctl.step(in);
  ASSERT_EQ(out.sfr_margin_status, FeasibilityStatus::kOk);
  ASSERT_GT(out.tau_damping_Nm.norm(), 1e-3);

  const TaskMatrix& Kc = cfg.stiffness;
  const JointVector tau = -closed_form_torque(model, Kc, x0, q, true);
  Workspace ws(model);
  forward_kinematics(model, q, ws);
  task_jacobian(model, ws);
  const Eigen::MatrixXd J = ws.J;
  mass_matrix_and_gravity(model, ws);
  const Eigen::MatrixXd Minv_Jt = ws.M.llt().solve(J.transpose());
  const Eigen::MatrixXd J_tilde = Minv_Jt * (J * Minv_Jt).inverse();
  // The error e = x0 − x (translation, rotation vector); f in the paper's sign is Kc (x − x0).
  Eigen::VectorXd e(6);
  {
    Workspace w(model);
    forward_kinematics(model, q, w);
    e.head<3>() = x0.position_m - w.x.head(3);
    const Eigen::AngleAxisd aa(x0.rotation * w.X_W_tool.linear().transpose());
    e.tail<3>() = aa.angle() * aa.axis();
  }
  const Eigen::VectorXd f_paper = -Kc * e;
  const double h = 1e-6;
  Eigen::MatrixXd dJtf(7, 7);
  for (int k = 0; k < 7; ++k) {
    JointVector qp = q, qm = q;
    qp(k) += h;
    qm(k) -= h;
    Workspace wp(model), wm(model);
    forward_kinematics(model, qp, wp);
    task_jacobian(model, wp);
    forward_kinematics(model, qm, wm);
    task_jacobian(model, wm);
    dJtf.col(k) = (wp.J.transpose() * f_paper - wm.J.transpose() * f_paper) / (2.0 * h);
  }
  Eigen::VectorXd d = Eigen::VectorXd::Zero(6);
  d(2) = -1.0;
  const Eigen::VectorXd rate = J.transpose() * (Kc * d) + dJtf * (J_tilde * d);
  const JointVector lim = model.torque_limits();
  double expected = std::numeric_limits<double>::infinity();
  int joint = -1;
  for (int i = 0; i < 7; ++i) {
    if (std::abs(rate(i)) < 1e-9) continue;  // e.g. joint 1 (vertical axis) under a vertical push
    const double s = rate(i) > 0.0 ? (lim(i) - tau(i)) / rate(i) : (-lim(i) - tau(i)) / rate(i);
    if (s < expected) {
      expected = s;
      joint = i;
    }
  }
  EXPECT_NEAR(out.sfr_margin.margin_m, expected, 1e-6 * expected);
  EXPECT_EQ(out.sfr_margin.joint, joint);
}

// Property: on a 6-D task the disturbance estimate comes from the
// translational part of x − x0 only. A rotation error alone (soft rotational
// stiffness turns torque ripple into one) yields no direction; with a
// translation beside it the direction is that translation, nothing rotational.
TEST(Controller, EstimatedDirectionOfA6DTaskIgnoresTheRotationError) {
  const RobotModel model = make_lwr4_like();
  ControllerConfig cfg = stiffness_only(model);  // threshold: the default 5 mm
  Controller ctl(model, cfg);
  JointVector q(7);
  q << 0.1, 0.5, -0.2, -1.2, 0.3, 0.6, 0.1;
  EquilibriumPose x0;
  ctl.capture_equilibrium(q, &x0);
  x0.rotation = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()).toRotationMatrix() * x0.rotation;
  ControllerInputs in = inputs_at(q);
  in.equilibrium = x0;
  ctl.reset(q);
  for (int k = 0; k < 500; ++k) ctl.step(in);
  EXPECT_FALSE(ctl.output().has_disturbance_direction) << "0.2 rad of rotation error is not a push";

  in.equilibrium->position_m.y() += 0.02;  // x − x0 = −20 mm along y
  for (int k = 0; k < 500; ++k) ctl.step(in);
  ASSERT_TRUE(ctl.output().has_disturbance_direction);
  Eigen::VectorXd expected = Eigen::VectorXd::Zero(6);
  expected(1) = -1.0;
  EXPECT_LT((ctl.output().disturbance_direction - expected).norm(), 1e-9);
}

// Property: joint-limit avoidance. Outside the zone it adds nothing; inside,
// the bracket of eq. (10) gains −(ω² M_ii depth + 2ω M_ii q̇ᵢ) on that joint
// alone, and the torque it makes still passes the projector: τN = N τ with N
// from nullspace_projector, and J M⁻¹ τN = 0 (no end-effector acceleration).
TEST(Controller, JointLimitAvoidanceActsInTheZoneThroughTheProjector) {
  RobotModel model = make_paper_4link();
  for (auto& j : model.joints) {
    j.limits.position_min = -1.0;
    j.limits.position_max = 1.0;
  }
  ControllerConfig cfg = stiffness_only(model);
  cfg.joint_limit_zone_rad = 0.2;
  cfg.joint_limit_frequency_Hz = 3.0;
  JointVector q(4);
  q << 0.3, 0.5, -0.4, 0.7;  // all inside [−0.8, 0.8]
  JointVector qd(4);
  qd << 0.1, -0.2, 0.5, 0.3;
  {
    Controller ctl(model, cfg);
    ctl.capture_equilibrium(q);
    ControllerInputs in = inputs_at(q);
    in.qd_rad_s = qd;
    EXPECT_EQ(ctl.step(in).tau_nullspace_Nm.cwiseAbs().maxCoeff(), 0.0) << "outside the zone";
  }
  q(2) = -0.9;  // 0.1 rad into the zone below joint 3's lower limit
  Controller ctl(model, cfg);
  ctl.capture_equilibrium(q);
  ControllerInputs in = inputs_at(q);
  in.qd_rad_s = qd;
  const ControllerOutput& out = ctl.step(in);
  ASSERT_EQ(out.status, ControllerStatus::kOk);

  Workspace ws(model);
  forward_kinematics(model, q, ws);
  task_jacobian(model, ws);
  mass_matrix_and_gravity(model, ws);
  const double w = 2.0 * kPi * 3.0;
  const double M33 = ws.M(2, 2);
  JointVector bracket = JointVector::Zero(4);
  bracket(2) = -(w * w * M33 * (-0.1) + 2.0 * w * M33 * qd(2));
  NullspaceWorkspace nws(4, 2);
  JointMatrix N;
  ASSERT_EQ(nullspace_projector(ws.J, ws.M, nws, N), FeasibilityStatus::kOk);
  const JointVector expected = N * bracket;
  ASSERT_GT(expected.norm(), 1e-3);
  EXPECT_LT((out.tau_nullspace_Nm - expected).norm(), 1e-9 * expected.norm());
  const Eigen::VectorXd ee_accel = ws.J * ws.M.llt().solve(Eigen::VectorXd(out.tau_nullspace_Nm));
  EXPECT_LT(ee_accel.norm(), 1e-9 * expected.norm());
}

// Property: any non-finite input, a bad dt, a wrong size or a bad Kc override
// gives its fault status, zero torques (the documented safe output), a counted
// fault — and the next good tick recovers without a jump.
TEST(Controller, BadInputsGiveAFaultStatusAndZeroTorque) {
  const RobotModel model = make_lwr4_like();
  std::mt19937 rng(43);
  Controller ctl(model, everything_on(model));
  const JointVector q = test::random_q(model, rng);
  ctl.capture_equilibrium(q);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    const char* what;
    ControllerStatus expected;
    void (*mutate)(ControllerInputs&, double, double);
  };
  const Case cases[] = {
      {"NaN q", ControllerStatus::kNonFiniteInput, [](ControllerInputs& in, double n, double) { in.q_rad(2) = n; }},
      {"inf qd", ControllerStatus::kNonFiniteInput, [](ControllerInputs& in, double, double i) { in.qd_rad_s(0) = i; }},
      {"NaN tau", ControllerStatus::kNonFiniteInput,
       [](ControllerInputs& in, double n, double) { in.tau_measured_Nm(6) = n; }},
      {"NaN dt", ControllerStatus::kNonFiniteInput, [](ControllerInputs& in, double n, double) { in.dt_s = n; }},
      {"zero dt", ControllerStatus::kBadTimeStep, [](ControllerInputs& in, double, double) { in.dt_s = 0.0; }},
      {"negative dt", ControllerStatus::kBadTimeStep, [](ControllerInputs& in, double, double) { in.dt_s = -1e-3; }},
      {"NaN x0", ControllerStatus::kNonFiniteInput,
       [](ControllerInputs& in, double n, double) {
         EquilibriumPose p;
         p.position_m.x() = n;
         in.equilibrium = p;
       }},
      {"NaN direction", ControllerStatus::kNonFiniteInput,
       [](ControllerInputs& in, double n, double) { in.disturbance_direction = TaskVector::Constant(6, n); }},
      {"short q", ControllerStatus::kSizeMismatch,
       [](ControllerInputs& in, double, double) { in.q_rad = JointVector::Zero(6); }},
      {"3-vector direction", ControllerStatus::kSizeMismatch,
       [](ControllerInputs& in, double, double) { in.disturbance_direction = TaskVector::Ones(3); }},
      {"Kc not SPD", ControllerStatus::kInvalidStiffness,
       [](ControllerInputs& in, double, double) { in.stiffness = TaskMatrix::Identity(6, 6) * -1.0; }},
      {"Kc NaN", ControllerStatus::kNonFiniteInput,
       [](ControllerInputs& in, double n, double) { in.stiffness = TaskMatrix::Constant(6, 6, n); }},
  };
  std::uint64_t faults = 0;
  for (const Case& c : cases) {
    ControllerInputs in = inputs_at(q);
    c.mutate(in, nan, inf);
    const ControllerOutput& out = ctl.step(in);
    EXPECT_EQ(out.status, c.expected) << c.what;
    EXPECT_TRUE(is_fault(out.status)) << c.what;
    EXPECT_EQ(out.tau_command_Nm, JointVector::Zero(7)) << c.what;
    EXPECT_EQ(out.tau_desired_Nm, JointVector::Zero(7)) << c.what;
    EXPECT_EQ(out.counters.faults, ++faults) << c.what;
  }
  // Recovery: the next good tick re-anchors at its q, so τc is the direct form.
  const JointVector q2 = q + test::random_joint_vector(7, 0.05, rng);
  const ControllerOutput& out = ctl.step(inputs_at(q2));
  EXPECT_FALSE(is_fault(out.status)) << to_string(out.status);
  EXPECT_LT((out.tau_stiffness_Nm - out.tau_stiffness_direct_Nm).norm(), 1e-12);
  EXPECT_TRUE(out.tau_command_Nm.allFinite());
  EXPECT_EQ(ctl.reset(JointVector::Constant(7, nan)), ControllerStatus::kNonFiniteInput);
  EXPECT_EQ(ctl.capture_equilibrium(JointVector::Zero(3)), ControllerStatus::kSizeMismatch);
}

// Property: inside the controller, τm follows eq. (12) evaluated by hand from
// its own τd and the measured torques: τm = τd − Kτ (τ − τd) − Kτ̇ τ̇, with τ̇ the
// filtered backward difference (zero on the first tick after a reset).
TEST(Controller, CommandFollowsEquation12) {
  const RobotModel model = make_lwr4_like();
  std::mt19937 rng(47);
  ControllerConfig cfg = stiffness_only(model);
  cfg.torque_gain = test::random_joint_vector(7, 1.0, rng).cwiseAbs();
  cfg.torque_rate_gain_s = test::random_joint_vector(7, 0.01, rng).cwiseAbs();
  cfg.torque_rate_cutoff_Hz = 80.0;
  Controller ctl(model, cfg);
  const JointVector q = test::random_q(model, rng);
  ctl.capture_equilibrium(q + test::random_joint_vector(7, 0.01, rng));
  ctl.reset(q);
  const double dt = 1e-3;
  const double alpha = dt / (dt + 1.0 / (2.0 * kPi * cfg.torque_rate_cutoff_Hz));
  JointVector rate = JointVector::Zero(7);
  JointVector previous;
  for (int k = 0; k < 20; ++k) {
    ControllerInputs in = inputs_at(q);
    in.tau_measured_Nm = test::random_joint_vector(7, 5.0, rng);
    if (k > 0) rate += alpha * ((in.tau_measured_Nm - previous) / dt - rate);
    previous = in.tau_measured_Nm;
    const ControllerOutput& out = ctl.step(in);
    const JointVector& td = out.tau_desired_Nm;
    const JointVector expected = td - cfg.torque_gain.cwiseProduct(in.tau_measured_Nm - td) -
                                 cfg.torque_rate_gain_s.cwiseProduct(rate);
    EXPECT_LT((out.tau_command_Nm - expected).cwiseAbs().maxCoeff(), 1e-9) << "tick " << k;
  }
}

// Property: reset(q) re-anchors eq. (3) at q, so the next tick at q has no
// jump: τc equals the direct form and the difference is zero.
TEST(Controller, ResetReanchorsWithoutAJump) {
  const RobotModel model = make_lwr4_like();
  std::mt19937 rng(53);
  Controller ctl(model, stiffness_only(model));
  const JointVector q0 = test::random_q(model, rng);
  ctl.capture_equilibrium(q0);
  ControllerInputs in = inputs_at(q0);
  const JointVector q1 = q0 + test::random_joint_vector(7, 0.2, rng);
  for (int k = 1; k <= 20; ++k) {
    in.q_rad = q0 + (q1 - q0) * (k / 20.0);
    ctl.step(in);
  }
  ASSERT_GT(ctl.output().incremental_difference_Nm, 1e-6);  // the coarse path drifted
  ASSERT_EQ(ctl.reset(q1), ControllerStatus::kOk);
  const ControllerOutput& out = ctl.step(in);
  EXPECT_LT(out.incremental_difference_Nm, 1e-12);
  EXPECT_LT((out.tau_stiffness_Nm - out.tau_stiffness_direct_Nm).norm(), 1e-12);
  EXPECT_FALSE(out.reanchored);
}

// Property: at a singular pose (arm stretched out, J loses rank, J M⁻¹ Jᵀ is
// singular) the nullspace torque is dropped with kNullspaceUnavailable — not a
// fault — and the rest of the command stays finite and equals the closed form.
TEST(Controller, SingularPoseDropsOnlyTheNullspaceTorque) {
  for (const RobotModel& model : {make_paper_4link(), make_lwr4_like()}) {
    ControllerConfig cfg = everything_on(model);
    cfg.torque_gain.setZero();
    cfg.torque_rate_gain_s.setZero();
    cfg.reanchor_bound_Nm = 1e9;
    Controller ctl(model, cfg);
    const JointVector q = JointVector::Zero(model.dof());  // stretched / all axes aligned
    EquilibriumPose x0;
    ctl.capture_equilibrium(q, &x0);
    EquilibriumPose moved = x0;
    moved.position_m.x() += 1e-3;
    ControllerInputs in = inputs_at(q);
    in.equilibrium = moved;
    in.disturbance_direction = TaskVector::Ones(model.task_dim());
    const ControllerOutput& out = ctl.step(in);
    EXPECT_EQ(out.status, ControllerStatus::kNullspaceUnavailable) << model.name << ": " << to_string(out.status);
    EXPECT_FALSE(is_fault(out.status));
    EXPECT_EQ(out.tau_nullspace_Nm, JointVector::Zero(model.dof())) << model.name;
    EXPECT_TRUE(out.tau_command_Nm.allFinite()) << model.name;
    const JointVector expected = closed_form_torque(model, cfg.stiffness, moved, q, true);
    EXPECT_LT((out.tau_command_Nm - expected).norm(), 1e-9 * (1.0 + expected.norm())) << model.name;
    EXPECT_EQ(out.counters.nullspace_unavailable, 1u);
  }
}

// Property: a zero-length given disturbance direction is not a fault: there is
// just no σ this tick.
TEST(Controller, ZeroDisturbanceDirectionGivesNoSigma) {
  const RobotModel model = make_paper_4link();
  Controller ctl(model, default_controller_config(model));
  JointVector q(4);
  q << 0.3, 0.5, -0.4, 0.7;
  ctl.capture_equilibrium(q);
  ControllerInputs in = inputs_at(q);
  in.disturbance_direction = TaskVector::Zero(2);
  const ControllerOutput& out = ctl.step(in);
  EXPECT_EQ(out.status, ControllerStatus::kOk);
  EXPECT_FALSE(out.has_disturbance_direction);
  EXPECT_EQ(out.sigma_m, 0.0);
}

}  // namespace
}  // namespace stiffrt::core
