// Every fault the simulated robot can inject, and overrunning ticks (the
// virtual clock made to jump past deadlines), in lockstep on the ready 4-link
// config: the runtime reacts as configured within the configured number of
// ticks, and — checked frame by frame on the recorded bus log, decoded with
// the drivers' MIT codec — no torque above a joint's limit, and no torque step
// above the configured rate limit, is ever sent.
//
// NaN/Inf cannot reach the loop from the bus: the MIT codec carries fixed-
// point integers, so every decoded value is finite (the Watchdog unit test
// covers non-finite feedback; command_receiver/command_wire tests cover
// non-finite commands).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

#include "bus_log.hpp"
#include "lockstep_harness.hpp"

namespace stiffrt::firmware_rt::test {
namespace {

RuntimeConfig four_link_config() { return load_runtime_config(ready_config("demo_4link_sim.yaml")); }

struct FaultRun {
  RuntimeConfig config;
  drivers::JointMapConfig map;
  core::JointVector limits;
  std::int64_t injected_tick = -1;     // first runtime tick after the fault was set
  // The tick that entered fault (-1: never), on the log's time axis (loop
  // clock / period); the same as the runtime's tick count unless deadlines
  // were missed. ticks_to_fault counts runtime ticks from injected_tick.
  std::int64_t fault_tick = -1;
  std::int64_t ticks_to_fault = -1;
  std::string fault_reason;
  BusLog log;
  std::uint64_t frames_dropped = 0;
  std::uint64_t deadline_misses = 0;  // the runtime's count (a stall test checks it saw them)
};

// Active for 300 ticks, then inject(sim, k) runs before each of the next
// `after_ticks` ticks (k = 0, 1, ...) to change the simulator's faults, and
// stall(clock, k), if given, to move the loop's virtual clock (a tick that
// overran); then the run stops. The log's ticks are runtime ticks.
using Injector = std::function<void(sim_bus::Simulator&, int)>;
using Staller = std::function<void(VirtualClock&, int)>;
FaultRun run_with_fault(const std::string& tag, const Injector& inject, std::uint64_t after_ticks = 1500,
                        const std::function<void(RuntimeConfig&)>& tweak = {}, const Staller& stall = {}) {
  FaultRun out;
  out.config = four_link_config();
  if (tweak) tweak(out.config);
  out.map = load_joint_map_config(out.config);
  LockstepRun run(out.config, true, tag);
  run.sim().set_environment(sim_bus::EnvironmentConfig{});
  out.limits = run.runtime().model().torque_limits();
  EXPECT_TRUE(run.tick_until([&] { return run.mode() == Mode::kActive; }, 10000));
  run.run_ticks(300);
  // Reference for the log's time axis: the loop's clock at the last tick run.
  const std::int64_t t_ref = run.runtime().clock().now_ns();
  const auto tick_ref = static_cast<std::int64_t>(run.ticks()) - 1;
  out.injected_tick = tick_ref + 1;
  for (std::uint64_t i = 0; i < after_ticks; ++i) {
    inject(run.sim(), static_cast<int>(i));
    if (stall) stall(dynamic_cast<VirtualClock&>(run.runtime().clock()), static_cast<int>(i));
    run.tick();
    if (out.fault_tick < 0 && run.mode() == Mode::kFault) {
      const std::int64_t period_ns = std::llround(run.runtime().period_s() * 1e9);
      out.fault_tick = tick_ref + (run.runtime().clock().now_ns() - t_ref) / period_ns;
      out.ticks_to_fault = static_cast<std::int64_t>(run.ticks()) - 1 - out.injected_tick;
    }
  }
  const auto summary = run.runtime().summary();
  if (!summary.faults.empty()) out.fault_reason = summary.faults.front().reason;
  out.deadline_misses = summary.deadline_misses;
  run.stop();
  out.frames_dropped = run.frames_dropped();
  out.log = decode_bus_log(run.log_path(), out.map, t_ref, tick_ref,
                           static_cast<std::int64_t>(std::llround(run.runtime().period_s() * 1e9)));
  return out;
}

// Frame by frame: |τ| ≤ the joint's limit (plus one LSB of the codec), no
// position gain, and until the fault every step within the rate limit.
void expect_every_sent_torque_within_limits(const FaultRun& r) {
  ASSERT_EQ(r.frames_dropped, 0u) << "the recorder dropped frames: the log is incomplete";
  ASSERT_EQ(r.log.unmatched, 0u);
  const double dt = 1.0 / r.config.loop.rate_hz;
  for (std::size_t j = 0; j < r.log.joints.size(); ++j) {
    const auto& cmds = r.log.joints[j].commands;
    ASSERT_GT(cmds.size(), 300u) << "joint " << j + 1;
    const double lsb = torque_lsb_Nm(r.map.joints[j]);
    for (std::size_t k = 0; k < cmds.size(); ++k) {
      ASSERT_LE(std::abs(cmds[k].torque_Nm), r.limits(static_cast<int>(j)) + lsb)
          << "joint " << j + 1 << " tick " << cmds[k].tick;
      ASSERT_EQ(cmds[k].kp, 0.0) << "a torque-controlled drive gets no position gain";
      const bool before_fault = r.fault_tick < 0 || cmds[k].tick < r.fault_tick;
      if (k > 0 && before_fault && cmds[k].tick == cmds[k - 1].tick + 1) {
        ASSERT_LE(std::abs(cmds[k].torque_Nm - cmds[k - 1].torque_Nm), r.config.limits.torque_rate_Nm_s * dt + 2 * lsb)
            << "joint " << j + 1 << " tick " << cmds[k].tick << ": torque step above limits.torque_rate_Nm_s";
      }
    }
  }
}

// The configured fault action, from the log: damping-only torque opposes the
// last reported velocity and is bounded by fault_torque_fraction · limit (zero
// torque: zero), for fault_action_s; then every drive is told to exit motor mode.
void expect_configured_fault_action(const FaultRun& r) {
  ASSERT_GE(r.fault_tick, 0);
  const auto& safety = r.config.safety;
  const auto action_ticks = static_cast<std::int64_t>(std::llround(safety.fault_action_s * r.config.loop.rate_hz));
  for (std::size_t j = 0; j < r.log.joints.size(); ++j) {
    const auto& jl = r.log.joints[j];
    const double lsb = torque_lsb_Nm(r.map.joints[j]);
    const double bound = safety.fault.action == FaultAction::kZeroTorque
                             ? 0.0
                             : safety.fault.torque_fraction * r.limits(static_cast<int>(j));
    int checked = 0;
    for (const auto& c : jl.commands) {
      if (c.tick < r.fault_tick) continue;
      ASSERT_LE(std::abs(c.torque_Nm), bound + lsb) << "joint " << j + 1 << " tick " << c.tick;
      if (safety.fault.action == FaultAction::kDampingOnly) {
        // The velocity the loop had: the latest reply it read at or before this tick.
        const Reply* last = nullptr;
        for (const auto& rep : jl.replies) {
          if (rep.tick <= c.tick) last = &rep;
        }
        if (last != nullptr && std::abs(last->velocity_rad_s) > 0.05) {
          EXPECT_LE(c.torque_Nm * last->velocity_rad_s, lsb * std::abs(last->velocity_rad_s))
              << "joint " << j + 1 << " tick " << c.tick << ": damping must oppose the motion";
        }
      }
      ++checked;
    }
    ASSERT_GT(checked, 0) << "no command after the fault to joint " << j + 1;
    const auto exit_at = std::find_if(jl.exit_motor_mode.begin(), jl.exit_motor_mode.end(),
                                      [&](std::int64_t t) { return t >= r.fault_tick; });
    ASSERT_NE(exit_at, jl.exit_motor_mode.end()) << "joint " << j + 1 << " never told to exit motor mode";
    EXPECT_LE(*exit_at - r.fault_tick, action_ticks + 2) << "joint " << j + 1;
    EXPECT_GE(*exit_at - r.fault_tick, action_ticks - 2) << "joint " << j + 1;
  }
}

// The last tick at or before `tick` whose replies include joint j.
std::int64_t last_reply_tick(const JointLog& jl, std::int64_t before) {
  std::int64_t last = -1;
  for (const auto& r : jl.replies) {
    if (r.tick < before) last = r.tick;
  }
  return last;
}

// A silenced joint: feedback goes stale, the joint keeps its last torque,
// and once that has lasted safety.stale_feedback_ticks the runtime faults.
TEST(FaultReaction, SilentJointKeepsItsTorqueThenFaultsWithinTheStaleLimit) {
  const int joint = 2;  // 0-based: joint 3
  const auto r = run_with_fault("silent", [&](sim_bus::Simulator& sim, int k) {
    if (k != 0) return;
    sim_bus::FaultConfig f;
    f.silent.joint = joint;
    f.silent.window = {true, sim.tick(), 0};
    sim.set_faults(f);
  });
  ASSERT_GE(r.fault_tick, 0) << "a silent joint must fault";
  const auto& jl = r.log.joints[joint];
  const std::int64_t last = last_reply_tick(jl, r.fault_tick);
  ASSERT_GE(last, 0);
  const std::int64_t gap = r.fault_tick - last;
  // Stale after the joint map's stale_after_ticks, then safety.stale_feedback_ticks of grace.
  EXPECT_LE(gap, r.map.stale_after_ticks + r.config.safety.stale_feedback_ticks + 2) << "faulted too late";
  EXPECT_GE(gap, r.config.safety.stale_feedback_ticks) << "faulted before the configured grace";
  // The grace ticks carry one torque: the run of equal commands that ends
  // at the fault starts no later than the tick the feedback went stale and
  // lasts at least safety.stale_feedback_ticks.
  const double lsb = torque_lsb_Nm(r.map.joints[joint]);
  std::vector<SentTorque> before;
  for (const auto& c : jl.commands) {
    if (c.tick < r.fault_tick) before.push_back(c);
  }
  ASSERT_FALSE(before.empty());
  std::size_t first_held = before.size() - 1;
  while (first_held > 0 && std::abs(before[first_held - 1].torque_Nm - before.back().torque_Nm) <= lsb) --first_held;
  const std::int64_t held_from = before[first_held].tick;
  EXPECT_LE(held_from, last + static_cast<std::int64_t>(r.map.stale_after_ticks) + 1) << "torque not held once stale";
  EXPECT_GE(r.fault_tick - held_from, r.config.safety.stale_feedback_ticks) << "held shorter than the grace";
  EXPECT_NE(r.fault_reason.find("joint 3"), std::string::npos) << "the reason names the joint: " << r.fault_reason;
  expect_configured_fault_action(r);
  expect_every_sent_torque_within_limits(r);
}

// Every frame, both ways, lost for `ticks` simulator ticks (a set_faults call
// also ends a burst in progress, so the window is set by rate 1, then 0).
Injector drop_every_frame_for(int ticks) {
  return [ticks](sim_bus::Simulator& sim, int k) {
    if (k != 0 && k != ticks) return;
    sim_bus::FaultConfig f;
    f.drop_rate = k == 0 ? 1.0 : 0.0;
    f.drop_burst = 1;
    sim.set_faults(f);
  };
}

// A burst of dropped frames (30 ticks) longer than the grace faults; the deadline from
// the last reply is the same as for a silent joint.
TEST(FaultReaction, LongDropBurstFaultsWithinTheStaleLimit) {
  const auto r = run_with_fault("drop_long", drop_every_frame_for(30));
  ASSERT_GE(r.fault_tick, 0) << "a 30-tick outage must fault";
  std::int64_t last = -1;
  for (const auto& jl : r.log.joints) last = std::max(last, last_reply_tick(jl, r.fault_tick));
  ASSERT_GE(last, 0);
  EXPECT_LE(r.fault_tick - last, r.map.stale_after_ticks + r.config.safety.stale_feedback_ticks + 2);
  expect_configured_fault_action(r);
  expect_every_sent_torque_within_limits(r);
}

// A burst (2 ticks) shorter than the grace is ridden through: no fault.
TEST(FaultReaction, ShortDropBurstIsRiddenThrough) {
  const auto r = run_with_fault("drop_short", drop_every_frame_for(2));
  EXPECT_EQ(r.fault_tick, -1) << r.fault_reason;
  expect_every_sent_torque_within_limits(r);
}

// An encoder jump that puts the reported position past the joint's limit
// faults within two ticks of the first reply carrying it.
TEST(FaultReaction, EncoderJumpPastThePositionLimitFaultsAtOnce) {
  const int joint = 1;
  const auto r = run_with_fault("encoder_jump", [&](sim_bus::Simulator& sim, int k) {
    if (k != 0) return;
    sim_bus::FaultConfig f;
    f.encoder_jump.joint = joint;
    f.encoder_jump.window = {true, sim.tick(), 0};
    f.encoder_jump.value = 4.0;  // rad: any q in ±2.967 lands outside
    sim.set_faults(f);
  });
  ASSERT_GE(r.fault_tick, 0);
  // A copy: the run that owns the model is a temporary (ASan caught a
  // reference to it used after the run was destroyed).
  const auto limits = LockstepRun(r.config).runtime().model().joints[joint].limits;
  std::int64_t first_out = -1;
  for (const auto& rep : r.log.joints[joint].replies) {
    if (rep.position_rad > limits.position_max || rep.position_rad < limits.position_min) {
      first_out = rep.tick;
      break;
    }
  }
  ASSERT_GE(first_out, 0) << "the log shows no reply past the limit";
  EXPECT_LE(r.fault_tick - first_out, 1);
  EXPECT_GE(r.fault_tick, first_out) << "faulted before the jump arrived";
  expect_configured_fault_action(r);
  expect_every_sent_torque_within_limits(r);
}

// A torque-sensor spike (2 N·m on joint 1 for 30 ticks) drives the torque
// loop of eq. (12) (K_τ = 0.3 here) to a wrong command; whatever it makes of it
// stays within the limits and the rate limit, and if the resulting motion
// trips a watchdog, the configured fault action follows.
TEST(FaultReaction, TorqueSpikeStaysWithinTheLimits) {
  const auto r = run_with_fault("torque_spike", [&](sim_bus::Simulator& sim, int k) {
    if (k != 0) return;
    sim_bus::FaultConfig f;
    f.torque_spike.joint = 0;
    f.torque_spike.window = {true, sim.tick(), 30};
    f.torque_spike.value = 2.0;
    sim.set_faults(f);
  }, 1500, [](RuntimeConfig& c) { c.controller.torque_loop.k_tau = {0.3}; });
  expect_every_sent_torque_within_limits(r);
  if (r.fault_tick >= 0) expect_configured_fault_action(r);
  // The spike reached the commands: eq. (12) answers a measured offset of
  // 2 N·m with about −K_τ · 2 N·m, so joint 1's mean command over the spike
  // differs from the 40 ticks before by more than a quarter of that.
  double before = 0.0, during = 0.0;
  int n_before = 0, n_during = 0;
  for (const auto& c : r.log.joints[0].commands) {
    const std::int64_t t = c.tick - r.injected_tick;
    if (t >= -40 && t < 0) before += c.torque_Nm, ++n_before;
    if (t >= 5 && t < 30) during += c.torque_Nm, ++n_during;
  }
  ASSERT_GT(n_before, 0);
  ASSERT_GT(n_during, 0);
  EXPECT_GT(std::abs(during / n_during - before / n_before), 0.25 * 0.3 * 2.0) << "the spike did not reach the torque loop";
}

// A stuck sensor (frozen position, velocity, torque) looks like fresh
// feedback: no watchdog can see it. What the runtime must still guarantee is
// the torque bound on every frame.
TEST(FaultReaction, StuckSensorStaysWithinTheLimits) {
  const auto r = run_with_fault("stuck", [&](sim_bus::Simulator& sim, int k) {
    if (k != 0) return;
    sim_bus::FaultConfig f;
    f.stuck.joint = 3;
    f.stuck.window = {true, sim.tick(), 400};
    sim.set_faults(f);
  });
  expect_every_sent_torque_within_limits(r);
  if (r.fault_tick >= 0) expect_configured_fault_action(r);
}

// Zero torque as the configured action: after the fault every command is 0.
TEST(FaultReaction, ZeroTorqueActionSendsZero) {
  const auto r = run_with_fault("silent_zero", [&](sim_bus::Simulator& sim, int k) {
    if (k != 0) return;
    sim_bus::FaultConfig f;
    f.silent.joint = 0;
    f.silent.window = {true, sim.tick(), 0};
    sim.set_faults(f);
  }, 1500, [](RuntimeConfig& c) { c.safety.fault.action = FaultAction::kZeroTorque; });
  ASSERT_GE(r.fault_tick, 0);
  expect_configured_fault_action(r);
  expect_every_sent_torque_within_limits(r);
}

// Overruns, modelled on the virtual clock: before a stalled tick the clock
// jumps to 1.5 periods past the next deadline, so that tick's wake-up finds
// exactly one deadline lost (it serves the one after, half a period late) —
// one missed deadline per stalled tick. The first call (k = 0) comes right
// after an on-time tick, so the clock then sits on the deadline grid.
class Stall {
 public:
  explicit Stall(double rate_hz) : period_ns_(std::llround(1e9 / rate_hz)) {}
  void operator()(VirtualClock& clock, int k) {
    if (k == 0) grid_ns_ = clock.now_ns();
    const std::int64_t served = grid_ns_ + (clock.now_ns() - grid_ns_) / period_ns_ * period_ns_;
    clock.advance_ns(served + 2 * period_ns_ + period_ns_ / 2 - clock.now_ns());
  }

 private:
  std::int64_t period_ns_;
  std::int64_t grid_ns_ = 0;
};

// safety.missed_deadline_burst missed deadlines in a row fault, with the
// configured action; the stalls end with the burst, so what follows is the
// fault action at the normal rate.
TEST(FaultReaction, MissedDeadlineBurstFaultsWhenTheBurstIsComplete) {
  const RuntimeConfig cfg = four_link_config();
  const int burst = cfg.safety.missed_deadline_burst;
  ASSERT_GE(burst, 2);
  Stall stall(cfg.loop.rate_hz);
  const auto r = run_with_fault("deadline_burst", [](sim_bus::Simulator&, int) {}, 1500, {},
                                [&](VirtualClock& clock, int k) {
                                  if (k < burst) stall(clock, k);
                                });
  ASSERT_GE(r.fault_tick, 0) << "a burst of missed deadlines must fault (misses seen: " << r.deadline_misses << ")";
  EXPECT_EQ(r.deadline_misses, static_cast<std::uint64_t>(burst));
  // The burst is complete on the burst-th stalled tick (injected_tick + burst − 1);
  // the watchdog may see it on that tick or the next.
  EXPECT_GE(r.ticks_to_fault, burst - 1);
  EXPECT_LE(r.ticks_to_fault, burst);
  EXPECT_NE(r.fault_reason.find("missed deadline burst"), std::string::npos) << r.fault_reason;
  expect_configured_fault_action(r);
  expect_every_sent_torque_within_limits(r);
}

// A burst one short of the limit, then a tick on time, again and again: the
// count restarts on every on-time tick, so there is no fault.
TEST(FaultReaction, MissedDeadlinesShortOfTheBurstAreRiddenThrough) {
  const RuntimeConfig cfg = four_link_config();
  const int burst = cfg.safety.missed_deadline_burst;
  const int rounds = 10;
  Stall stall(cfg.loop.rate_hz);
  int stalled = 0;
  const auto r = run_with_fault("deadline_short", [](sim_bus::Simulator&, int) {}, rounds * burst, {},
                                [&](VirtualClock& clock, int k) {
                                  if (k % burst == burst - 1) return;  // burst − 1 late, then 1 on time
                                  // The grid restarts after each on-time tick: rebase there.
                                  stall(clock, k % burst);
                                  ++stalled;
                                });
  EXPECT_LT(r.fault_tick, 0) << "faulted: " << r.fault_reason;
  EXPECT_EQ(r.deadline_misses, static_cast<std::uint64_t>(stalled)) << "each stall must be seen as one miss";
  EXPECT_EQ(stalled, rounds * (burst - 1));
  expect_every_sent_torque_within_limits(r);
}

}  // namespace
}  // namespace stiffrt::firmware_rt::test
