// The hostile table, feedback plausibility: replies from the right id at
// twice the rate, position jumps the reported velocity does not allow, and
// legitimate fast motion that must not trip either check. First on the joint
// map alone (each row a script of replies per tick and the counters it must
// give), then through the whole loop in lockstep (the fault, its reason, no
// heap), then on the wire (the counters in LCM timing_stats, via memq://).
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <stiffrt_lcm/timing_stats.hpp>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "lockstep_runtime.hpp"
#include "loopback_udp_socket.hpp"
#include "one_joint_map.hpp"
#include "stiffrt/drivers/joint_map/joint_bus_map.hpp"
#include "stiffrt/drivers/buses/loopback_bus.hpp"
#include "stiffrt/drivers/protocols/mit/mit_protocol.hpp"
#include "stiffrt/drivers/buses/udp_bus.hpp"
#include "stiffrt/firmware_rt/safety/feedback_integrity.hpp"
#include "stiffrt/firmware_rt/reporting/run_summary.hpp"
#include "stiffrt/firmware_rt/tick/runtime.hpp"
#include "stiffrt/firmware_rt/telemetry/telemetry_publisher.hpp"
#include "stiffrt/sim_link/simulated_link.hpp"

namespace stiffrt::firmware_rt {
namespace {

// ---- the joint map alone: one MIT joint, default ranges (±12.5 rad in 16
// bits, ±65 rad/s in 12 bits), 1 kHz, position_jump_tolerance 0.005 rad.
constexpr double kPeriod_s = 1e-3;
constexpr double kPositionStep_rad = 25.0 / 65535.0;
constexpr double kVelocityStep_rad_s = 130.0 / 4095.0;
constexpr double kTolerance_rad = 0.005;

drivers::JointBusMap one_joint_map() {
  return drivers::JointBusMap(test_support::one_joint_map_config("hostile_feedback"));
}

drivers::CanFrame reply(double q_rad, double v_rad_s) {
  drivers::MitReply r;
  r.drive_id = 1;
  r.position_rad = q_rad;
  r.velocity_rad_s = v_rad_s;
  drivers::CanFrame f;
  drivers::MitCodec::encode_reply(r, drivers::MitRanges{}, 0, 6, f);
  return f;
}

struct Sample {
  double q_rad, v_rad_s;
};
struct FeedbackRow {
  std::string name;
  std::vector<std::vector<Sample>> ticks;  // the replies drained in each tick
  std::uint64_t excess_replies;
  std::uint64_t position_jumps;
};

// n ticks of one reply each, moving at v from q0.
std::vector<std::vector<Sample>> moving(int n, double v_rad_s, double q0_rad = 0.0) {
  std::vector<std::vector<Sample>> t;
  for (int k = 0; k < n; ++k) t.push_back({{q0_rad + v_rad_s * kPeriod_s * k, v_rad_s}});
  return t;
}

std::vector<FeedbackRow> feedback_table() {
  std::vector<FeedbackRow> rows;
  rows.push_back({"SteadyOneReplyPerTick", moving(50, 2.0), 0, 0});
  // 20 rad/s (≈ 1150 °/s, beyond any arm here) advancing 20 mrad per tick.
  rows.push_back({"LegitFastMotion20RadPerS", moving(50, 20.0, -0.5), 0, 0});
  rows.push_back({"LegitFastMotionBackwards", moving(50, -35.0, 0.8), 0, 0});
  {
    // The forged duplicate: every tick the drive's reply and a copy.
    std::vector<std::vector<Sample>> t;
    for (int k = 0; k < 20; ++k) t.push_back({{0.1, 0.0}, {0.1, 0.0}});
    rows.push_back({"DuplicateReplyEveryTick", t, 20, 0});
  }
  // Delivery jitter: a reply drained a tick late arrives with the next one.
  rows.push_back({"LateReplyThenTwoInOneTick",
                  {{{0.0, 1.0}}, {}, {{0.001, 1.0}, {0.002, 1.0}}, {{0.003, 1.0}}, {}, {{0.004, 1.0}, {0.005, 1.0}}},
                  0, 0});
  // A drive (or robot process) that fell behind delivers its backlog at
  // once: up to stale_after_ticks (3) silent ticks carry their replies over
  // (issue 21: the emulated kernel guest, where the robot process stalls for
  // ticks, saw "excess replies" that were one reply per command, late).
  rows.push_back({"ThreeRepliesAfterTwoSilentTicks", {{{0.0, 0.0}}, {}, {}, {{0.0, 0.0}, {0.0, 0.0}, {0.0, 0.0}}}, 0, 0});
  rows.push_back({"FourRepliesAfterThreeSilentTicks", {{{0.0, 0.0}}, {}, {}, {}, {{0.0, 0.0}, {0.0, 0.0}, {0.0, 0.0}, {0.0, 0.0}}}, 0, 0});
  // Beyond the stale limit the backlog is not credited: five silent ticks,
  // six replies, credit 1 + 3: two too many.
  rows.push_back({"SixRepliesAfterFiveSilentTicks",
                  {{{0.0, 0.0}}, {}, {}, {}, {}, {}, {{0.0, 0.0}, {0.0, 0.0}, {0.0, 0.0}, {0.0, 0.0}, {0.0, 0.0}, {0.0, 0.0}}},
                  2, 0});
  {
    // After the backlog the allowance is one per tick again: a copy of every reply is caught at once.
    std::vector<std::vector<Sample>> t = {{{0.0, 0.0}}, {}, {}, {}, {{0.0, 0.0}, {0.0, 0.0}, {0.0, 0.0}, {0.0, 0.0}}};
    for (int k = 0; k < 5; ++k) t.push_back({{0.0, 0.0}, {0.0, 0.0}});
    rows.push_back({"DuplicatesAfterABacklogAreCaughtAtOnce", t, 5, 0});
  }
  rows.push_back({"JumpWithZeroVelocity", {{{0.0, 0.0}}, {{0.1, 0.0}}}, 0, 1});
  rows.push_back({"JumpOutAndBack", {{{0.0, 0.0}}, {{0.3, 0.0}}, {{0.0, 0.0}}}, 0, 2});
  rows.push_back({"StepWithinTheTolerance", {{{0.0, 0.0}}, {{0.004, 0.0}}}, 0, 0});
  rows.push_back({"StepJustBeyondTheTolerance", {{{0.0, 0.0}}, {{0.0068, 0.0}}}, 0, 1});
  // 10 rad/s allows 20 mrad over one tick plus the jitter tick; 50 mrad is not.
  rows.push_back({"StepTheVelocityAllows", {{{0.0, 10.0}}, {{0.015, 10.0}}}, 0, 0});
  rows.push_back({"StepTheVelocityContradicts", {{{0.0, 10.0}}, {{0.05, 10.0}}, {{0.10, 10.0}}}, 0, 2});
  // After a gap the allowance grows with the elapsed time (four ticks of silence).
  rows.push_back({"GapGrowsTheAllowance", {{{0.0, 5.0}}, {}, {}, {}, {}, {{0.025, 5.0}}}, 0, 0});
  {
    // A forger at the same id sending a far position between the drive's replies.
    std::vector<std::vector<Sample>> t;
    for (int k = 0; k < 10; ++k) t.push_back({{0.2, 0.0}, {1.2, 0.0}});
    rows.push_back({"ForgedFarPositionEveryTick", t, 10, 19});
  }
  return rows;
}

class HostileFeedback : public ::testing::TestWithParam<FeedbackRow> {};

TEST_P(HostileFeedback, IsCountedPerJointAndFlagsItsTick) {
  const FeedbackRow& row = GetParam();
  drivers::JointBusMap map = one_joint_map();
  std::uint64_t before = 0;
  for (std::size_t t = 0; t < row.ticks.size(); ++t) {
    const std::uint64_t tick = t + 1;
    for (const Sample& s : row.ticks[t]) map.decode(reply(s.q_rad, s.v_rad_s), tick);
    map.update_freshness(tick);
    const std::uint64_t now = map.counters(0).excess_replies + map.counters(0).position_jumps;
    EXPECT_EQ(map.implausible_at(0, tick), now > before) << "tick " << tick;
    before = now;
  }
  EXPECT_EQ(map.counters(0).excess_replies, row.excess_replies);
  EXPECT_EQ(map.counters(0).position_jumps, row.position_jumps);
}

INSTANTIATE_TEST_SUITE_P(Table, HostileFeedback, ::testing::ValuesIn(feedback_table()),
                         [](const ::testing::TestParamInfo<FeedbackRow>& i) { return i.param.name; });

// A loop that tolerates 500 silent ticks (safety.stale_feedback_ticks)
// credits the whole backlog of a robot process that stalled 100 ticks: one
// late reply per command is no excess; one more than the commands is.
TEST(HostileFeedbackBacklog, TheToleratedSilenceIsCreditedInFull) {
  for (const int extra : {0, 1}) {
    drivers::JointBusMap map = one_joint_map();
    map.set_reply_backlog_ticks(500);
    std::uint64_t tick = 1;
    map.decode(reply(0.0, 0.0), tick);
    map.update_freshness(tick);
    for (int k = 0; k < 100; ++k) map.update_freshness(++tick);
    ++tick;
    for (int k = 0; k < 101 + extra; ++k) map.decode(reply(0.0, 0.0), tick);
    map.update_freshness(tick);
    EXPECT_EQ(map.counters(0).excess_replies, static_cast<std::uint64_t>(extra)) << "extra " << extra;
  }
}

// The bound, written out by hand from the documented formula over the
// decoded values (the encoder quantises what the test sends): a step just
// inside it passes, one just outside is a jump, for several gaps and speeds.
TEST(HostileFeedbackBound, IsVelocityTimesElapsedPlusQuantisationPlusTolerance) {
  int inside = 0, outside = 0;
  for (const int gap_ticks : {1, 2, 5}) {
    for (const double v : {0.0, 0.7, -3.0, 12.0}) {
      for (double step = -0.02; step <= 0.08; step += 0.0011) {
        drivers::JointBusMap map = one_joint_map();
        map.decode(reply(0.1, v), 1);
        map.update_freshness(1);
        const drivers::JointFeedback first = map.feedback(0);
        const std::uint64_t tick = 1 + static_cast<std::uint64_t>(gap_ticks);
        map.decode(reply(0.1 + v * kPeriod_s * gap_ticks + step, v), tick);
        const drivers::JointFeedback second = map.feedback(0);
        const double dt_s = (gap_ticks + 1) * kPeriod_s;
        const double allowed = std::max(std::abs(first.velocity_rad_s), std::abs(second.velocity_rad_s)) * dt_s +
                               2.0 * kPositionStep_rad + kVelocityStep_rad_s * dt_s + kTolerance_rad;
        const double change = std::abs(second.position_rad - first.position_rad);
        if (std::abs(change - allowed) < 1e-9) continue;  // on the bound: rounding decides
        const bool jump = change > allowed;
        EXPECT_EQ(map.counters(0).position_jumps, jump ? 1u : 0u)
            << "gap " << gap_ticks << " v " << v << " change " << change << " allowed " << allowed;
        (jump ? outside : inside) += 1;
      }
    }
  }
  EXPECT_GT(inside, 50);
  EXPECT_GT(outside, 50);
}

// ---- the whole loop in lockstep on the simulated 4-link arm (joints 1, 2
// on bus a; 3, 4 on bus b).
const std::string kDemo4Link = std::string(STIFFRT_CONFIG_DIR) + "/demo_4link_sim.yaml";

RuntimeOptions lockstep() { return test_support::lockstep_options(); }
bool run_until_active(Runtime& rt) { return test_support::run_until(rt, Mode::kActive, 2000); }

sim_link::SimulatedLink& sim_link_of(Runtime& rt) {
  auto* link = dynamic_cast<sim_link::SimulatedLink*>(&rt.link());
  if (link == nullptr) throw std::runtime_error("not the simulated link");
  return *link;
}

std::uint64_t total(const std::vector<std::uint64_t>& v) {
  std::uint64_t t = 0;
  for (auto x : v) t += x;
  return t;
}

// Every frame on bus a delivered twice (commands to the drives and their
// replies): from the first doubled tick on, joints 1 and 2 get more replies
// than they were sent commands. With the defaults (5 of the last 20 ticks)
// the loop faults on the fifth flagged tick, without touching the heap.
TEST(HostileFeedbackLoop, DuplicatedRepliesFaultWhenTheyPersist) {
  Runtime rt(load_runtime_config(kDemo4Link), lockstep());
  ASSERT_TRUE(run_until_active(rt));
  for (int i = 0; i < 200; ++i) ASSERT_TRUE(rt.tick());
  drivers::LoopbackFaults doubled;
  doubled.duplicate_probability = 1.0;
  sim_link_of(rt).network(0).set_faults(doubled);
  test::AllocationCounter counter;
  int ticks = 0;
  while (rt.mode() == Mode::kActive && ticks < 100) {
    ASSERT_TRUE(rt.tick());
    ++ticks;
  }
  EXPECT_EQ(counter.count(), 0u) << "the plausibility checks or the fault allocated";
  ASSERT_EQ(rt.mode(), Mode::kFault);
  // Doubled now, drained next tick: flagged from the second tick on.
  EXPECT_GE(ticks, 5);
  EXPECT_LE(ticks, 7);
  const RunSummary s = rt.summary();
  ASSERT_EQ(s.faults.size(), 1u);
  EXPECT_NE(s.faults[0].reason.find("joint 1 feedback implausible in 5 of the last 20 ticks"), std::string::npos)
      << s.faults[0].reason;
  EXPECT_NE(s.faults[0].reason.find("excess replies"), std::string::npos);
  ASSERT_EQ(s.feedback_excess_replies.size(), 4u);
  EXPECT_GE(s.feedback_excess_replies[0], 4u);
  EXPECT_GE(s.feedback_excess_replies[1], 4u);
  EXPECT_EQ(s.feedback_excess_replies[2], 0u);  // bus b was left alone
  EXPECT_EQ(s.feedback_excess_replies[3], 0u);
  EXPECT_EQ(total(s.feedback_position_jumps), 0u);  // a copy repeats the position
  // Summary text and JSON carry them.
  EXPECT_NE(format_summary_text(s).find("excess replies (per joint "), std::string::npos);
  EXPECT_NE(summary_json(s).find("\"feedback_excess_replies_per_joint\""), std::string::npos);
}

// A third node on bus b forging joint 3's reply (right id, 0.3 rad off, zero
// velocity) every tick: position jumps both ways and an excess reply per
// tick. safety.plausibility_fault_ticks = 0 only counts them.
TEST(HostileFeedbackLoop, ForgedRepliesAreCountedAndFaultUnlessCountOnly) {
  for (const bool count_only : {false, true}) {
    RuntimeConfig config = load_runtime_config(kDemo4Link);
    if (count_only) config.safety.plausibility_fault_ticks = 0;
    Runtime rt(config, lockstep());
    auto forger = sim_link_of(rt).network(1).open_node();  // start-up: allocates its ring
    ASSERT_TRUE(run_until_active(rt));
    const drivers::JointConfig& j3 = rt.joint_map().config().joints[2];
    const std::uint32_t host_id = rt.joint_map().config().buses[1].host_id;
    // A constant position 0.3 rad (joint side) from where the joint was.
    drivers::MitReply r;
    r.drive_id = j3.drive_id;
    r.position_rad = (rt.measured_q_rad()[2] + 0.3) * j3.gear_ratio * j3.direction + j3.zero_offset_rad;
    drivers::CanFrame forged;
    drivers::MitCodec::encode_reply(r, j3.ranges, host_id, j3.reply_len, forged);
    test::AllocationCounter counter;
    int ticks = 0;
    for (; ticks < 30 && rt.mode() == Mode::kActive; ++ticks) {
      ASSERT_EQ(forger->send(forged), drivers::SendStatus::kOk);
      ASSERT_TRUE(rt.tick());
    }
    EXPECT_EQ(counter.count(), 0u);
    const RunSummary s = rt.summary();
    EXPECT_GE(s.feedback_position_jumps[2], 4u) << "count_only " << count_only;
    EXPECT_GE(s.feedback_excess_replies[2], 3u);
    EXPECT_EQ(s.feedback_position_jumps[0] + s.feedback_position_jumps[1] + s.feedback_position_jumps[3], 0u);
    if (count_only) {
      // Counted, never faulted on. The loop still takes the forged position
      // as its measurement (the last reply of a tick wins), which is why
      // faulting is the default: on the light 4-link arm the stiffness
      // torque towards a 0.3 rad offset drives joint 4 past its velocity
      // limit within some ten ticks, and the watchdog faults on that.
      for (const auto& f : s.faults) EXPECT_EQ(f.reason.find("implausible"), std::string::npos) << f.reason;
      EXPECT_GE(ticks, 8);
    } else {
      ASSERT_EQ(rt.mode(), Mode::kFault);
      EXPECT_LE(ticks, 8);
      ASSERT_FALSE(s.faults.empty());
      EXPECT_NE(s.faults[0].reason.find("joint 3 feedback implausible"), std::string::npos) << s.faults[0].reason;
    }
  }
}

// Legitimate motion: every demo (the push of the 4-link arm, the 7-joint
// arms on three buses) runs 4 s in lockstep with no implausible reply and no
// fault. The golden logs replay bit-exact (ctest golden_replay_*).
TEST(HostileFeedbackLoop, DemosRunWithoutAnImplausibleReply) {
  for (const char* name : {"demo_4link_sim", "demo_lwr4_sim", "demo_franka_panda_sim", "demo_kinova_gen3_sim",
                           "demo_kuka_iiwa14_sim", "demo_ur5e_sim"}) {
    Runtime rt(load_runtime_config(std::string(STIFFRT_CONFIG_DIR) + "/" + name + ".yaml"), lockstep());
    for (int i = 0; i < 4000; ++i) ASSERT_TRUE(rt.tick()) << name;
    const RunSummary s = rt.summary();
    EXPECT_TRUE(s.faults.empty()) << name << ": " << (s.faults.empty() ? "" : s.faults[0].reason);
    EXPECT_EQ(total(s.feedback_position_jumps), 0u) << name;
    EXPECT_EQ(total(s.feedback_excess_replies), 0u) << name;
    EXPECT_EQ(rt.mode(), Mode::kActive) << name;
  }
}

// ---- on the wire: every timing_stats message carries the integrity counters.
void collect_timing(const lcm::ReceiveBuffer*, const std::string&, const stiffrt_lcm::timing_stats* m,
                    std::vector<stiffrt_lcm::timing_stats>* out) {
  out->push_back(*m);
}

TEST(HostileFeedbackLcm, TimingStatsCarryThePlausibilityCountersOfTheLoop) {
  RuntimeConfig config = load_runtime_config(kDemo4Link);
  config.safety.plausibility_fault_ticks = 0;  // count only, so the run goes on
  config.lcm.timing_period_ticks = 1;          // a message every tick
  Runtime rt(config, lockstep());
  lcm::LCM lcm("memq://");
  ASSERT_TRUE(lcm.good());
  const ChannelNames ch = ChannelNames::with_prefix("HOSTILE_FB_");
  std::vector<stiffrt_lcm::timing_stats> got;
  lcm.subscribeFunction(ch.timing, &collect_timing, &got);
  TelemetryPublisher publisher(&lcm, rt.telemetry_rings(), ch);
  ASSERT_TRUE(run_until_active(rt));
  drivers::LoopbackFaults doubled;
  doubled.duplicate_probability = 1.0;
  sim_link_of(rt).network(1).set_faults(doubled);
  for (int i = 0; i < 30; ++i) {
    ASSERT_TRUE(rt.tick());
    publisher.drain_once();
  }
  while (lcm.handleTimeout(0) > 0) {
  }
  ASSERT_FALSE(got.empty());
  const stiffrt_lcm::timing_stats& last = got.back();
  const FeedbackIntegrity now = feedback_integrity(rt.joint_map(), rt.link().buses());
  EXPECT_GT(now.feedback_excess_replies, 20u);
  EXPECT_EQ(static_cast<std::uint64_t>(last.feedback_excess_replies), now.feedback_excess_replies);
  EXPECT_EQ(static_cast<std::uint64_t>(last.feedback_position_jumps), now.feedback_position_jumps);
  EXPECT_EQ(last.bus_rx_foreign, 0);
}

// The UDP bus's foreign-datagram count reaches timing_stats (bus_rx_foreign),
// not only the summary: a forged datagram from a third socket, summed by
// feedback_integrity, published through memq://.
TEST(HostileFeedbackLcm, ForeignDatagramsReachTimingStats) {
  test_support::LoopbackUdpSocket peer, intruder;
  drivers::UdpBusOptions o;
  o.remote_port = peer.port();
  std::vector<std::unique_ptr<drivers::CanBus>> buses;
  buses.push_back(std::make_unique<drivers::UdpBus>(o));
  auto* udp = static_cast<drivers::UdpBus*>(buses.back().get());
  drivers::BusSet set(std::move(buses));
  const std::uint8_t junk[4] = {1, 2, 3, 4};
  for (int i = 0; i < 3; ++i) intruder.send_to(udp->local_port(), junk);
  std::array<drivers::CanFrame, 8> frames{};
  for (int empty = 0; empty < 2;) empty = set.receive(frames) == 0 ? empty + 1 : 0;
  peer.close();
  intruder.close();
  drivers::JointBusMap map = one_joint_map();

  auto rings = std::make_unique<TelemetryRings>();
  lcm::LCM lcm("memq://");
  ASSERT_TRUE(lcm.good());
  const ChannelNames ch = ChannelNames::with_prefix("HOSTILE_UDP_");
  std::vector<stiffrt_lcm::timing_stats> got;
  lcm.subscribeFunction(ch.timing, &collect_timing, &got);
  TelemetryPublisher publisher(&lcm, *rings, ch);
  TimingSample sample;
  sample.integrity = feedback_integrity(map, set);
  ASSERT_TRUE(rings->timing.try_push(sample));
  publisher.drain_once();
  while (lcm.handleTimeout(0) > 0) {
  }
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].bus_rx_foreign, 3);
  EXPECT_EQ(got[0].bus_rx_malformed, 0);
}

}  // namespace
}  // namespace stiffrt::firmware_rt
