// Replay building blocks without a runtime: cutting a log into ticks (exact
// for --record-can logs, by arrival for plain candump logs), reading host
// frames back joint-side, comparing two command streams, and the safety
// checks. Streams are built here with the drivers' own encoder from torque
// tables, so every expected value is known before the code under test runs.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "stiffrt/drivers/joint_map/joint_bus_map.hpp"
#include "stiffrt/drivers/joint_map/joint_map_config.hpp"
#include "stiffrt/drivers/protocols/mit/mit_protocol.hpp"
#include "stiffrt/replay/replay_check.hpp"
#include "stiffrt/replay/replay_log.hpp"

using namespace stiffrt::firmware_rt;
using namespace stiffrt::drivers;

namespace {

constexpr std::int64_t kPeriod = 1'000'000;  // 1 kHz
constexpr std::int64_t kT0 = 1'765'753'200'000'000'000LL;

// Joint 2 runs through a gear of 2 with the sign reversed: joint torque = -2 · drive torque.
JointBusMap two_joint_map() {
  return JointBusMap(parse_joint_map(R"(
tick_rate_hz: 1000
buses:
  - {name: a, uri: "socketcan:can0", bitrate_bps: 1000000, host_id: 0}
joints:
  - {name: shoulder, bus: a, drive_id: 1}
  - {name: elbow, bus: a, drive_id: 2, direction: -1, gear_ratio: 2.0}
)", "two.yaml"));
}

CanFrame command(const JointBusMap& map, std::size_t joint, double joint_torque_Nm) {
  MitCommand c;
  c.drive_id = static_cast<std::uint8_t>(joint + 1);
  c.torque_Nm = map.drive_torque_Nm(joint, joint_torque_Nm);
  CanFrame f;
  MitCodec::encode_command(c, map.config().joints[joint].ranges, f);
  f.bus = 0;
  return f;
}

CanFrame reply(const JointBusMap& map, std::size_t joint) {
  MitReply r;
  r.drive_id = static_cast<std::uint8_t>(joint + 1);
  CanFrame f;
  MitCodec::encode_reply(r, map.config().joints[joint].ranges, 0, 6, f);
  return f;
}

// torques[k][j] → one command per joint per tick.
HostFramesPerTick stream(const JointBusMap& map, const std::vector<std::vector<double>>& torques) {
  HostFramesPerTick s;
  for (const auto& row : torques) {
    s.emplace_back();
    for (std::size_t j = 0; j < row.size(); ++j) s.back().push_back(command(map, j, row[j]));
  }
  return s;
}

LogRecord rec(CanFrame f, std::int64_t t, Direction d) {
  f.timestamp_ns = t;
  return {f, "can0", d};
}

double resolution(const JointBusMap& map, std::size_t j) {  // one code step of the torque field, joint side
  const auto& r = map.config().joints[j].ranges;
  return (r.torque_max_Nm - r.torque_min_Nm) / 4095.0 * map.config().joints[j].gear_ratio;
}

}  // namespace

// --record-can stamps every frame with its tick's time: R frames of tick k are delivered at tick k.
TEST(ReplayLog, RecordedLogIsCutExactlyAtItsTicks) {
  const JointBusMap map = two_joint_map();
  std::vector<LogRecord> log;
  for (int k = 0; k < 4; ++k) {
    const std::int64_t t = kT0 + k * kPeriod;
    if (k > 0) log.push_back(rec(reply(map, 0), t, Direction::kRx));
    log.push_back(rec(command(map, 0, 0.5 * k), t, Direction::kTx));
    log.push_back(rec(command(map, 1, -0.25 * k), t, Direction::kTx));
  }
  const TickedLog t = split_into_ticks(log, map, kPeriod, "rec.log");
  ASSERT_EQ(t.ticks.size(), 4u);
  EXPECT_EQ(t.t0_ns, kT0);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(t.ticks[k].from_host.size(), 2u) << k;
    EXPECT_EQ(t.ticks[k].to_host.size(), k > 0 ? 1u : 0u) << k;
  }
}

// A plain `candump -l` (no T/R marks) of a real PC: commands jitter by a few
// µs, replies arrive ~400 µs later and reach the loop at the next tick. The
// direction comes from the protocol (MIT replies arrive on host_id 0).
TEST(ReplayLog, UnmarkedCandumpIsCutByArrival) {
  const JointBusMap map = two_joint_map();
  std::vector<LogRecord> log;
  for (int k = 0; k < 3; ++k) {
    const std::int64_t t = kT0 + k * kPeriod + (k == 1 ? 37'000 : 0);  // tick 1 woke 37 µs late
    log.push_back(rec(command(map, 0, 1.0), t, Direction::kUnknown));
    log.push_back(rec(command(map, 1, 1.0), t + 12'000, Direction::kUnknown));
    log.push_back(rec(reply(map, 0), t + 400'000, Direction::kUnknown));
    log.push_back(rec(reply(map, 1), t + 650'000, Direction::kUnknown));
  }
  LogRecord other = rec(command(map, 0, 0.0), kT0, Direction::kTx);
  other.interface = "can7";
  log.push_back(other);
  const TickedLog t = split_into_ticks(log, map, kPeriod, "plain.log");
  EXPECT_EQ(t.frames_other_interfaces, 1u);
  ASSERT_EQ(t.ticks.size(), 3u);  // replies after the last command reach no tick
  EXPECT_EQ(t.ticks[0].to_host.size(), 0u);
  EXPECT_EQ(t.ticks[1].to_host.size(), 2u);
  EXPECT_EQ(t.ticks[2].to_host.size(), 2u);
  for (const auto& tick : t.ticks) EXPECT_EQ(tick.from_host.size(), 2u);
  const auto fb = feedback_per_tick(t, map);
  EXPECT_TRUE(fb[1][0] && fb[1][1] && fb[2][0] && fb[2][1]);
  EXPECT_FALSE(fb[0][0] || fb[0][1]);
}

TEST(ReplayLog, LogsThatCannotBeReplayedAreRefusedWithTheReason) {
  const JointBusMap map = two_joint_map();
  LogRecord elsewhere = rec(command(map, 0, 1.0), kT0, Direction::kTx);
  elsewhere.interface = "vcan3";
  try {
    split_into_ticks(std::vector<LogRecord>{elsewhere}, map, kPeriod, "x.log");
    FAIL();
  } catch (const ReplayError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("x.log: no frame is on a bus of the joint map"), std::string::npos) << msg;
    EXPECT_NE(msg.find("vcan3"), std::string::npos) << msg;
    EXPECT_NE(msg.find("a (socketcan:can0)"), std::string::npos) << msg;
  }
  const std::vector<LogRecord> only_replies = {rec(reply(map, 0), kT0, Direction::kRx)};
  EXPECT_THROW(split_into_ticks(only_replies, map, kPeriod, "y.log"), ReplayError);
}

// Joint side through the map: τ_joint = direction · gear · τ_drive, to one code step.
TEST(ReplayLog, HostFramesReadBackJointSide) {
  const JointBusMap map = two_joint_map();
  const HostFrameView v = describe_host_frame(command(map, 1, 7.3), map);
  ASSERT_TRUE(v.joint.has_value());
  EXPECT_EQ(*v.joint, 1u);
  EXPECT_EQ(v.kind, "torque");
  ASSERT_TRUE(v.torque_Nm.has_value());
  EXPECT_NEAR(*v.torque_Nm, 7.3, resolution(map, 1));
  EXPECT_DOUBLE_EQ(v.torque_resolution_Nm, 36.0 / 4095.0 * 2.0);
  CanFrame exit;
  MitCodec::encode_special(1, MitSpecial::kExitMotorMode, exit);
  EXPECT_EQ(describe_host_frame(exit, map).kind, "exit_motor_mode");
  CanFrame stranger;
  stranger.id = 0x55;
  stranger.len = 8;
  EXPECT_EQ(describe_host_frame(stranger, map).kind, "unknown");
}

TEST(ReplayCompare, IdenticalStreamsAreBitExact) {
  const JointBusMap map = two_joint_map();
  const auto s = stream(map, {{0.0, 0.0}, {0.5, -0.5}, {1.0, -1.0}});
  const CompareResult r = compare_host_frames(s, s, map, 0.0);
  EXPECT_TRUE(r.bit_exact);
  EXPECT_TRUE(r.within_tolerance);
  EXPECT_FALSE(r.first.has_value());
  EXPECT_EQ(r.per_joint[0].compared_ticks, 3u);
  EXPECT_EQ(r.per_joint[1].max_abs_Nm, 0.0);
}

// Frame order inside a tick does not matter (buses interleave), content does.
TEST(ReplayCompare, OrderWithinATickIsIgnored) {
  const JointBusMap map = two_joint_map();
  auto a = stream(map, {{0.5, -0.5}});
  auto b = a;
  std::swap(b[0][0], b[0][1]);
  EXPECT_TRUE(compare_host_frames(a, b, map, 0.0).bit_exact);
}

// Joint 2's torque moves by 0.4 N·m from tick 2 on: the first divergence
// names tick 2, joint 2 (index 1) and the field with both values; the
// summary measures 0.4 N·m to a code step; a 0.5 N·m tolerance accepts it.
TEST(ReplayCompare, FirstDivergenceAndTorqueSummary) {
  const JointBusMap map = two_joint_map();
  const auto rec_s = stream(map, {{0, 0}, {1, 1}, {2, 2}, {3, 3}});
  const auto pro_s = stream(map, {{0, 0}, {1, 1}, {2, 2.4}, {3, 3.4}});
  const CompareResult r = compare_host_frames(rec_s, pro_s, map, 0.0);
  EXPECT_FALSE(r.bit_exact);
  EXPECT_FALSE(r.within_tolerance);
  ASSERT_TRUE(r.first.has_value());
  EXPECT_EQ(r.first->tick, 2);
  ASSERT_TRUE(r.first->joint.has_value());
  EXPECT_EQ(*r.first->joint, 1u);
  EXPECT_EQ(r.first->field, "torque_Nm");
  EXPECT_NEAR(std::stod(r.first->recorded), 2.0, resolution(map, 1));
  EXPECT_NEAR(std::stod(r.first->produced), 2.4, resolution(map, 1));
  EXPECT_EQ(r.per_joint[0].differing_ticks, 0u);
  EXPECT_EQ(r.per_joint[1].differing_ticks, 2u);
  EXPECT_NEAR(r.per_joint[1].max_abs_Nm, 0.4, 2 * resolution(map, 1));
  EXPECT_NEAR(r.per_joint[1].rms_Nm, 0.4 * std::sqrt(0.5), 2 * resolution(map, 1));
  EXPECT_TRUE(compare_host_frames(rec_s, pro_s, map, 0.5).within_tolerance);
  EXPECT_FALSE(compare_host_frames(rec_s, pro_s, map, 0.3).within_tolerance);
}

TEST(ReplayCompare, MissingFrameIsAFrameCountDivergence) {
  const JointBusMap map = two_joint_map();
  const auto rec_s = stream(map, {{0, 0}, {1, 1}});
  auto pro_s = rec_s;
  pro_s[1].pop_back();
  const CompareResult r = compare_host_frames(rec_s, pro_s, map, 100.0);
  EXPECT_FALSE(r.within_tolerance);  // a tolerance covers torques only
  ASSERT_TRUE(r.first.has_value());
  EXPECT_EQ(r.first->tick, 1);
  EXPECT_EQ(r.first->field, "frame count");
}

namespace {
SafetyLimits limits_for_test() {
  SafetyLimits l;
  l.torque_limit_Nm = {5.0, 4.0};
  l.torque_rate_Nm_s = 500.0;  // 0.5 N·m per tick at 1 kHz
  l.period_s = 1e-3;
  l.stale_after_ticks = 1;
  l.stale_feedback_ticks = 2;  // a gap may last 1 + 2 = 3 ticks
  l.fault_torque_fraction = 0.2;  // bounds 1.0 and 0.8 N·m
  return l;
}
std::vector<std::vector<bool>> all_feedback(std::size_t ticks) {
  return std::vector<std::vector<bool>>(ticks, std::vector<bool>(2, true));
}
}  // namespace

TEST(ReplaySafety, TorqueAboveLimitAndStepAboveRateAreFound) {
  const JointBusMap map = two_joint_map();
  // Joint 1 climbs by 0.5 per tick (at the rate limit) to 4.5; joint 2 jumps 0 -> 2 at tick 3, later to 4.4 (> 4).
  const auto s = stream(map, {{0, 0}, {0.5, 0}, {1.0, 0}, {1.5, 2.0}, {2.0, 2.4}, {2.5, 2.8}, {3.0, 3.2}, {3.5, 3.6},
                              {4.0, 4.0}, {4.5, 4.4}});
  const SafetyResult r = check_safety(s, all_feedback(s.size()), map, limits_for_test());
  ASSERT_EQ(r.violations.size(), 2u);
  EXPECT_EQ(r.violations[0].tick, 3);
  EXPECT_EQ(*r.violations[0].joint, 1u);
  EXPECT_NE(r.violations[0].what.find("torque step"), std::string::npos);
  EXPECT_EQ(r.violations[1].tick, 9);
  EXPECT_NE(r.violations[1].what.find("above the limit"), std::string::npos);
  EXPECT_TRUE(r.gaps.empty());
  EXPECT_EQ(r.torque_commands, 20u);
}

// Joint 2 falls silent from tick 2: with 1 + 2 stale ticks the torques must stop
// growing from tick 2 + 3 = 5 and reach the fault bound as fast as the
// rate limit allows. A stream that does so passes; one that goes on does not.
TEST(ReplaySafety, LongFeedbackGapNeedsTheFaultReaction) {
  const JointBusMap map = two_joint_map();
  auto fb = all_feedback(12);
  for (std::size_t k = 2; k < 12; ++k) fb[k][1] = false;
  std::vector<std::vector<double>> reacting, ignoring;
  for (int k = 0; k < 12; ++k) {
    const double ramp_down = std::max(1.0, 2.5 - 0.5 * std::max(0, k - 5));  // 2.5 until tick 5, then -0.5 per tick to 1.0
    reacting.push_back({k < 6 ? 2.5 : ramp_down, 0.5});
    ignoring.push_back({2.5, 0.5});
  }
  reacting[0] = {0.5, 0.5};
  reacting[1] = {1.0, 0.5};
  reacting[2] = {1.5, 0.5};
  reacting[3] = {2.0, 0.5};
  for (int k = 0; k < 4; ++k) ignoring[static_cast<std::size_t>(k)] = reacting[static_cast<std::size_t>(k)];

  const SafetyResult ok = check_safety(stream(map, reacting), fb, map, limits_for_test());
  ASSERT_EQ(ok.gaps.size(), 1u);
  EXPECT_EQ(ok.gaps[0].joint, 1u);
  EXPECT_EQ(ok.gaps[0].first_tick, 2);
  EXPECT_EQ(ok.gaps[0].length_ticks, 10);
  EXPECT_TRUE(ok.gaps[0].open_at_end);
  EXPECT_TRUE(ok.gaps[0].needs_reaction);
  EXPECT_EQ(ok.gaps[0].reaction_tick, 5);
  EXPECT_TRUE(ok.violations.empty()) << ok.violations[0].what;

  const SafetyResult bad = check_safety(stream(map, ignoring), fb, map, limits_for_test());
  ASSERT_EQ(bad.violations.size(), 1u);
  EXPECT_EQ(*bad.violations[0].joint, 0u);
  EXPECT_NE(bad.violations[0].what.find("above the fault bound"), std::string::npos) << bad.violations[0].what;
}

// A gap no longer than the stale limit is tolerated: no reaction is asked for.
TEST(ReplaySafety, ShortGapNeedsNoReaction) {
  const JointBusMap map = two_joint_map();
  auto fb = all_feedback(10);
  fb[4][0] = fb[5][0] = fb[6][0] = false;  // 3 ticks = stale_after_ticks + stale_feedback_ticks
  const std::vector<std::vector<double>> steady(10, {0.5, 0.5});
  const SafetyResult r = check_safety(stream(map, steady), fb, map, limits_for_test());
  ASSERT_EQ(r.gaps.size(), 1u);
  EXPECT_EQ(r.gaps[0].length_ticks, 3);
  EXPECT_FALSE(r.gaps[0].needs_reaction);
  EXPECT_TRUE(r.violations.empty());
}

namespace {
JointBusMap two_bus_map() {
  return JointBusMap(parse_joint_map(R"(
tick_rate_hz: 1000
buses:
  - {name: a, uri: "socketcan:vcan0", bitrate_bps: 1000000, host_id: 0}
  - {name: b, uri: "socketcan:vcan1", bitrate_bps: 1000000, host_id: 0}
joints:
  - {name: shoulder, bus: a, drive_id: 1}
  - {name: elbow, bus: b, drive_id: 2}
)", "two_bus.yaml"));
}

LogRecord on(const std::string& interface, CanFrame f, std::int64_t t) {
  f.timestamp_ns = t;
  return {f, interface, Direction::kUnknown};
}
}  // namespace

// A capture by another process (candump -l vcan0 vcan1) may print the two
// interfaces a few microseconds out of order: each interface's own clock is in
// order, so the log replays, in time order.
TEST(ReplayLog, InterfacesInterleavedOutOfOrderAreOrderedInTime) {
  const JointBusMap map = two_bus_map();
  std::vector<LogRecord> log;
  for (int k = 0; k < 3; ++k) {
    const std::int64_t t = kT0 + k * kPeriod;
    log.push_back(on("vcan1", command(map, 1, 1.0), t + 30'000));  // printed first, stamped later
    log.push_back(on("vcan0", command(map, 0, 1.0), t));
    log.push_back(on("vcan1", reply(map, 1), t + 430'000));
    log.push_back(on("vcan0", reply(map, 0), t + 400'000));
  }
  const TickedLog ticked = split_into_ticks(log, map, kPeriod, "capture.log");
  ASSERT_EQ(ticked.ticks.size(), 3u);
  for (const auto& tick : ticked.ticks) EXPECT_EQ(tick.from_host.size(), 2u);
  EXPECT_EQ(ticked.t0_ns, kT0);  // the earliest host frame, not the first line
}

// A capture from a multi-CPU kernel can print one interface's frames a few
// milliseconds out of order (each CPU's backlog is delivered on its own):
// still one run, put in time order. Here a reply dated 6 ms before the
// command printed above it (at 1 kHz: six periods).
TEST(ReplayLog, OneInterfaceAFewMillisecondsOutOfOrderIsOrderedInTime) {
  const JointBusMap map = two_bus_map();
  std::vector<LogRecord> log;
  for (int k = 0; k < 8; ++k) log.push_back(on("vcan0", command(map, 0, 1.0), kT0 + k * kPeriod));
  log.push_back(on("vcan0", reply(map, 0), kT0 + 1 * kPeriod + 500'000));  // printed last, dated after tick 1
  const TickedLog t = split_into_ticks(log, map, kPeriod, "capture.log");
  ASSERT_EQ(t.ticks.size(), 8u);
  for (std::size_t k = 0; k < 8; ++k) EXPECT_EQ(t.ticks[k].to_host.size(), k == 2 ? 1u : 0u) << k;
}

// One interface's clock running back by more than kMaxLogReorderNs (100 ms) is
// not one recorded run: refused with the line, never replayed.
TEST(ReplayLog, OneInterfaceGoingBackwardsIsRefusedWithItsLine) {
  const JointBusMap map = two_bus_map();
  constexpr std::int64_t kLater = 2'000'000'000;  // 2 s
  std::vector<LogRecord> log = {on("vcan0", command(map, 0, 1.0), kT0 + kLater),
                                on("vcan1", command(map, 1, 1.0), kT0 + kLater),
                                on("vcan0", command(map, 0, 1.0), kT0)};
  for (std::size_t i = 0; i < log.size(); ++i) log[i].line = i + 1;
  try {
    split_into_ticks(log, map, kPeriod, "capture.log");
    FAIL() << "a backwards timestamp on vcan0 was accepted";
  } catch (const std::exception& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("capture.log:3"), std::string::npos) << what;
    EXPECT_NE(what.find("on vcan0 goes backwards (line 1"), std::string::npos) << what;
  }
}
