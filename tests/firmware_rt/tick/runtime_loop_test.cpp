// The full loop (Runtime::tick) in lockstep against the in-process simulated
// 4-link arm of config/demo_4link_sim.yaml: it reaches active, never touches
// the heap once started, activates without a jump, is bit-for-bit
// reproducible, and a stop ramps the torque down and ends in shutdown.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "lockstep_runtime.hpp"
#include "stiffrt/core/model/kinematics.hpp"
#include "stiffrt/core/model/workspace.hpp"
#include "stiffrt/firmware_rt/tick/robot_link.hpp"
#include "stiffrt/firmware_rt/tick/runtime.hpp"
#include "stiffrt/sim_bus/simulator.hpp"
#include "stiffrt/sim_link/simulated_link.hpp"

namespace stiffrt::firmware_rt {
namespace {

const std::string kDemo4Link = std::string(STIFFRT_CONFIG_DIR) + "/demo_4link_sim.yaml";

using test_support::run_until;
RuntimeOptions lockstep() { return test_support::lockstep_options(); }

TEST(RuntimeLoop, ReachesActiveThroughConnectAndHold) {
  Runtime rt(load_runtime_config(kDemo4Link), lockstep());
  EXPECT_EQ(rt.mode(), Mode::kConnect);
  ASSERT_TRUE(run_until(rt, Mode::kHold, 50));
  // loop.activate_after_s = 0.5 s in hold.
  const std::uint64_t hold_tick = rt.ticks();
  ASSERT_TRUE(run_until(rt, Mode::kActive, 1000));
  EXPECT_NEAR(static_cast<double>(rt.ticks() - hold_tick) * rt.period_s(), 0.5, 2 * rt.period_s());
}

TEST(RuntimeLoop, FullTickNeverAllocatesAfterStartUp) {
  Runtime rt(load_runtime_config(kDemo4Link), lockstep());
  ASSERT_TRUE(run_until(rt, Mode::kActive, 2000));
  // 3000 ticks: active control, the push of the environment (from t = 1 s),
  // telemetry samples into the rings, status snapshots.
  test::AllocationCounter counter;
  for (int i = 0; i < 3000; ++i) ASSERT_TRUE(rt.tick());
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_EQ(rt.mode(), Mode::kActive);
}

// The 7-joint arm with a 6-D task on three buses: orientation error, the
// larger nullspace and SFE paths, three loopback buses.
TEST(RuntimeLoop, FullTickNeverAllocatesOnTheSevenJointArmEither) {
  Runtime rt(load_runtime_config(std::string(STIFFRT_CONFIG_DIR) + "/demo_lwr4_sim.yaml"), lockstep());
  ASSERT_TRUE(run_until(rt, Mode::kActive, 2000));
  test::AllocationCounter counter;
  for (int i = 0; i < 2500; ++i) ASSERT_TRUE(rt.tick());
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_EQ(rt.mode(), Mode::kActive);
  // The stop too: the ramp into the hold torque, the disable frames, shutdown.
  rt.request_stop();
  int stop_ticks = 0;
  while (rt.tick() && stop_ticks < 10000) ++stop_ticks;
  EXPECT_EQ(rt.mode(), Mode::kShutdown);
  EXPECT_GT(stop_ticks, 100) << "the ramp ran";
  EXPECT_EQ(counter.count(), 0u) << "the stop allocated";
}

TEST(RuntimeLoop, ActivationCapturesTheEquilibriumAtTheMeasuredPose) {
  Runtime rt(load_runtime_config(kDemo4Link), lockstep());
  ASSERT_TRUE(run_until(rt, Mode::kActive, 2000));
  // x0 is the tool position at the joint positions measured in the tick
  // that entered active (independent forward kinematics).
  core::JointVector q(rt.model().dof());
  for (int i = 0; i < q.size(); ++i) q[i] = rt.measured_q_rad()[static_cast<std::size_t>(i)];
  core::Workspace ws(rt.model());
  core::forward_kinematics(rt.model(), q, ws);
  EXPECT_LT((rt.controller().equilibrium().position_m - ws.X_W_tool.translation()).norm(), 1e-12);
}

TEST(RuntimeLoop, LockstepRunsAreBitForBitReproducible) {
  const RuntimeConfig config = load_runtime_config(kDemo4Link);
  std::vector<double> first, second;
  for (auto* out : {&first, &second}) {
    Runtime rt(config, lockstep());
    for (int i = 0; i < 1500; ++i) ASSERT_TRUE(rt.tick());
    const auto tau = rt.last_command_Nm();
    out->assign(tau.begin(), tau.end());
    const auto q = rt.measured_q_rad();
    out->insert(out->end(), q.begin(), q.end());
  }
  EXPECT_EQ(first, second);
}

TEST(RuntimeLoop, StopRampsTorqueDownDisablesDrivesAndEndsInShutdown) {
  const RuntimeConfig config = load_runtime_config(kDemo4Link);
  Runtime rt(config, lockstep());
  ASSERT_TRUE(run_until(rt, Mode::kActive, 2000));
  for (int i = 0; i < 1000; ++i) ASSERT_TRUE(rt.tick());
  rt.request_stop();
  const auto ramp_ticks = static_cast<int>(std::lround(config.safety.shutdown_ramp_s / rt.period_s()));
  double previous_peak = 1e9;
  int ticks = 0;
  while (rt.tick()) {
    ++ticks;
    ASSERT_LT(ticks, ramp_ticks + 10);
    const auto tau = rt.last_command_Nm();
    double peak = 0.0;
    for (double t : tau) peak = std::max(peak, std::abs(t));
    if (ticks <= ramp_ticks) {
      // The ramp scale falls linearly; the arm's own torque need not, so
      // allow the rate limiter's step on top of the falling bound.
      EXPECT_LE(peak, previous_peak + 1e-9 + config.limits.torque_rate_Nm_s * rt.period_s());
      previous_peak = peak;
    }
  }
  EXPECT_EQ(rt.mode(), Mode::kShutdown);
  const auto tau = rt.last_command_Nm();
  for (double t : tau) EXPECT_EQ(t, 0.0);
  const RunSummary s = rt.summary();
  EXPECT_EQ(s.final_mode, Mode::kActive);
  EXPECT_EQ(s.end_mode, Mode::kShutdown);
  EXPECT_TRUE(s.faults.empty());
}

// A stop while the environment still pushes (the LWR demo's 20 N, the
// nullspace still turning the arm): the control torque ramps into the hold
// torque (gravity + joint damping), so the arm yields to the push slowly —
// no joint reaches its velocity limit (the simulator's truth) and the run
// ends in shutdown without a fault, whenever the stop comes. (Ramping to bare
// gravity compensation let the light wrist spin past its limit.)
TEST(RuntimeLoop, StopUnderAPushYieldsWithoutAFault) {
  const RuntimeConfig config = load_runtime_config(std::string(STIFFRT_CONFIG_DIR) + "/demo_lwr4_sim.yaml");
  for (const double stop_s : {3.0, 4.0, 6.0, 8.0}) {
    Runtime rt(config, lockstep());
    const sim_bus::Simulator& sim = *sim_link::simulator_of(rt.link());
    while (sim.truth().time_s < stop_s) ASSERT_TRUE(rt.tick());
    ASSERT_EQ(rt.mode(), Mode::kActive) << "stop at " << stop_s << " s";
    ASSERT_GT(sim.truth().f_ext_W.norm(), 1.0) << "the push must be on";
    rt.request_stop();
    const core::JointVector limits = [&] {
      core::JointVector v(rt.model().dof());
      for (int i = 0; i < v.size(); ++i) v[i] = rt.model().joints[static_cast<std::size_t>(i)].limits.velocity_max;
      return v;
    }();
    double worst = 0.0;  // max |q̇ᵢ| / limitᵢ during the stop
    for (int k = 0; k < 1000 && rt.tick(); ++k) {
      worst = std::max(worst, (sim.truth().qd.cwiseAbs().array() / limits.array()).maxCoeff());
    }
    EXPECT_EQ(rt.mode(), Mode::kShutdown) << "stop at " << stop_s << " s";
    EXPECT_TRUE(rt.summary().faults.empty()) << "stop at " << stop_s << " s: " << rt.summary().faults.front().reason;
    EXPECT_LT(worst, 0.8) << "stop at " << stop_s << " s";
  }
}

TEST(RuntimeLoop, ASilentJointFaultsAfterTheStaleAllowanceAndTheFaultLatches) {
  const RuntimeConfig config = load_runtime_config(kDemo4Link);
  Runtime rt(config, lockstep());
  ASSERT_TRUE(run_until(rt, Mode::kActive, 2000));
  sim_bus::FaultConfig faults;
  faults.silent.joint = 2;  // 0-based: joint 3
  faults.silent.window.enabled = true;
  faults.silent.window.start_tick = sim_link::simulator_of(rt.link())->tick();
  sim_link::simulator_of(rt.link())->set_faults(faults);
  // Feedback is fresh for stale_after_ticks of the joint map, then the
  // watchdog allows safety.stale_feedback_ticks more (+1 tick of bus latency).
  const int allowance = static_cast<int>(rt.joint_map().config().stale_after_ticks) +
                        config.safety.stale_feedback_ticks + 2;
  int ticks = 0;
  double held = 0.0;
  bool was_stale = false;
  while (rt.mode() == Mode::kActive && ticks < allowance + 5) {
    const double before = rt.last_command_Nm()[2];
    ASSERT_TRUE(rt.tick());
    ++ticks;
    if (rt.mode() != Mode::kActive) break;
    // While joint 3 is stale it keeps the torque it had when it went stale.
    const bool stale = !rt.joint_map().fresh(2, rt.ticks() - 1);
    if (stale && !was_stale) held = before;
    if (stale) {
      EXPECT_EQ(rt.last_command_Nm()[2], held) << "tick " << rt.ticks();
    }
    was_stale = stale;
  }
  EXPECT_TRUE(was_stale);
  EXPECT_EQ(rt.mode(), Mode::kFault);
  EXPECT_LE(ticks, allowance);
  const RunSummary s = rt.summary();
  ASSERT_EQ(s.faults.size(), 1u);
  EXPECT_NE(s.faults[0].reason.find("joint 3"), std::string::npos) << s.faults[0].reason;
  EXPECT_NE(s.faults[0].reason.find("stale"), std::string::npos) << s.faults[0].reason;
  // Latched: the joint answering again does not leave fault.
  sim_link::simulator_of(rt.link())->set_faults(sim_bus::FaultConfig{});
  for (int i = 0; i < 2000; ++i) ASSERT_TRUE(rt.tick());
  EXPECT_EQ(rt.mode(), Mode::kFault);
}

}  // namespace
}  // namespace stiffrt::firmware_rt

namespace stiffrt::firmware_rt {
namespace {

// A fault during the stop ramp must not leave the loop ramping for ever.
TEST(RuntimeLoop, AFaultDuringTheStopRampStillEndsInShutdown) {
  const RuntimeConfig config = load_runtime_config(kDemo4Link);
  Runtime rt(config, lockstep());
  ASSERT_TRUE(run_until(rt, Mode::kActive, 2000));
  rt.request_stop();
  ASSERT_TRUE(rt.tick());  // the ramp has begun
  sim_bus::FaultConfig faults;
  faults.bus_down.enabled = true;
  faults.bus_down.start_tick = sim_link::simulator_of(rt.link())->tick();
  sim_link::simulator_of(rt.link())->set_faults(faults);
  int ticks = 0;
  while (rt.tick()) ASSERT_LT(++ticks, 1000);
  EXPECT_EQ(rt.mode(), Mode::kShutdown);
  const RunSummary s = rt.summary();
  ASSERT_EQ(s.faults.size(), 1u);
  EXPECT_NE(s.faults[0].reason.find("stale"), std::string::npos) << s.faults[0].reason;
}

}  // namespace
}  // namespace stiffrt::firmware_rt

namespace stiffrt::firmware_rt {
namespace {

// Only an explicit reset leaves a latched fault, and it goes through connect
// and hold (fresh feedback, new equilibrium) before active again.
TEST(RuntimeLoop, ResetCommandLeavesFaultThroughConnectAndHold) {
  Runtime rt(load_runtime_config(kDemo4Link), lockstep());
  ASSERT_TRUE(run_until(rt, Mode::kActive, 2000));
  sim_bus::FaultConfig faults;
  faults.bus_down.enabled = true;
  faults.bus_down.start_tick = sim_link::simulator_of(rt.link())->tick();
  faults.bus_down.duration_ticks = 50;
  sim_link::simulator_of(rt.link())->set_faults(faults);
  ASSERT_TRUE(run_until(rt, Mode::kFault, 100));
  // Past safety.fault_action_s (0.5 s): the drives have been told to leave
  // motor mode, the bus is back, the fault is still latched.
  for (int i = 0; i < 700; ++i) ASSERT_TRUE(rt.tick());
  EXPECT_EQ(rt.mode(), Mode::kFault);

  ValidatedCommand reset;
  reset.kind = CommandKind::kReset;
  reset.seq = 7;
  ASSERT_TRUE(rt.command_ring().try_push(reset));
  ASSERT_TRUE(rt.tick());
  EXPECT_EQ(rt.mode(), Mode::kConnect);
  ASSERT_TRUE(run_until(rt, Mode::kHold, 100));
  ASSERT_TRUE(run_until(rt, Mode::kActive, 1000));
  EXPECT_EQ(rt.summary().faults.size(), 1u);
}

// A mode request that the table forbids (active straight from fault) is
// rejected and changes nothing.
TEST(RuntimeLoop, RequestActiveWhileFaultedIsRejected) {
  Runtime rt(load_runtime_config(kDemo4Link), lockstep());
  ASSERT_TRUE(run_until(rt, Mode::kActive, 2000));
  sim_bus::FaultConfig faults;
  faults.bus_down.enabled = true;
  faults.bus_down.start_tick = sim_link::simulator_of(rt.link())->tick();
  sim_link::simulator_of(rt.link())->set_faults(faults);
  ASSERT_TRUE(run_until(rt, Mode::kFault, 100));
  ValidatedCommand request;
  request.kind = CommandKind::kRequestMode;
  request.mode = Mode::kActive;
  ASSERT_TRUE(rt.command_ring().try_push(request));
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(rt.tick());
  EXPECT_EQ(rt.mode(), Mode::kFault);
}

}  // namespace
}  // namespace stiffrt::firmware_rt
