// The loop's stability bound (core/control/loop_stability.hpp) against a
// computation written here without it: the joint-space closed loop built
// from its continuous form, discretised by a matrix exponential, with the
// delay as copies of the whole state; on the 4-link demo arm and the 7-DOF
// KUKA LWR 4 with drive armature.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>
#include <unsupported/Eigen/MatrixFunctions>

#include "alloc_counter.hpp"
#include "stiffrt/core/control/loop_stability.hpp"
#include "stiffrt/core/model/dynamics.hpp"
#include "stiffrt/core/model/kinematics.hpp"
#include "stiffrt/core/model/model_loader.hpp"

namespace stiffrt::core {
namespace {

using Eigen::MatrixXd;

RobotModel demo_arm() { return load_robot_model(std::string(STIFFRT_CONFIG_DIR) + "/robots/paper_4link.yaml"); }
RobotModel lwr4() { return load_robot_model(std::string(STIFFRT_CONFIG_DIR) + "/robots/kuka_lwr4.yaml"); }

// The whole joint-space loop: M q̈ = τ, τ̇ = (u − τ)/τa (τ = u without a
// lag), u held over the tick, u = −(K q + D q̇) of `delay` ticks ago; the
// step by the matrix exponential of the continuous system augmented with
// the held u; its spectral radius over the eigenvalues not within
// kSlowModeRadius of 1.
double full_loop_radius(const JointMatrix& M, const JointMatrix& K, const JointMatrix& D, const LoopTiming& t) {
  const int n = static_cast<int>(M.rows());
  const bool lag = t.drive_lag_s > 0.0;
  const int p = lag ? 3 * n : 2 * n;  // [q v τ] or [q v]
  const MatrixXd Minv = MatrixXd(M).inverse();
  MatrixXd C = MatrixXd::Zero(p + n, p + n);  // [state | u]
  C.block(0, n, n, n) = MatrixXd::Identity(n, n);
  if (lag) {
    C.block(n, 2 * n, n, n) = Minv;
    C.block(2 * n, 2 * n, n, n) = -MatrixXd::Identity(n, n) / t.drive_lag_s;
    C.block(2 * n, p, n, n) = MatrixXd::Identity(n, n) / t.drive_lag_s;
  } else {
    C.block(n, p, n, n) = Minv;
  }
  const MatrixXd E = (C * t.period_s).exp();
  const MatrixXd Ad = E.topLeftCorner(p, p), Bd = E.topRightCorner(p, n);
  MatrixXd G = MatrixXd::Zero(n, p);
  G.leftCols(n) = K;
  G.middleCols(n, n) = D;
  const int d = t.delay_ticks;
  MatrixXd A = MatrixXd::Zero(p * (d + 1), p * (d + 1));  // the state and d old copies of it
  A.topLeftCorner(p, p) = Ad;
  A.block(0, p * d, p, p) -= Bd * G;
  for (int j = 0; j < d; ++j) A.block(p * (j + 1), p * j, p, p) = MatrixXd::Identity(p, p);
  const Eigen::VectorXcd ev = A.eigenvalues();
  double rho = 0.0;
  for (Eigen::Index i = 0; i < ev.size(); ++i) {
    if (std::abs(ev[i] - 1.0) > kSlowModeRadius) rho = std::max(rho, std::abs(ev[i]));
  }
  return rho;
}

JointVector random_pose(const RobotModel& model, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  JointVector q(model.dof());
  for (int i = 0; i < model.dof(); ++i) {
    const auto& joint = model.joints[static_cast<std::size_t>(i)];
    const double lo = std::max(joint.limits.position_min, -2.5), hi = std::min(joint.limits.position_max, 2.5);
    q[i] = lo + (hi - lo) * u(rng);
  }
  return q;
}

// Property: the check's tick-unit step has the eigenvalues of the loop
// discretised by the matrix exponential, for 0-2 ticks of delay, with and
// without a drive lag, on a 2-D and a 6-D task, with armature.
TEST(LoopStability, StepIsTheMatrixExponentialOfTheContinuousLoop) {
  std::mt19937 rng(11);
  struct Arm {
    RobotModel model;
    TaskMatrix Kc;
    JointVector armature;
  };
  std::vector<Arm> arms;
  arms.push_back({demo_arm(), TaskMatrix::Identity(2, 2) * 2500.0, JointVector::Zero(4)});
  TaskMatrix kc6 = TaskMatrix::Zero(6, 6);
  kc6.diagonal() << 3000, 3000, 3000, 300, 300, 300;
  JointVector armature(7);
  armature << 0.2, 0.2, 0.1, 0.1, 0.05, 0.03, 0.03;
  arms.push_back({lwr4(), kc6, armature});
  int compared = 0, unstable = 0;
  for (const Arm& arm : arms) {
    ControllerConfig config = default_controller_config(arm.model);
    config.damping_ratio = 0.7;
    for (const double lag_s : {0.0, 0.5e-3}) {
      for (int d = 0; d <= 2; ++d) {
        LoopTiming t;
        t.delay_ticks = d;
        t.drive_lag_s = lag_s;
        StiffnessStability check(arm.model, config, t, arm.armature);
        for (int k = 0; k < 4; ++k) {
          const JointVector q = random_pose(arm.model, rng);
          for (const double scale : {0.3, 1.0, 3.0}) {
            const LoopStability& s = check.evaluate(q, nullptr, arm.Kc, scale);
            if (s.status != FeasibilityStatus::kOk) continue;  // a singular pose
            const LawGains& g = check.gains();
            const double reference = full_loop_radius(g.M, g.K_q, g.D_q, t);
            EXPECT_NEAR(s.spectral_radius, reference, 1e-7 * std::max(1.0, reference))
                << "dof " << arm.model.dof() << " lag " << lag_s << " delay " << d << " scale " << scale;
            ++compared;
            unstable += reference >= 1.0;
          }
        }
      }
    }
  }
  EXPECT_GT(compared, 100);
  EXPECT_GT(unstable, 5);  // the comparison covers both sides of the boundary
  EXPECT_LT(unstable, compared - 5);
}

// Property: the bisection's s* is where the loop's stability ends (the
// reference radius crosses 1 there), and it scales as 1/Kc.
TEST(LoopStability, CriticalScaleIsWhereTheLoopLosesStability) {
  const RobotModel model = demo_arm();
  ControllerConfig config = default_controller_config(model);
  config.damping_ratio = 0.7;
  LoopTiming t;
  t.drive_lag_s = 0.5e-3;
  StiffnessStability check(model, config, t);
  const TaskMatrix Kc = TaskMatrix::Identity(2, 2) * 1000.0;
  std::mt19937 rng(3);
  for (int k = 0; k < 5; ++k) {
    JointVector q(4);
    if (k == 0) {
      q << 0.3, 0.6, 0.6, 0.6;  // config/demo_4link_sim.yaml's initial_q
    } else {
      q = random_pose(model, rng);
    }
    const double s = check.critical_scale(q, nullptr, Kc);
    ASSERT_TRUE(std::isfinite(s) && s > 0.0) << q.transpose();
    for (const double f : {0.98, 1.02}) {
      ASSERT_EQ(check.evaluate(q, nullptr, Kc, f * s).status, FeasibilityStatus::kOk);
      const LawGains& g = check.gains();
      EXPECT_EQ(full_loop_radius(g.M, g.K_q, g.D_q, t) < 1.0, f < 1.0) << "pose " << q.transpose() << " x " << f;
    }
    EXPECT_NEAR(check.critical_scale(q, nullptr, 2.0 * Kc) * 2.0 / s, 1.0, 1e-5);
  }
}

// Property: K_q is −∂τ/∂q of the spring law τ(q) = J(q)ᵀ Kc (x0 − x(q)),
// load term included (central differences at a displaced x0).
TEST(LoopStability, StiffnessIsTheDerivativeOfTheSpringTorque) {
  const RobotModel model = demo_arm();
  StiffnessStability check(model, default_controller_config(model), LoopTiming{});
  JointVector q(4);
  q << 0.3, 0.6, 0.6, 0.6;
  EquilibriumPose x0;
  Workspace ws(model);
  forward_kinematics(model, q, ws);
  x0.position_m.head(2) = ws.x.head(2) + Eigen::Vector2d(0.02, -0.03);  // a push of a few cm
  TaskMatrix Kc(2, 2);
  Kc << 1500, 200, 200, 900;
  check.evaluate(q, &x0, Kc);
  const auto torque = [&](const JointVector& qq) {
    forward_kinematics(model, qq, ws);
    task_jacobian(model, ws);
    TaskVector e;
    Controller::task_error(model.task, x0, ws, e);
    return JointVector(ws.J.transpose() * (Kc * e));
  };
  const double h = 1e-6;
  JointMatrix K_fd(4, 4);
  for (int j = 0; j < 4; ++j) {
    JointVector qp = q, qm = q;
    qp[j] += h;
    qm[j] -= h;
    K_fd.col(j) = -(torque(qp) - torque(qm)) / (2.0 * h);
  }
  EXPECT_LT((check.gains().K_q - K_fd).cwiseAbs().maxCoeff(), 1e-5 * K_fd.cwiseAbs().maxCoeff())
      << check.gains().K_q << "\n\n" << K_fd;
}

// Property: the plant's inertia is the model's M(q) plus the armature on its
// diagonal, and on the LWR 4's light wrist that decides: the paper's Kc is
// unstable on the bare links and holds with the drives' reflected inertia.
TEST(LoopStability, ArmatureIsOnThePlantsDiagonalAndDecidesTheLightWrist) {
  const RobotModel model = lwr4();
  ControllerConfig config = default_controller_config(model);
  config.damping_ratio = 0.3;  // config/paper_lwr4_experiment_sim.yaml
  TaskMatrix Kc = TaskMatrix::Zero(6, 6);
  Kc.diagonal() << 3000, 3000, 3000, 300, 300, 300;
  JointVector armature(7);
  armature << 0.2, 0.2, 0.1, 0.1, 0.05, 0.03, 0.03;
  LoopTiming t;
  t.drive_lag_s = 0.5e-3;
  JointVector q(7);
  q << -1.0769, -0.2321, 0.3927, -0.7487, -1.6284, 0.9250, -0.6632;  // its start pose
  StiffnessStability bare(model, config, t), geared(model, config, t, armature);
  ASSERT_EQ(geared.evaluate(q, nullptr, Kc).status, FeasibilityStatus::kOk);
  Workspace ws(model);
  forward_kinematics(model, q, ws);
  mass_matrix_and_gravity(model, ws);
  JointMatrix expected = ws.M;
  expected.diagonal() += armature;
  EXPECT_LT((geared.gains().M - expected).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_FALSE(bare.holds(q, nullptr, Kc, 1.0));
  EXPECT_TRUE(geared.holds(q, nullptr, Kc, 1.5));
}

// Property: the check runs without touching the heap (it is called from the
// loop when a stiffness command arrives).
TEST(LoopStability, EvaluateAndHoldsDoNotAllocate) {
  const RobotModel model = demo_arm();
  LoopTiming t;
  t.drive_lag_s = 0.5e-3;
  StiffnessStability check(model, default_controller_config(model), t);
  JointVector q(4);
  q << 0.3, 0.6, 0.6, 0.6;
  const TaskMatrix Kc = TaskMatrix::Identity(2, 2) * 1000.0;  // the demo's, s* about 4.6 here
  EquilibriumPose x0;  // 5 mm from the tool: a small load term
  Workspace ws(model);
  forward_kinematics(model, q, ws);
  x0.position_m.head(2) = ws.x.head(2) + Eigen::Vector2d(0.005, 0.0);
  test::AllocationCounter counter;
  const double r1 = check.evaluate(q, nullptr, Kc).spectral_radius;
  const double r2 = check.evaluate(q, &x0, Kc).spectral_radius;
  const bool held = check.holds(q, &x0, Kc, 1.5);
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_GT(r1, 0.0);
  EXPECT_LT(r1, 1.0);
  EXPECT_GT(r2, 0.0);
  EXPECT_TRUE(held);
}

// Property: an undamped stiffness (ζ = 0) behind the delay and nonsense
// inputs or timing are refused; nonsense is kNonFinite, never "stable".
TEST(LoopStability, RefusesWhatNoLoopHolds) {
  const RobotModel model = demo_arm();
  ControllerConfig config = default_controller_config(model);
  config.damping_ratio = 0.0;
  JointVector q(4);
  q << 0.3, 0.6, 0.6, 0.6;
  const TaskMatrix Kc = TaskMatrix::Identity(2, 2) * 1000.0;
  StiffnessStability undamped(model, config, LoopTiming{});
  EXPECT_FALSE(undamped.holds(q, nullptr, Kc, 1.0));
  EXPECT_GE(undamped.evaluate(q, nullptr, Kc).spectral_radius, 1.0);
  config.damping_ratio = 0.7;
  for (LoopTiming bad : {LoopTiming{0.0, 1, 0.0}, LoopTiming{1e-3, kMaxLoopDelayTicks + 1, 0.0},
                         LoopTiming{1e-3, 1, -1.0}, LoopTiming{1e-3, 1, std::nan("")}}) {
    StiffnessStability check(model, config, bad);
    EXPECT_EQ(check.evaluate(q, nullptr, Kc).status, FeasibilityStatus::kNonFinite);
    EXPECT_FALSE(check.holds(q, nullptr, Kc, 1.0));
  }
  StiffnessStability check(model, config, LoopTiming{});
  JointVector nan_q = q;
  nan_q[2] = std::nan("");
  EXPECT_EQ(check.evaluate(nan_q, nullptr, Kc).status, FeasibilityStatus::kNonFinite);
  EXPECT_EQ(check.evaluate(q, nullptr, Kc, -1.0).status, FeasibilityStatus::kNonFinite);
  EXPECT_EQ(check.critical_scale(nan_q, nullptr, Kc), 0.0);
}

}  // namespace
}  // namespace stiffrt::core
