// Closed loop in lockstep against the in-process simulated robot, on the
// ready configs. Every expected value comes from the model (core's
// kinematics and SFE functions) or from the simulator's ground truth — never
// from what the runtime reports about itself.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "bus_log.hpp"
#include "lockstep_harness.hpp"
#include "stiffrt/core/model/dynamics.hpp"
#include "stiffrt/core/model/kinematics.hpp"
#include "stiffrt/core/feasibility/sfe.hpp"
#include "stiffrt/core/feasibility/sfp.hpp"
#include "stiffrt/core/model/workspace.hpp"

namespace stiffrt::firmware_rt::test {
namespace {

using Vector6 = Eigen::Matrix<double, 6, 1>;

// [Δp; rotation vector of R·R_refᵀ] of the tool, world frame: the task
// displacement of a pose_6d task.
Vector6 pose_displacement(const Eigen::Isometry3d& X, const Eigen::Isometry3d& ref) {
  Vector6 d;
  d.head<3>() = X.translation() - ref.translation();
  const Eigen::AngleAxisd aa(X.linear() * ref.linear().transpose());
  d.tail<3>() = aa.angle() * aa.axis();
  return d;
}

// Independent feasibility figures at a joint configuration, from core.
struct Feasibility {
  double sigma_m = 0.0;       // eq. (8) along d
  double sfp_extent_m = 0.0;  // linearised region along d
};

Feasibility feasibility_at(const core::RobotModel& model, const core::JointVector& q, const core::TaskMatrix& Kc,
                           const core::TaskVector& d) {
  core::Workspace ws(model);
  core::forward_kinematics(model, q, ws);
  core::task_jacobian(model, ws);
  const core::JointVector w = core::torque_scaling(model.torque_limits());
  core::TaskMatrix A;
  EXPECT_EQ(core::sfe_matrix(ws.J, Kc, w, A), core::FeasibilityStatus::kOk);
  Feasibility f;
  EXPECT_EQ(core::sfe_sigma(A, d, f.sigma_m), core::FeasibilityStatus::kOk);
  int joint = -1;
  EXPECT_EQ(core::sfp_extent(ws.J, Kc, w, d, f.sfp_extent_m, joint), core::FeasibilityStatus::kOk);
  return f;
}

// Predicted SFR margin along d at the true state. core's margin takes the
// torque in the paper's sign (τ = Jᵀ Kc δx, δx along the push), which at
// quasi-static balance is Jᵀ f_ext = the simulator's τ_external (the motor
// torque is its negative).
double sfr_margin_at(const core::RobotModel& model, const core::JointVector& q, const core::TaskMatrix& Kc,
                     const core::JointVector& tau_now, const core::TaskVector& d) {
  core::Workspace ws(model);
  core::forward_kinematics(model, q, ws);
  core::task_jacobian(model, ws);
  core::SfrMargin margin;
  EXPECT_EQ(core::predicted_sfr_margin(ws.J, Kc, model.torque_limits(), tau_now, d, nullptr, nullptr, margin),
            core::FeasibilityStatus::kOk);
  return margin.margin_m;
}

bool run_until_active(LockstepRun& run) {
  return run.tick_until([&] { return run.mode() == Mode::kActive; }, 10000);
}


// --- under gravity, no disturbance -------------------------------------------

RuntimeConfig lwr4_config() { return load_runtime_config(ready_config("demo_lwr4_sim.yaml")); }

// The LWR 4 under gravity, nothing pushing: from activation on, the tool
// stays where it was while gravity loads the joints with tens of N·m — so
// gravity compensation and the stiffness law hold it. Position within 1 mm;
// orientation within the static error the MIT codec allows: its truncating
// 12-bit torque field biases each joint by up to one LSB, which the (soft)
// rotational stiffness turns into 2·LSB_max / Kc_rot,min at most.
TEST(ClosedLoop, UnderGravityTheToolStaysAtTheEquilibrium) {
  LockstepRun run(lwr4_config());
  run.sim().set_environment(sim_bus::EnvironmentConfig{});  // kind none
  ASSERT_TRUE(run_until_active(run)) << "never active";
  const Eigen::Isometry3d X_ref = run.truth().X_W_tool;

  core::Workspace ws(run.runtime().model());
  core::gravity_torque(run.runtime().model(), run.truth().q, ws);
  EXPECT_GT(ws.g.norm(), 10.0) << "the pose must load the joints with gravity for this test to mean anything";

  double max_dp = 0.0, max_dr = 0.0;
  for (int i = 0; i < 3000; ++i) {
    ASSERT_TRUE(run.tick());
    ASSERT_EQ(run.mode(), Mode::kActive);
    const Vector6 d = pose_displacement(run.truth().X_W_tool, X_ref);
    max_dp = std::max(max_dp, d.head<3>().norm());
    max_dr = std::max(max_dr, d.tail<3>().norm());
  }
  double lsb_max = 0.0;
  for (const auto& joint : load_joint_map_config(run.runtime().config()).joints) {
    lsb_max = std::max(lsb_max, torque_lsb_Nm(joint));
  }
  const auto& K = run.runtime().config().controller.stiffness;
  const double k_rot_min = K.diagonal().tail<3>().minCoeff();
  EXPECT_LT(max_dp, 1e-3);
  EXPECT_LT(max_dr, 2.0 * lsb_max / k_rot_min) << "LSB " << lsb_max << " N·m, Kc_rot " << k_rot_min << " N·m/rad";
}

// Realised stiffness on the 4-link arm: a constant 3 N force on the tool
// displaces it by Kc⁻¹ f (static equilibrium of f_ext + Kc (x0 − x) = 0). Kc
// is made anisotropic and coupled so that the answer is not parallel to f;
// the nullspace gradient is switched off so the measurement is the
// stiffness law alone.
TEST(ClosedLoop, RealisedStiffnessMatchesKc) {
  RuntimeConfig config = load_runtime_config(ready_config("demo_4link_sim.yaml"));
  StiffnessMatrix K(2, 2);
  K << 1000, 250, 250, 500;
  config.controller.stiffness = K;
  config.controller.nullspace.gain = 0.0;
  LockstepRun run(config);
  run.sim().set_environment(sim_bus::EnvironmentConfig{});
  ASSERT_TRUE(run_until_active(run));
  run.run_ticks(300);
  // The tool vibrates by a few 0.1 mm with the sensor noise and the one-tick
  // bus latency: positions are 200-tick means.
  const auto mean_tool_xy = [&run](int ticks) {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (int i = 0; i < ticks; ++i) {
      run.tick();
      sum += run.truth().X_W_tool.translation().head<2>();
    }
    return Eigen::Vector2d(sum / ticks);
  };
  const Eigen::Vector2d x_ref = mean_tool_xy(200);

  const Eigen::Vector3d direction = Eigen::Vector3d(0.6, 0.8, 0.0);
  sim_bus::EnvironmentConfig push;
  push.kind = sim_bus::EnvironmentKind::kForce;
  push.direction_W = direction;
  push.profile.shape = sim_bus::ProfileShape::kConstant;
  push.profile.amplitude = 3.0;
  push.profile.start_s = run.truth().time_s;
  run.sim().set_environment(push);
  run.run_ticks(3000);
  const Eigen::Vector2d x_before = mean_tool_xy(200);
  const Eigen::Vector2d x_end = mean_tool_xy(200);
  ASSERT_EQ(run.mode(), Mode::kActive);
  EXPECT_LT((x_end - x_before).norm(), 1e-4) << "not settled (2 % of the displacement)";

  const Eigen::Vector2d f = run.truth().f_ext_W.head<2>();
  ASSERT_NEAR((f - 3.0 * direction.head<2>()).norm(), 0.0, 1e-9);
  const Eigen::Vector2d expected = K.fullPivLu().solve(f);
  const Eigen::Vector2d measured = x_end - x_ref;
  EXPECT_LT((measured - expected).norm(), 0.03 * expected.norm())
      << "measured δx " << measured.transpose() << ", Kc⁻¹f " << expected.transpose();
  // The same displacement is not what an isotropic stiffness would give.
  EXPECT_GT((expected - f / 750.0).norm(), 0.2 * expected.norm());
}

// --- with a disturbance along a direction --------------------------------------

RuntimeConfig four_link_config() { return load_runtime_config(ready_config("demo_4link_sim.yaml")); }

struct PushOutcome {
  core::JointVector q_active, q_final;
  Eigen::Vector2d x0, x_final, f_ext;
  core::JointVector tau_external;
  bool settled = false;
  double tool_drift_m = 0.0;  // tool motion over the last 200 ms
};

// The ready 4-link config pushes along its configured direction; run it to
// the end of the push profile plus three seconds for the optimisation.
PushOutcome run_push(RuntimeConfig config) {
  LockstepRun run(config);
  PushOutcome out;
  EXPECT_TRUE(run_until_active(run));
  out.q_active = run.truth().q;
  out.x0 = run.truth().X_W_tool.translation().head<2>();
  const auto& env = run.sim().environment();
  EXPECT_NE(env.kind, sim_bus::EnvironmentKind::kNone) << "the ready config must push";
  double end_s = env.profile.start_s + 1.0;
  if (env.profile.shape == sim_bus::ProfileShape::kRamp && env.profile.rate_per_s > 0) {
    end_s += std::abs(env.profile.amplitude) / env.profile.rate_per_s;
  }
  // Quasi-static at the tool: over the last 200 ms it moved less than 0.2 mm
  // (the redundant joints may still turn — that motion moves no tool point —
  // and the tool vibrates by microns with the sensor noise).
  Eigen::Vector2d x_before = out.x0;
  bool before_taken = false;
  while (run.truth().time_s < end_s + 2.0) {
    if (!run.tick()) break;
    EXPECT_EQ(run.mode(), Mode::kActive);
    if (run.mode() != Mode::kActive) break;
    if (!before_taken && run.truth().time_s >= end_s + 1.8) {
      x_before = run.truth().X_W_tool.translation().head<2>();
      before_taken = true;
    }
  }
  out.q_final = run.truth().q;
  out.x_final = run.truth().X_W_tool.translation().head<2>();
  out.f_ext = run.truth().f_ext_W.head<2>();
  out.tau_external = run.truth().tau_external;
  out.tool_drift_m = (out.x_final - x_before).norm();
  out.settled = before_taken && out.tool_drift_m < 2e-4;
  return out;
}

core::TaskVector push_direction(const RuntimeConfig& config) {
  LockstepRun probe(config);
  const Eigen::Vector3d d = probe.sim().environment().direction_W;
  core::TaskVector v(2);
  v << d.x(), d.y();
  return v.normalized();
}

// The paper's claim on its 4-link arm (Sec. V-A, Fig. 6/7): pushed along d,
// the redundant joints turn so that σ along d (eq. 8) grows; the end effector
// still obeys f = Kc (x − x0); and at the end the predicted SFR margin along d
// (what is left of the region under the push) is larger than the same push
// leaves without the nullspace optimisation. Not asserted, because it is not
// so: that the margin under load exceeds the unloaded margin at activation —
// the push uses up more (6.7 mm) than the region grows (about 1 mm) here.
TEST(ClosedLoop, PushRaisesSigmaKeepsTheStiffnessLawAndGrowsTheSfrMargin) {
  const RuntimeConfig with = four_link_config();
  RuntimeConfig without = with;
  without.controller.nullspace.gain = 0.0;
  const core::TaskVector d = push_direction(with);
  const core::TaskMatrix Kc = with.controller.stiffness;
  const core::RobotModel model = LockstepRun(with).runtime().model();

  const PushOutcome a = run_push(with);
  const PushOutcome b = run_push(without);
  ASSERT_TRUE(a.settled && b.settled) << "tool drift over the last 200 ms [m]: with " << a.tool_drift_m
                                      << ", without " << b.tool_drift_m;

  const Feasibility start = feasibility_at(model, a.q_active, Kc, d);
  const Feasibility end = feasibility_at(model, a.q_final, Kc, d);
  const Feasibility end_without = feasibility_at(model, b.q_final, Kc, d);
  EXPECT_GT(end.sigma_m, 1.05 * start.sigma_m) << "σ along the push did not grow";
  EXPECT_GT(end.sigma_m, end_without.sigma_m);
  // The region the arm can be pushed through along d, from where it stands
  // (the SFP extent, eq. 5 linearised), grows too.
  EXPECT_GT(end.sfp_extent_m, start.sfp_extent_m);

  // Stiffness law at the end of the push: the environment's force is what
  // the spring Kc (x − x0) balances — along the push within 5 %, in full
  // within 10 % (the still-turning redundant joints leave a small force
  // across the push through damping and Coriolis terms).
  const Eigen::Vector2d spring = Kc * (a.x_final - a.x0);
  const Eigen::Vector2d d2(d(0), d(1));
  EXPECT_GT(a.f_ext.norm(), 1.0) << "the push must load the arm";
  EXPECT_NEAR(spring.dot(d2), a.f_ext.dot(d2), 0.05 * a.f_ext.norm())
      << "Kc(x − x0) = " << spring.transpose() << ", f_ext = " << a.f_ext.transpose();
  EXPECT_LT((spring - a.f_ext).norm(), 0.10 * a.f_ext.norm())
      << "Kc(x − x0) = " << spring.transpose() << ", f_ext = " << a.f_ext.transpose();

  const double margin_with = sfr_margin_at(model, a.q_final, Kc, a.tau_external, d);
  const double margin_without = sfr_margin_at(model, b.q_final, Kc, b.tau_external, d);
  EXPECT_GT(margin_with, margin_without) << "the nullspace optimisation must leave more room along the push";
  EXPECT_GT(end.sfp_extent_m, end_without.sfp_extent_m);
}

// --- the README's LWR 4 demo: the direction is estimated, the load constant --

// Margin along d at the true state, counted as the runtime counts it: on the
// quasi-static joint torque the motors hold — the push (τ_external = Jᵀ f_ext,
// from the simulator) and gravity, in the paper's sign Jᵀ f_ext − g(q).
double loaded_margin_at(const core::RobotModel& model, const core::JointVector& q, const core::TaskMatrix& Kc,
                        const core::JointVector& tau_external, const core::TaskVector& d) {
  core::Workspace ws(model);
  core::gravity_torque(model, q, ws);
  return sfr_margin_at(model, q, Kc, tau_external - ws.g, d);
}

struct Lwr4Push {
  core::JointVector q_loaded, q_final;  // when the push reached its plateau; at the end
  core::JointVector tau_ext_loaded, tau_ext_final;
  Eigen::Vector3d x0, x_final, f_loaded, f_final;
  core::TaskVector estimated_direction;
  bool stayed_active = true;
};

// The demo as configured: the push ramps to its plateau, then the
// optimisation has until t = 20 s at that constant load.
Lwr4Push run_lwr4_push(const RuntimeConfig& config) {
  LockstepRun run(config);
  Lwr4Push out;
  EXPECT_TRUE(run_until_active(run));
  out.x0 = run.truth().X_W_tool.translation();
  const auto& env = run.sim().environment();
  const double plateau_s = env.profile.start_s + std::abs(env.profile.amplitude) / env.profile.rate_per_s;
  bool loaded = false;
  while (run.truth().time_s < 20.0) {
    if (!run.tick() || run.mode() != Mode::kActive) {
      out.stayed_active = false;
      break;
    }
    if (!loaded && run.truth().time_s >= plateau_s) {
      loaded = true;
      out.q_loaded = run.truth().q;
      out.tau_ext_loaded = run.truth().tau_external;
      out.f_loaded = run.truth().f_ext_W;
    }
  }
  out.q_final = run.truth().q;
  out.tau_ext_final = run.truth().tau_external;
  out.x_final = run.truth().X_W_tool.translation();
  out.f_final = run.truth().f_ext_W;
  out.estimated_direction = run.runtime().controller().output().disturbance_direction;
  return out;
}

// Issue 6's main claim on the README's demo: the LWR 4 is pushed down; with
// no direction configured, the controller finds it from the deviation
// (translation only, though the soft rotational stiffness lets the flange
// turn), the nullspace optimisation raises σ along it, the flange stays on
// the stiffness law, and the predicted SFR margin along the push — at the
// same constant load, gravity included — grows, more than it does without
// the optimisation.
TEST(ClosedLoop, Lwr4DemoEstimatesThePushAndGrowsSigmaAndTheSfrMarginAtConstantLoad) {
  const RuntimeConfig with = lwr4_config();
  ASSERT_TRUE(with.controller.disturbance_direction.empty()) << "the demo must estimate the direction";
  RuntimeConfig without = with;
  without.controller.nullspace.gain = 0.0;
  const core::RobotModel model = LockstepRun(with).runtime().model();
  const core::TaskMatrix Kc = with.controller.stiffness;
  core::TaskVector d = core::TaskVector::Zero(6);
  {
    LockstepRun probe(with);
    d.head<3>() = probe.sim().environment().direction_W.normalized();
  }

  const Lwr4Push a = run_lwr4_push(with);
  const Lwr4Push b = run_lwr4_push(without);
  ASSERT_TRUE(a.stayed_active && b.stayed_active);
  ASSERT_EQ(a.q_loaded.size(), 7);

  EXPECT_LT((a.estimated_direction - d).norm(), 0.05) << "estimated " << a.estimated_direction.transpose();

  const Feasibility loaded = feasibility_at(model, a.q_loaded, Kc, d);
  const Feasibility end = feasibility_at(model, a.q_final, Kc, d);
  const Feasibility end_without = feasibility_at(model, b.q_final, Kc, d);
  EXPECT_GT(end.sigma_m, 1.1 * loaded.sigma_m) << "σ along the push did not grow";
  EXPECT_GT(end.sigma_m, 1.1 * end_without.sigma_m);

  // Same load at both instants (the plateau), so the margins compare poses.
  ASSERT_LT((a.f_loaded - a.f_final).norm(), 1e-9 * a.f_final.norm());
  const double margin_loaded = loaded_margin_at(model, a.q_loaded, Kc, a.tau_ext_loaded, d);
  const double margin_end = loaded_margin_at(model, a.q_final, Kc, a.tau_ext_final, d);
  const double margin_end_without = loaded_margin_at(model, b.q_final, Kc, b.tau_ext_final, d);
  EXPECT_GT(margin_end, 1.15 * margin_loaded) << "margin at the plateau " << margin_loaded << " m, at the end "
                                              << margin_end << " m";
  EXPECT_GT(margin_end, margin_end_without);

  // Stiffness law: the push displaces the flange by Kc_pos⁻¹ f, within 5 %.
  const Eigen::Vector3d spring = Kc.topLeftCorner<3, 3>() * (a.x_final - a.x0);
  EXPECT_GT(a.f_final.norm(), 10.0);
  EXPECT_LT((spring - a.f_final).norm(), 0.05 * a.f_final.norm())
      << "Kc(x − x0) = " << spring.transpose() << ", f_ext = " << a.f_final.transpose();
}

// Joint-limit avoidance (controller.nullspace.joint_limit_zone_rad): pushed
// diagonally, (x + z)/√2, the LWR's σ climb drives joint 5 toward its −170°
// limit. With the avoidance the self-motion stops short of every limit and
// the run stays active for 20 s, σ still grown; without it the same run
// faults on joint 5's position limit.
struct DiagonalPush {
  bool stayed_active = true;
  std::string fault;
  double closest_to_limit_rad = 1e9;  // over the run, over the joints
  double sigma_start_m = 0.0, sigma_end_m = 0.0;
};

DiagonalPush run_diagonal_push(double zone_rad) {
  RuntimeConfig config = lwr4_config();
  config.controller.disturbance_direction = {1.0, 0.0, 1.0, 0.0, 0.0, 0.0};
  config.controller.nullspace.joint_limit_zone_rad = zone_rad;
  LockstepRun run(config);
  sim_bus::EnvironmentConfig env = run.sim().environment();
  env.direction_W = Eigen::Vector3d(1.0, 0.0, 1.0).normalized();
  run.sim().set_environment(env);
  const core::RobotModel& model = run.runtime().model();
  core::TaskVector d = core::TaskVector::Zero(6);
  d.head<3>() = env.direction_W;
  DiagonalPush out;
  EXPECT_TRUE(run_until_active(run));
  out.sigma_start_m = feasibility_at(model, run.truth().q, config.controller.stiffness, d).sigma_m;
  while (run.truth().time_s < 20.0) {
    if (!run.tick() || run.mode() != Mode::kActive) {
      out.stayed_active = false;
      const auto faults = run.runtime().summary().faults;
      if (!faults.empty()) out.fault = faults.front().reason;
      break;
    }
    for (int i = 0; i < model.dof(); ++i) {
      const auto& lim = model.joints[static_cast<std::size_t>(i)].limits;
      const double qi = run.truth().q[i];
      out.closest_to_limit_rad = std::min({out.closest_to_limit_rad, lim.position_max - qi, qi - lim.position_min});
    }
  }
  out.sigma_end_m = feasibility_at(model, run.truth().q, config.controller.stiffness, d).sigma_m;
  return out;
}

TEST(ClosedLoop, NullspaceStopsShortOfJointLimits) {
  const DiagonalPush with = run_diagonal_push(0.2);
  EXPECT_TRUE(with.stayed_active) << with.fault;
  EXPECT_GT(with.closest_to_limit_rad, 0.1);
  EXPECT_GT(with.sigma_end_m, 1.05 * with.sigma_start_m);

  const DiagonalPush without = run_diagonal_push(0.0);
  EXPECT_FALSE(without.stayed_active) << "the test pose must reach a limit without the avoidance";
  EXPECT_NE(without.fault.find("position"), std::string::npos) << without.fault;
}

}  // namespace
}  // namespace stiffrt::firmware_rt::test
