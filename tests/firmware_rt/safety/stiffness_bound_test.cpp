// The loop's stability bound on Kc (stiffness_guard.hpp, core's
// loop_stability.hpp), in closed loop: the runtime in lockstep against the
// simulated 4-link demo arm, whose drives lag their torque by 0.5 ms. The
// critical Kc comes from core's check at the demo's start pose; what the arm
// does comes from the simulator's ground truth.
#include <gtest/gtest.h>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>

#include "lockstep_harness.hpp"
#include "stiffrt/core/control/loop_stability.hpp"
#include "stiffrt/core/model/model_loader.hpp"
#include "stiffrt/firmware_rt/safety/command_validation.hpp"
#include "stiffrt/firmware_rt/configuration/controller_settings.hpp"

namespace stiffrt::firmware_rt::test {
namespace {

RuntimeConfig demo(double kc_N_m, double margin, double lag_s) {
  RuntimeConfig c = load_runtime_config(ready_config("demo_4link_sim.yaml"));
  c.controller.stiffness = StiffnessMatrix::Identity(2, 2) * kc_N_m;
  c.limits.stiffness_stability_margin = margin;
  c.limits.drive_torque_lag_s = lag_s;
  return c;
}

core::JointVector demo_start_pose() {
  core::JointVector q(4);
  q << 0.3, 0.6, 0.6, 0.6;  // config/demo_4link_sim.yaml: simulation.initial_q
  return q;
}

// The isotropic Kc at which the loop loses stability at the start pose, with
// the simulated drives' real lag (0.5 ms).
double critical_kc_N_m() {
  const RuntimeConfig c = demo(1000.0, 1.0, 0.5e-3);
  const core::RobotModel model = core::load_robot_model(c.robot_model_path);
  core::StiffnessStability check(model, make_controller_config(c, model), loop_timing(c), drive_armature(c, model));
  return check.critical_scale(demo_start_pose(), nullptr, core::TaskMatrix::Identity(2, 2) * 1000.0) * 1000.0;
}

struct Motion {
  double max_speed_rad_s = 0.0;  // largest |q̇| of any joint, ground truth
  double late_max_speed_rad_s = 0.0;  // the same over the last 1000 ticks: settled, or still ringing
  int saturated_ticks = 0;       // ticks with some joint's applied torque at its limit
  bool faulted = false;
};

// Runs to active, then `ticks` more, watching the simulated arm.
Motion run_active(LockstepRun& run, int ticks) {
  Motion m;
  EXPECT_TRUE(run.tick_until([&] { return run.mode() == Mode::kActive; }, 5000));
  const auto limits = run.runtime().model().torque_limits();
  for (int k = 0; k < ticks && run.tick(); ++k) {
    const auto& t = run.truth();
    m.max_speed_rad_s = std::max(m.max_speed_rad_s, t.qd.cwiseAbs().maxCoeff());
    if (k >= ticks - 1000) m.late_max_speed_rad_s = std::max(m.late_max_speed_rad_s, t.qd.cwiseAbs().maxCoeff());
    bool sat = false;
    for (int j = 0; j < limits.size(); ++j) sat = sat || std::abs(t.tau_applied[j]) >= 0.999 * limits[j];
    m.saturated_ticks += sat;
    if (run.mode() == Mode::kFault) {
      m.faulted = true;
      break;
    }
  }
  return m;
}

// The demo made the linear loop the check models: its torque-rate limit
// lifted (limits.torque_rate_Nm_s is a slew limit, a nonlinearity whose phase
// lag grows with the amplitude: at the demo's 200 N·m/s the arm loses
// 3600 N/m, which the linear loop holds; the margin covers it, and the next
// test shows what is admitted holds with the limit in place), no friction
// (it bounds a growing oscillation to a limit cycle), no torque noise, no
// nullspace optimiser (it turns the arm for as long as σ grows), and for the
// environment a 5 N step along +y at t = 1 s: a stable loop settles after it.
RuntimeConfig linear_demo(double kc_N_m, double lag_s) {
  RuntimeConfig c = demo(kc_N_m, 1.0, lag_s);
  c.limits.torque_rate_Nm_s = 1e6;
  c.controller.nullspace.gain = 0.0;
  YAML::Node sim = YAML::Load(c.simulation_yaml);
  sim["friction"]["enabled"] = false;
  sim["sensors"]["torque_noise_Nm"] = 0.0;
  sim["environment"] = YAML::Load("{type: force, direction: [0, 1, 0], profile: constant, amplitude: 5.0, start_s: 1.0}");
  YAML::Emitter out;
  out << sim;
  c.simulation_yaml = out.c_str();
  return c;
}

// Property: the bound sits where the loop's stability ends. With the margin
// at 1, 0.9 of the critical Kc is admitted and the arm stays calm after the
// step; 1.2 of it (admitted only by a guard told the drives have no lag)
// rings several times harder in the last second of the run. (The MIT
// feedback's position quantum, 3.8e-4 rad, keeps a small hunting cycle alive
// at every Kc, its amplitude growing with Kc: measured in this setup, the
// last second's peak speed is 0.16 rad/s at 0.3 of s*, 0.68 at 0.9, 1.07 at
// 1.05, then jumps to 2.1 at 1.1 and 2.4 at 1.2: the loop's stability ends
// within 5-10 % above the computed s*.)
TEST(StiffnessBound, LoopHoldsJustUnderTheBoundAndNotJustOver) {
  const double critical = critical_kc_N_m();
  ASSERT_GT(critical, 3000.0);  // the issue: 2000 and 3000 N/m hold ...
  ASSERT_LT(critical, 5000.0);  // ... and 5000 N/m does not

  LockstepRun under(linear_demo(0.9 * critical, 0.5e-3));
  const Motion held = run_active(under, 4000);  // the step at t = 1 s, then 3 s more
  EXPECT_FALSE(held.faulted);
  EXPECT_TRUE(under.runtime().start_refusal().empty());
  EXPECT_LT(held.max_speed_rad_s, 1.2);
  EXPECT_LT(held.late_max_speed_rad_s, 1.0);
  EXPECT_EQ(held.saturated_ticks, 0);

  LockstepRun over(linear_demo(1.2 * critical, 0.0));
  const Motion lost = run_active(over, 4000);
  EXPECT_TRUE(over.runtime().start_refusal().empty());  // admitted: the guard was told no lag
  EXPECT_TRUE(lost.faulted || lost.late_max_speed_rad_s > 3.0 * held.late_max_speed_rad_s)
      << "late peak speed " << lost.late_max_speed_rad_s << " vs " << held.late_max_speed_rad_s;
}

// Property: the largest Kc the guard admits with the shipped margin (1.5)
// holds on the demo as shipped, its torque-rate limit included.
TEST(StiffnessBound, TheLargestAdmittedStiffnessHoldsOnTheShippedDemo) {
  const double admitted = 0.95 * critical_kc_N_m() / 1.5;  // the pose settles a little in hold
  LockstepRun run(demo(admitted, 1.5, 0.5e-3));
  const Motion held = run_active(run, 2500);
  EXPECT_TRUE(run.runtime().start_refusal().empty()) << run.runtime().start_refusal();
  EXPECT_FALSE(held.faulted);
  EXPECT_EQ(held.saturated_ticks, 0);
  EXPECT_LT(held.max_speed_rad_s, 1.0);
  LockstepRun refused(demo(1.05 * critical_kc_N_m() / 1.5, 1.5, 0.5e-3));
  for (int k = 0; k < 3000 && refused.tick(); ++k) ASSERT_NE(refused.mode(), Mode::kActive);
  EXPECT_FALSE(refused.runtime().start_refusal().empty());
}

// Property: the case - the demo with 5000 N/m - never runs the
// stiffness law: its first activation is refused, the run stops from hold
// and the refusal names the key, the value and the bound.
TEST(StiffnessBound, TheUnstableDemoStiffnessIsRefusedAtStart) {
  LockstepRun run(demo(5000.0, 1.5, 0.5e-3));
  for (int k = 0; k < 5000 && run.tick(); ++k) {
    ASSERT_NE(run.mode(), Mode::kActive) << "tick " << k;
  }
  const std::string why = run.runtime().start_refusal();
  EXPECT_NE(why.find("controller.stiffness: value [[5000, 0], [0, 5000]]"), std::string::npos) << why;
  EXPECT_NE(why.find("cannot hold it at the start pose"), std::string::npos) << why;
  EXPECT_NE(why.find("limits.stiffness_stability_margin"), std::string::npos) << why;
  const RunSummary s = run.runtime().summary();
  EXPECT_EQ(s.stiffness_refused, 1u);
  EXPECT_EQ(s.active_ticks, 0u);
  EXPECT_EQ(s.end_mode, Mode::kShutdown);
}

ValidatedCommand set_stiffness(std::int64_t seq, double kc) {
  ValidatedCommand c;
  c.seq = seq;
  c.kind = CommandKind::kSetStiffness;
  c.m = 2;
  c.stiffness = {};
  c.stiffness[0] = kc;
  c.stiffness[3] = kc;
  return c;
}

// Property: a set_stiffness command is checked at the pose where it arrives:
// 5000 N/m is refused (counted, an event with the reason) and the arm stays
// calm; 2000 N/m is taken.
TEST(StiffnessBound, CommandsBeyondTheBoundAreRefusedAndCounted) {
  LockstepRun run(demo(1000.0, 1.5, 0.5e-3));
  ASSERT_TRUE(run.tick_until([&] { return run.mode() == Mode::kActive; }, 5000));
  EventSample e;
  while (run.runtime().telemetry_rings().events.try_pop(e)) {
  }
  ASSERT_TRUE(run.runtime().command_ring().try_push(set_stiffness(41, 5000.0)));
  const Motion after_refused = run_active(run, 1000);
  EXPECT_FALSE(after_refused.faulted);
  EXPECT_EQ(after_refused.saturated_ticks, 0);
  EXPECT_EQ(run.runtime().summary().stiffness_refused, 1u);
  EXPECT_EQ(run.runtime().controller().applied_stiffness()(0, 0), 1000.0);
  bool reported = false;
  while (run.runtime().telemetry_rings().events.try_pop(e)) {
    const std::string text(e.reason.view());
    if (e.kind == EventKind::kRejectedCommand && text.find("set_stiffness refused: the sampled loop is unstable at ") == 0) {
      reported = true;
    }
  }
  EXPECT_TRUE(reported);

  ASSERT_TRUE(run.runtime().command_ring().try_push(set_stiffness(42, 2000.0)));
  const Motion after_taken = run_active(run, 1000);
  EXPECT_FALSE(after_taken.faulted);
  EXPECT_EQ(run.runtime().summary().stiffness_refused, 1u);  // unchanged: 2000 was taken
  EXPECT_EQ(run.runtime().controller().applied_stiffness()(0, 0), 2000.0);  // ramped in (0.2 s) by now
}

// Property: every shipped config with a simulated arm holds its Kc at its
// start pose (simulation.initial_q) with the configured margin, and gets to
// active in lockstep. The critical scales are printed (docs/configuration.md).
TEST(StiffnessBound, ShippedConfigsHoldTheirStiffnessAtTheirStartPose) {
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(STIFFRT_CONFIG_DIR)) {
    const std::string path = entry.path().string();
    if (entry.path().extension() != ".yaml") continue;
    RuntimeConfig c;
    try {
      c = load_runtime_config(path);
    } catch (const ConfigError&) {
      continue;  // an analysis config (config/paper_*.yaml), not a runtime one
    }
    if (c.simulation_yaml.empty()) continue;
    const YAML::Node sim = YAML::Load(c.simulation_yaml);
    if (!sim["initial_q"]) continue;
    const core::RobotModel model = core::load_robot_model(c.robot_model_path);
    core::JointVector q(model.dof());
    for (int i = 0; i < model.dof(); ++i) q[i] = sim["initial_q"][static_cast<std::size_t>(i)].as<double>();
    core::StiffnessStability check(model, make_controller_config(c, model), loop_timing(c), drive_armature(c, model));
    const double margin = c.limits.stiffness_stability_margin;
    EXPECT_TRUE(check.holds(q, nullptr, c.controller.stiffness, margin)) << path;
    std::printf("%s: critical scale %.3g, margin %.2g\n", path.c_str(),
                check.critical_scale(q, nullptr, c.controller.stiffness), margin);
    LockstepRun run(c);
    EXPECT_TRUE(run.tick_until([&] { return run.mode() == Mode::kActive; }, 20000)) << path;
    EXPECT_TRUE(run.runtime().start_refusal().empty()) << path << ": " << run.runtime().start_refusal();
    ++checked;
  }
  EXPECT_GE(checked, 7);
}

// The start pose of a config whose robot is another process (its simulator
// config's initial_q) or the real arm (the same arm's simulated start pose,
// a pose an owner brings it up in).
const std::map<std::string, std::string>& start_pose_sources() {
  static const std::map<std::string, std::string> sources = {
      {"two_process_4link.yaml", "sim/paper_4link.yaml"},
      {"two_process_vcan.yaml", "sim/paper_4link_vcan.yaml"},
      {"two_process_openarm_vcan.yaml", "sim/openarm_v1_vcan.yaml"},
      {"openarm_v1_can0.yaml", "sim/openarm_v1.yaml"},
      {"openarm_v1_can1.yaml", "sim/openarm_v1.yaml"},
  };
  return sources;
}

// Property: every other shipped runtime config (a second process or a real
// bus) holds its Kc at its start pose with its margin, at its own loop rate;
// none is left out.
TEST(StiffnessBound, ConfigsWithoutASimulationHoldTheirStiffnessAtTheirStartPose) {
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(STIFFRT_CONFIG_DIR)) {
    if (entry.path().extension() != ".yaml") continue;
    RuntimeConfig c;
    try {
      c = load_runtime_config(entry.path().string());
    } catch (const ConfigError&) {
      continue;  // an analysis config
    }
    if (!c.simulation_yaml.empty()) continue;  // the test above
    const auto source = start_pose_sources().find(entry.path().filename().string());
    ASSERT_NE(source, start_pose_sources().end()) << entry.path() << ": no start pose known for it";
    const YAML::Node sim = YAML::LoadFile(ready_config(source->second));
    const core::RobotModel model = core::load_robot_model(c.robot_model_path);
    core::JointVector q(model.dof());
    for (int i = 0; i < model.dof(); ++i) q[i] = sim["initial_q"][static_cast<std::size_t>(i)].as<double>();
    core::StiffnessStability check(model, make_controller_config(c, model), loop_timing(c), drive_armature(c, model));
    EXPECT_TRUE(check.holds(q, nullptr, c.controller.stiffness, c.limits.stiffness_stability_margin)) << entry.path();
    std::printf("%s at %.0f Hz: critical scale %.3g\n", entry.path().filename().c_str(), c.loop.rate_hz,
                check.critical_scale(q, nullptr, c.controller.stiffness));
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<int>(start_pose_sources().size()));
}

}  // namespace
}  // namespace stiffrt::firmware_rt::test
