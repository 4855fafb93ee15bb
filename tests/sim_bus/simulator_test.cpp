// The simulator in lockstep on a loopback bus, driven the way the runtime
// will drive it: host sends → sim.on_tick() → host receives → advance_tick().
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <memory>
#include <vector>

#include "alloc_counter.hpp"
#include "sim_test_util.hpp"
#include "stiffrt/core/model/dynamics.hpp"
#include "stiffrt/drivers/joint_map/joint_bus_map.hpp"
#include "stiffrt/drivers/buses/loopback_bus.hpp"
#include "stiffrt/sim_bus/simulator.hpp"
#include "test_models.hpp"

namespace stiffrt::sim_bus {
namespace {

using drivers::CanFrame;
using drivers::MitCodec;
using drivers::MitSpecial;

struct Harness {
  explicit Harness(SimConfig cfg, core::RobotModel model = test::make_paper_4link())
      : network(drivers::LoopbackNetwork::create("sim_test")),
        host(network->open_node()),
        sim_node(network->open_node()),
        map(test::one_bus_map(model.dof())),
        sim(std::move(model), map, std::move(cfg)) {
    sim.attach(*sim_node);
  }

  void send(const CanFrame& f) { ASSERT_EQ(host->send(f), drivers::SendStatus::kOk); }
  void enable_all() {
    for (std::size_t j = 0; j < map.joints.size(); ++j) {
      CanFrame f;
      MitCodec::encode_special(map.joints[j].drive_id, MitSpecial::kEnterMotorMode, f);
      send(f);
    }
  }
  void command(std::size_t j, double tau_ff, double kp = 0.0, double p_des = 0.0, double kd = 0.0) {
    CanFrame f;
    MitCodec::encode_command({map.joints[j].drive_id, p_des, 0.0, kp, kd, tau_ff}, map.joints[j].ranges, f);
    send(f);
  }
  // One lockstep period; returns the frames the host received this tick.
  std::vector<CanFrame> tick() {
    sim.on_tick();
    std::vector<CanFrame> got;
    CanFrame buf[64];
    for (std::size_t n; (n = host->receive(buf)) > 0;) got.insert(got.end(), buf, buf + n);
    network->advance_tick();
    return got;
  }

  std::shared_ptr<drivers::LoopbackNetwork> network;
  std::unique_ptr<drivers::LoopbackBus> host, sim_node;
  drivers::JointMapConfig map;
  Simulator sim;
};

SimConfig base_config(std::uint64_t seed = 1) {
  SimConfig c;
  c.source = "<test config>";
  c.seed = seed;
  c.initial_q = {0.1, 0.4, 0.3, 0.2};
  c.drive.watchdog_ticks = 50;
  return c;
}

// Replies decoded as the runtime decodes them: drive id → reply.
// (one_bus_map gives every joint the same ranges).
std::vector<drivers::MitReply> decode(const std::vector<CanFrame>& frames) {
  const drivers::MitRanges ranges = test::one_bus_map(1).joints[0].ranges;
  std::vector<drivers::MitReply> out;
  for (const CanFrame& f : frames) {
    drivers::MitReply r;
    if (MitCodec::decode_reply(f, ranges, r) == drivers::DecodeStatus::kOk) out.push_back(r);
  }
  return out;
}

// Every frame addressed to a drive is answered exactly once, in the same
// tick; frames for no drive are not answered.
TEST(Simulator, AnswersEveryFrameOnce) {
  Harness h(base_config());
  h.enable_all();
  h.command(0, 0.1);
  h.command(0, 0.2);
  CanFrame stray;
  stray.id = 0x55;
  stray.len = 8;
  h.send(stray);
  const auto got = h.tick();
  EXPECT_EQ(got.size(), 4u + 2u);
  const auto replies = decode(got);
  int for_drive1 = 0;
  for (const auto& r : replies) for_drive1 += r.drive_id == 1;
  EXPECT_EQ(for_drive1, 3);
  EXPECT_EQ(h.sim.counters().unaddressed, 1u);
}

// The reply of tick k reports q(t_k): the state before that tick's
// integration (one tick of latency), to the codec's resolution; the runtime's
// JointBusMap decodes it into the true joint state.
TEST(Simulator, RepliesReportTheStateAtTheStartOfTheTick) {
  Harness h(base_config());
  drivers::JointBusMap host_map(h.map);
  h.enable_all();
  h.tick();
  for (std::uint64_t t = 1; t < 200; ++t) {
    for (std::size_t j = 0; j < 4; ++j) h.command(j, 2.0);
    const JointVector q_before = h.sim.truth().q;
    const auto got = h.tick();
    ASSERT_EQ(got.size(), 4u);
    host_map.decode(got, t);
    for (std::size_t j = 0; j < 4; ++j) {
      ASSERT_TRUE(host_map.fresh(j, t));
      EXPECT_NEAR(host_map.feedback(j).position_rad, q_before[static_cast<Eigen::Index>(j)], 25.0 / 65535.0);
    }
  }
  EXPECT_GT((h.sim.truth().q - JointVector(Eigen::Vector4d(0.1, 0.4, 0.3, 0.2))).norm(), 0.05);  // the arm moved
}

// A joint torque the runtime commands through the MIT feed-forward reaches
// the plant (joint side), clipped at the model's limit.
TEST(Simulator, CommandedTorqueIsAppliedAndClippedAtTheLimit) {
  Harness h(base_config());
  h.enable_all();
  h.tick();
  h.command(0, 2.0);
  h.command(3, 15.0);  // joint 4 limit: 2 N·m
  h.tick();
  EXPECT_NEAR(h.sim.truth().tau_commanded[0], 2.0, 400.0 / 4095.0);
  EXPECT_NEAR(h.sim.truth().tau_applied[0], h.sim.truth().tau_commanded[0], 1e-12);
  EXPECT_GT(h.sim.truth().tau_commanded[3], 14.0);
  EXPECT_EQ(h.sim.truth().tau_applied[3], 2.0);
}

// The drive-side watchdog: with watchdog_ticks = 5 the torque is applied for
// the ticks with up to 4 misses and is zero from the 5th missed tick on.
TEST(Simulator, DriveWatchdogZeroesTorqueAfterTheConfiguredMisses) {
  SimConfig c = base_config();
  c.drive.watchdog_ticks = 5;
  Harness h(c);
  h.enable_all();
  h.tick();
  h.command(1, 1.0);
  h.tick();  // tick with the command
  EXPECT_GT(h.sim.truth().tau_applied[1], 0.9);
  for (int miss = 1; miss <= 4; ++miss) {
    h.tick();
    EXPECT_GT(h.sim.truth().tau_applied[1], 0.9) << "miss " << miss;
  }
  h.tick();
  EXPECT_EQ(h.sim.truth().tau_applied[1], 0.0);
  EXPECT_EQ(h.sim.drive(1).counters().watchdog_trips, 1u);
}

struct Trace {
  std::vector<double> q;
  std::vector<std::uint8_t> bytes;
};

Trace run(const SimConfig& cfg, int ticks) {
  Harness h(cfg);
  h.enable_all();
  Trace tr;
  for (int t = 0; t < ticks; ++t) {
    for (std::size_t j = 0; j < 4; ++j) h.command(j, 0.5 * std::sin(0.01 * t + static_cast<double>(j)), 2.0, 0.2, 0.1);
    for (const CanFrame& f : h.tick()) tr.bytes.insert(tr.bytes.end(), f.data.begin(), f.data.begin() + f.len);
    for (int i = 0; i < 4; ++i) tr.q.push_back(h.sim.truth().q[i]);
  }
  return tr;
}

SimConfig noisy_faulty(std::uint64_t seed) {
  SimConfig c = base_config(seed);
  c.sensors.torque_noise_Nm = 0.05;
  c.sensors.velocity_noise_rad_s = 0.01;
  c.faults.drop_rate = 0.05;
  c.faults.drop_burst = 2;
  c.faults.late_rate = 0.05;
  c.faults.late_ticks = 2;
  c.faults.corrupt_rate = 0.02;
  c.environment.kind = EnvironmentKind::kDisplacement;
  c.environment.direction_W = Eigen::Vector3d::UnitY();
  c.environment.profile = {ProfileShape::kSine, 0.02, 0.0, 2.0, 0.0};
  c.environment.stiffness_N_per_m = 500.0;
  return c;
}

// Identical seeds give bit-for-bit identical traces; another seed differs.
TEST(Simulator, SameSeedIsBitForBitAndAnotherSeedDiffers) {
  const Trace a = run(noisy_faulty(42), 400);
  const Trace b = run(noisy_faulty(42), 400);
  const Trace c = run(noisy_faulty(43), 400);
  ASSERT_EQ(a.q.size(), b.q.size());
  EXPECT_EQ(std::memcmp(a.q.data(), b.q.data(), a.q.size() * sizeof(double)), 0);
  EXPECT_EQ(a.bytes, b.bytes);
  EXPECT_NE(a.bytes, c.bytes);
}

// Drops come in bursts: every run of ticks without a reply (one command a
// tick) is at least `burst` long, and about rate·burst of the frames go.
TEST(Simulator, DroppedFramesComeInConfiguredBursts) {
  SimConfig c = base_config(5);
  c.faults.drop_rate = 0.05;
  c.faults.drop_burst = 3;
  Harness h(c);
  h.enable_all();
  h.tick();
  h.sim.set_faults(c.faults);
  std::vector<int> runs;
  int current = 0;
  for (int t = 0; t < 3000; ++t) {
    h.command(0, 0.0);
    const bool got = !h.tick().empty();
    if (!got) {
      ++current;
    } else if (current > 0) {
      runs.push_back(current);
      current = 0;
    }
  }
  ASSERT_GT(runs.size(), 20u);
  for (int r : runs) EXPECT_GE(r, 2) << "a drop burst of 3 frames spans at least 2 ticks";
  const auto& k = h.sim.counters();
  EXPECT_GT(k.dropped_in + k.dropped_out, 300u);
  EXPECT_LT(k.dropped_in + k.dropped_out, 900u);
}

// Late frames: with rate 1 every reply arrives late_ticks ticks later.
TEST(Simulator, LateRepliesArriveTheConfiguredTicksLater) {
  SimConfig c = base_config();
  c.faults.late_rate = 1.0;
  c.faults.late_ticks = 3;
  Harness h(c);
  std::vector<std::size_t> counts;
  for (int t = 0; t < 8; ++t) {
    h.command(2, 0.0);
    counts.push_back(h.tick().size());
  }
  EXPECT_EQ(counts, (std::vector<std::size_t>{0, 0, 0, 1, 1, 1, 1, 1}));
  EXPECT_EQ(h.sim.counters().late, 8u);
}

// Corruption: each reply differs from the one an unfaulted run sends in
// exactly one byte (the random sequence does not depend on the rate).
TEST(Simulator, CorruptedPayloadsDifferInOneByte) {
  SimConfig clean = base_config(9);
  SimConfig dirty = clean;
  dirty.faults.corrupt_rate = 1.0;
  Harness a(clean), b(dirty);
  for (int t = 0; t < 50; ++t) {
    a.command(1, 0.2);
    b.command(1, 0.2);
    const auto fa = a.tick(), fb = b.tick();
    ASSERT_EQ(fa.size(), 1u);
    ASSERT_EQ(fb.size(), 1u);
    int differing = 0;
    for (int i = 0; i < fa[0].len; ++i) differing += fa[0].data[static_cast<std::size_t>(i)] != fb[0].data[static_cast<std::size_t>(i)];
    EXPECT_EQ(differing, 1) << "tick " << t;
  }
  EXPECT_EQ(b.sim.counters().corrupted, 50u);
}

// A silent joint neither hears nor answers inside its window; its watchdog
// then zeroes its torque; outside the window it answers again.
TEST(Simulator, SilentJointStopsAnsweringInItsWindow) {
  SimConfig c = base_config();
  c.drive.watchdog_ticks = 5;
  c.faults.silent = {{true, 10, 20}, 1, 0.0};
  Harness h(c);
  h.enable_all();
  h.tick();
  for (std::uint64_t t = 1; t < 40; ++t) {
    for (std::size_t j = 0; j < 4; ++j) h.command(j, 0.2);
    const auto tick = h.sim.tick();
    int from2 = 0;
    for (const auto& r : decode(h.tick())) from2 += r.drive_id == 2;
    EXPECT_EQ(from2, (tick >= 10 && tick < 30) ? 0 : 1) << "tick " << tick;
    if (tick == 20) {
      EXPECT_EQ(h.sim.truth().tau_applied[1], 0.0);
    }
  }
  EXPECT_EQ(h.sim.counters().silenced, 20u);
}

// Stuck sensor: joint 1's reported position is frozen while the arm moves;
// encoder jump: the report is off by the jump; torque spike: likewise.
TEST(Simulator, SensorFaultsAppearInTheReplies) {
  SimConfig c = base_config();
  c.faults.stuck = {{true, 5, 0}, 0, 0.0};
  c.faults.encoder_jump = {{true, 3, 0}, 2, 0.25};
  c.faults.torque_spike = {{true, 4, 2}, 3, 1.5};
  Harness h(c);
  h.enable_all();
  double stuck_position = 0.0;
  for (std::uint64_t t = 0; t < 200; ++t) {
    for (std::size_t j = 0; j < 4; ++j) h.command(j, 2.0);
    const auto tick = h.sim.tick();
    const JointVector q = h.sim.truth().q;
    const JointVector tau = h.sim.truth().tau_applied;
    const auto replies = decode(h.tick());
    for (const auto& r : replies) {
      if (r.drive_id == 1 && tick == 5) stuck_position = r.position_rad;
      if (r.drive_id == 1 && tick > 5) {
        EXPECT_EQ(r.position_rad, stuck_position);
      }
      if (r.drive_id == 3) {
        EXPECT_NEAR(r.position_rad - q[2], tick >= 3 ? 0.25 : 0.0, 25.0 / 65535.0) << "tick " << tick;
      }
      if (r.drive_id == 4) {
        EXPECT_NEAR(r.torque_Nm - tau[3], (tick == 4 || tick == 5) ? 1.5 : 0.0, 400.0 / 4095.0) << "tick " << tick;
      }
    }
  }
  EXPECT_GT(std::abs(h.sim.truth().q[0] - stuck_position), 0.01);  // the joint did move
}

// Encoders quantise to whole counts, and the torque sensor's seeded noise has
// the configured standard deviation (codec quantisation adds a little).
TEST(Simulator, EncoderCountsAndTorqueNoiseAsConfigured) {
  SimConfig c = base_config();
  c.sensors.encoder_counts_per_rev = 64;  // 0.098 rad per count, far above the codec step
  c.sensors.torque_noise_Nm = 0.5;
  Harness h(c);
  h.enable_all();
  const double count_rad = 2.0 * std::numbers::pi / 64.0;
  const double codec_step_rad = 25.0 / 65535.0;
  double sum = 0.0, sum_sq = 0.0;
  int samples = 0, off_truth = 0;
  for (int t = 0; t < 2000; ++t) {
    for (std::size_t j = 0; j < 4; ++j) h.command(j, 0.3 * std::sin(0.003 * t));
    const JointVector q = h.sim.truth().q;
    const JointVector tau = h.sim.truth().tau_applied;
    for (const auto& r : decode(h.tick())) {
      const auto i = static_cast<Eigen::Index>(r.drive_id - 1);
      const double counts = r.position_rad / count_rad;
      EXPECT_NEAR(counts, std::round(counts), codec_step_rad / count_rad) << "tick " << t;
      EXPECT_LE(std::abs(r.position_rad - q[i]), 0.5 * count_rad + codec_step_rad);
      off_truth += std::abs(r.position_rad - q[i]) > 2.0 * codec_step_rad;
      const double e = r.torque_Nm - tau[i];
      sum += e;
      sum_sq += e * e;
      ++samples;
    }
  }
  ASSERT_EQ(samples, 2000 * 4 + 4);  // plus the answers to the four enter-motor-mode frames
  EXPECT_GT(off_truth, samples / 2) << "positions should be visibly quantised";
  const double mean = sum / samples;
  const double sd = std::sqrt(sum_sq / samples - mean * mean);
  // The codec truncates to its 12-bit torque code (MIT convention), which may
  // bias the mean by up to one step; beyond that only 4 standard errors.
  const double torque_step_Nm = 400.0 / 4095.0;
  EXPECT_LE(std::abs(mean), torque_step_Nm + 4.0 * 0.5 / std::sqrt(samples));
  EXPECT_NEAR(sd, 0.5, 0.05);
}

// Bus gone away: nothing is answered inside the window, everything after.
TEST(Simulator, BusDownLosesEverythingInItsWindow) {
  SimConfig c = base_config();
  Harness h(c);
  FaultConfig f;
  f.bus_down = {true, 5, 10};
  h.sim.set_faults(f);
  for (std::uint64_t t = 0; t < 25; ++t) {
    h.command(0, 0.0);
    const auto tick = h.sim.tick();
    EXPECT_EQ(h.tick().size(), (tick >= 5 && tick < 15) ? 0u : 1u) << "tick " << tick;
  }
  EXPECT_EQ(h.sim.counters().bus_down_lost, 10u);
}

// Run time: the environment can be switched between ticks.
TEST(Simulator, EnvironmentSetAtRunTime) {
  Harness h(base_config());
  h.tick();
  EXPECT_EQ(h.sim.truth().f_ext_W.norm(), 0.0);
  EnvironmentConfig env;
  env.kind = EnvironmentKind::kForce;
  env.direction_W = Eigen::Vector3d::UnitX();
  env.profile = {ProfileShape::kConstant, 4.0, 0.0, 0.0, 0.0};
  h.sim.set_environment(env);
  h.tick();
  EXPECT_NEAR(h.sim.truth().f_ext_W.x(), 4.0, 1e-12);
}

// No allocation in the per-tick path, with every fault, noise and an environment on.
TEST(Simulator, OnTickDoesNotAllocate) {
  SimConfig c = noisy_faulty(3);
  c.sensors.encoder_counts_per_rev = 4096;
  c.faults.silent = {{true, 100, 10}, 1, 0.0};
  c.faults.stuck = {{true, 50, 0}, 0, 0.0};
  c.faults.encoder_jump = {{true, 60, 0}, 2, 0.1};
  c.faults.torque_spike = {{true, 70, 5}, 3, 1.0};
  c.faults.bus_down = {true, 150, 5};
  Harness h(c, test::make_paper_4link());
  h.enable_all();
  std::size_t allocations = 0;
  CanFrame buf[64];
  for (int t = 0; t < 300; ++t) {
    for (std::size_t j = 0; j < 4; ++j) h.command(j, 0.1, 1.0, 0.0, 0.05);
    {
      test::AllocationCounter counter;
      h.sim.on_tick();
      allocations += counter.count();
    }
    while (h.host->receive(buf) > 0) {
    }
    h.network->advance_tick();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_GT(h.sim.counters().late, 0u);
}

// supported_until_enabled: the arm rests at initial_q, whatever its initial
// velocity or the torque asked of disabled drives, and the simulated clock
// (the environment's profile) waits; the first drive enabled takes the
// support away, the arm moves and the clock runs.
TEST(Simulator, SupportedArmRestsUntilTheFirstDriveIsEnabled) {
  SimConfig cfg = base_config();
  cfg.initial_qd = {2.0, 0.0, 0.0, 0.0};
  cfg.supported_until_enabled = true;
  Harness h(cfg);
  const JointVector q0 = Eigen::Vector4d(0.1, 0.4, 0.3, 0.2);
  for (int t = 0; t < 30; ++t) {
    h.command(0, 5.0);  // ignored: the drive is disabled
    h.tick();
  }
  EXPECT_EQ(h.sim.truth().q, q0);  // bit for bit: nothing integrated
  EXPECT_EQ(h.sim.truth().qd, JointVector::Zero(4));
  EXPECT_EQ(h.sim.truth().time_s, 0.0);
  h.enable_all();
  h.tick();
  EXPECT_NEAR(h.sim.truth().time_s, 1e-3, 1e-12);
  for (int t = 0; t < 20; ++t) {
    h.command(0, 2.0);
    h.tick();
  }
  EXPECT_GT(h.sim.truth().q[0] - q0[0], 1e-3);  // free once enabled

  // Without the support the same initial velocity moves the arm at once.
  cfg.supported_until_enabled = false;
  Harness free_arm(cfg);
  free_arm.tick();
  EXPECT_GT(free_arm.sim.truth().q[0] - q0[0], 1e-3);
}

// A catch-up period after a stall: the arm moves on, nothing is answered;
// the commands that waited are answered by the next tick with the state of
// then (the reply reports the position after the unattended periods).
TEST(Simulator, UnattendedTicksMoveTheArmAndLateCommandsGetTheStateOfNow) {
  SimConfig cfg = base_config();
  cfg.initial_qd = {1.0, 0.0, 0.0, 0.0};
  Harness h(cfg);
  h.enable_all();
  h.tick();
  h.command(0, 0.0);
  const double q_before = h.sim.truth().q[0];
  for (int k = 0; k < 5; ++k) h.sim.on_unattended_tick();
  EXPECT_EQ(h.sim.counters().unattended_ticks, 5u);
  EXPECT_EQ(h.sim.tick(), 6u);
  EXPECT_GT(h.sim.truth().q[0] - q_before, 4e-3);  // about 5 ms at 1 rad/s
  const double q_now = h.sim.truth().q[0];
  const std::vector<drivers::MitReply> replies = decode(h.tick());
  ASSERT_EQ(replies.size(), 1u);  // the waiting command, answered once
  EXPECT_NEAR(replies[0].position_rad, q_now, 2e-3);  // 16-bit position quantisation
  EXPECT_GT(std::abs(replies[0].position_rad - q_before), 3e-3);
}

TEST(Simulator, RejectsAMismatchedJointMapAndBadInitialState) {
  SimConfig c = base_config();
  EXPECT_THROW(Simulator(test::make_paper_4link(), test::one_bus_map(3), c), std::runtime_error);
  c.initial_q = {0.0, 0.0};
  try {
    Simulator sim(test::make_paper_4link(), test::one_bus_map(4), c);
    FAIL() << "no error for a 2-value initial_q";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("initial_q"), std::string::npos) << e.what();
  }
  c.initial_q.clear();
  Simulator sim(test::make_paper_4link(), test::one_bus_map(4), c);
  auto network = drivers::LoopbackNetwork::create("x");
  auto a = network->open_node(), b = network->open_node();
  drivers::CanBus* two[] = {a.get(), b.get()};
  EXPECT_THROW(sim.attach(std::span<drivers::CanBus* const>(two)), std::runtime_error);
}

}  // namespace
}  // namespace stiffrt::sim_bus
