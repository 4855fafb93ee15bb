// core::Controller::step, complete, on the 7-DOF LWR-4-like arm (6-D task):
// kinematics, ∂(Jᵀf)/∂q, M and g, projector, damping, SFE axes, σ, nullspace
// gradient, torque loop and predicted SFR margin. Target ≤ 5 µs (Release).
// The model is built here (the same parameters as tests/core/test_models.cpp's
// make_lwr4_like) so the benchmark does not depend on test sources.
#include <benchmark/benchmark.h>

#include <random>

#include "stiffrt/core/control/controller.hpp"

namespace {

using stiffrt::core::Controller;
using stiffrt::core::ControllerConfig;
using stiffrt::core::ControllerInputs;
using stiffrt::core::JointVector;
using stiffrt::core::RobotModel;
using stiffrt::core::TaskVector;

RobotModel lwr4_like() {
  RobotModel m;
  m.name = "lwr4_like_bench";
  const Eigen::Vector3d axes[7] = {Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY(),  Eigen::Vector3d::UnitZ(),
                                   -Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY(),
                                   Eigen::Vector3d::UnitZ()};
  const double offsets_m[7] = {0.31, 0.0, 0.40, 0.0, 0.39, 0.0, 0.078};
  const double limits_Nm[7] = {176, 176, 100, 100, 100, 38, 38};
  const char* const kJointNames[7] = {"j1", "j2", "j3", "j4", "j5", "j6", "j7"};
  const char* const kLinkNames[7] = {"l1", "l2", "l3", "l4", "l5", "l6", "l7"};
  for (int i = 0; i < 7; ++i) {
    stiffrt::core::Joint j;
    j.name = kJointNames[i];
    j.axis = axes[i];
    j.X_parent_joint = Eigen::Isometry3d::Identity();
    j.X_parent_joint.translation() = Eigen::Vector3d(0.0, 0.0, i == 0 ? 0.0 : offsets_m[i - 1]);
    j.limits.position_min = -2.9;
    j.limits.position_max = 2.9;
    j.limits.velocity_max = 2.0;
    j.limits.torque_max_Nm = limits_Nm[i];
    m.joints.push_back(j);
    stiffrt::core::LinkInertia l;
    l.name = kLinkNames[i];
    l.mass_kg = 2.0;
    l.com_m = Eigen::Vector3d(0.0, 0.01, 0.5 * offsets_m[i]);
    l.inertia_com_kgm2 = Eigen::Vector3d(0.02, 0.02, 0.01).asDiagonal();
    m.links.push_back(l);
  }
  m.X_last_tool.translation() = Eigen::Vector3d(0.0, 0.0, 0.078);
  m.task = stiffrt::core::TaskSpace::kPose6D;
  return m;
}

ControllerConfig full_config(const RobotModel& model) {
  ControllerConfig c = stiffrt::core::default_controller_config(model);
  c.damping_ratio = 0.7;
  c.nullspace_gain = 0.5;
  c.nullspace_damping = JointVector::Constant(7, 0.5);
  c.torque_gain = JointVector::Constant(7, 0.5);
  c.torque_rate_gain_s = JointVector::Constant(7, 0.001);
  return c;
}

// range(0): 0 = everything (the figure to quote), 1 = without the per-tick SFE
// eigen-decomposition, 2 = stiffness + damping + gravity + torque loop only
// (no nullspace gradient, no SFE axes): where the time goes.
void BM_ControllerStep7Dof(benchmark::State& state) {
  const RobotModel model = lwr4_like();
  ControllerConfig cfg = full_config(model);
  if (state.range(0) >= 1) cfg.compute_sfe_axes = false;
  if (state.range(0) >= 2) {
    cfg.nullspace_gain = 0.0;
    cfg.nullspace_damping.setZero();
  }
  Controller ctl(model, cfg);
  JointVector q(7);
  q << 0.1, 0.6, -0.3, -1.2, 0.4, 0.8, 0.2;
  ctl.capture_equilibrium(q);
  ControllerInputs in;
  in.q_rad = q;
  in.qd_rad_s = JointVector::Constant(7, 0.05);
  in.tau_measured_Nm = JointVector::Zero(7);
  in.dt_s = 1e-3;
  TaskVector d = TaskVector::Zero(6);
  d(1) = 1.0;
  in.disturbance_direction = d;
  int k = 0;
  for (auto _ : state) {
    // A slow push so that every tick does real work (displacement ≠ 0).
    in.q_rad(1) = q(1) + 1e-5 * (k % 1000);
    ++k;
    benchmark::DoNotOptimize(ctl.step(in).tau_command_Nm.data());
  }
}
BENCHMARK(BM_ControllerStep7Dof)->DenseRange(0, 2)->ArgName("reduced")->Unit(benchmark::kMicrosecond);

}  // namespace
