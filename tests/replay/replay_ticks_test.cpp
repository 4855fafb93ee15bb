// The replay's ticks are the loop's iterations. These tests take the golden
// 4-link session (recorded in lockstep: every iteration on time) and re-stamp
// it as a real loop or an outside capture would have stamped it, so that the
// commands are known to be the ones the runtime makes for that feedback:
//  - the loop slept through deadlines (an overrun): the runtime runs one
//    iteration per wake-up, tick counter +1, dt one period, so the same
//    commands follow; the replay must stay bit-exact and count the slept
//    deadlines as missed, and a slept burst beyond safety.missed_deadline_burst
//    must fault the replayed loop as it faults the runtime;
//  - a late iteration followed by an on-time one (less than a period apart)
//    are two ticks, and one preempted in the middle of its sends is one;
//  - a capture by another process (replies dated by the kernel, commands a
//    compute time after the wake-up) replays bit-exact while every reply
//    arrived before the wake-up that read it; one reply that arrived between
//    a wake-up and that tick's first command is fed a tick early, and the
//    difference stays within one tick's torque change of the recording.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "stiffrt/drivers/logs/candump_log.hpp"
#include "stiffrt/replay/replay.hpp"
#include "stiffrt/firmware_rt/tick/runtime.hpp"

using namespace stiffrt;
using namespace stiffrt::firmware_rt;

namespace {

const std::string kGolden = STIFFRT_SHARED_TEST_DATA "/golden";
constexpr const char* kSession = "paper_4link_push";

struct Session {
  RuntimeConfig config;
  std::optional<drivers::JointBusMap> map;
  std::vector<drivers::LogRecord> records;
  std::int64_t period_ns = 0;
  std::int64_t t0_ns = 0;
};

Session load() {
  Session s;
  s.config = load_runtime_config(kGolden + "/" + kSession + ".yaml");
  s.map.emplace(load_joint_map_config(s.config));
  s.records = drivers::read_candump_file(kGolden + "/" + kSession + ".candump");
  s.period_ns = s.config.loop.period_ns();
  s.t0_ns = s.records.front().frame.timestamp_ns;
  for (const auto& r : s.records) s.t0_ns = std::min(s.t0_ns, r.frame.timestamp_ns);
  return s;
}

// The lockstep iteration a record belongs to (its stamp is t0 + k·P exactly).
std::int64_t iteration_of(const Session& s, const drivers::LogRecord& r) {
  return (r.frame.timestamp_ns - s.t0_ns + s.period_ns / 2) / s.period_ns;
}

bool to_host(const drivers::LogRecord& r) { return r.direction == drivers::Direction::kRx; }

ReplayOptions stop_as_recorded() {
  ReplayOptions o;
  o.stop_tick = 1500;  // the golden session's --seconds 1.5 at 1 kHz
  return o;
}

std::string first_divergence(const CompareResult& c) {
  return c.first ? "tick " + std::to_string(c.first->tick) + " " + c.first->field + ": " + c.first->recorded + " vs " +
                       c.first->produced
                 : "";
}

}  // namespace

// Iteration 300 woke 3 periods after 299 (2 deadlines slept through),
// iteration 800 woke 7 periods after 799 (6 slept through).
TEST(ReplayTicks, OwnRecordWithSleptDeadlinesReplaysBitExactAndCountsThem) {
  Session s = load();
  for (auto& r : s.records) {
    const std::int64_t k = iteration_of(s, r);
    const std::int64_t late = (k >= 300 ? 2 : 0) + (k >= 800 ? 6 : 0);
    r.frame.timestamp_ns += late * s.period_ns;
  }
  const TickedLog log = split_into_ticks(s.records, *s.map, s.period_ns, "slept.log");
  const Session plain = load();
  const TickedLog golden = split_into_ticks(plain.records, *plain.map, plain.period_ns, "golden.log");
  ASSERT_EQ(log.ticks.size(), golden.ticks.size());  // one tick per iteration, not per period
  EXPECT_EQ(log.ticks[300].skipped_periods, 2u);
  EXPECT_EQ(log.ticks[800].skipped_periods, 6u);
  EXPECT_EQ(log.deadlines_missed, 8u);
  EXPECT_EQ(log.silent_ticks, 0u);
  for (std::size_t k = 0; k < log.ticks.size(); ++k) {
    ASSERT_EQ(log.ticks[k].from_host.size(), golden.ticks[k].from_host.size()) << k;
    ASSERT_EQ(log.ticks[k].to_host.size(), golden.ticks[k].to_host.size()) << k;
  }
  const ReplayRun r = replay_through_runtime(s.config, log, stop_as_recorded());
  const CompareResult c = compare_host_frames(recorded_host_frames(log), r.produced, *s.map, 0.0);
  EXPECT_TRUE(c.bit_exact) << first_divergence(c);
  EXPECT_EQ(r.summary.deadline_misses, 8u);  // the replayed schedule saw them too
  EXPECT_TRUE(r.summary.faults.empty());     // 6 in a row < safety.missed_deadline_burst (10)
}

// 10 deadlines slept through in one go reach safety.missed_deadline_burst
// (default 10): the runtime faults on them, and so does the replayed loop,
// at the tick after the long sleep (the watchdog reads the count a tick later).
TEST(ReplayTicks, SleptBurstBeyondTheBudgetFaultsTheReplayedLoop) {
  Session s = load();
  for (auto& r : s.records) {
    if (iteration_of(s, r) >= 900) r.frame.timestamp_ns += 10 * s.period_ns;
  }
  const TickedLog log = split_into_ticks(s.records, *s.map, s.period_ns, "burst.log");
  EXPECT_EQ(log.ticks[900].skipped_periods, 10u);
  const ReplayRun r = replay_through_runtime(s.config, log, stop_as_recorded());
  ASSERT_FALSE(r.summary.faults.empty());
  EXPECT_EQ(r.summary.faults[0].tick, 901);
  EXPECT_NE(r.summary.faults[0].reason.find("missed deadline burst: 10 consecutive"), std::string::npos)
      << r.summary.faults[0].reason;
  // Before it, the replay is still the recording.
  const CompareResult c = compare_host_frames(recorded_host_frames(log), r.produced, *s.map, 0.0);
  ASSERT_TRUE(c.first.has_value());
  EXPECT_GE(c.first->tick, 901);
}

// Iteration 500 woke 0.9 periods late, 501 on time: 0.1 periods apart, still
// two iterations (each joint's command repeats), no deadline missed.
TEST(ReplayTicks, LateIterationThenOnTimeOneAreTwoTicks) {
  Session s = load();
  for (auto& r : s.records) {
    if (iteration_of(s, r) == 500) r.frame.timestamp_ns += s.period_ns * 9 / 10;
  }
  const TickedLog log = split_into_ticks(s.records, *s.map, s.period_ns, "late.log");
  const Session plain = load();
  ASSERT_EQ(log.ticks.size(), split_into_ticks(plain.records, *plain.map, plain.period_ns, "g").ticks.size());
  EXPECT_EQ(log.deadlines_missed, 0u);
  EXPECT_EQ(log.ticks[501].start_ns - log.ticks[500].start_ns, s.period_ns / 10);
  const ReplayRun r = replay_through_runtime(s.config, log, stop_as_recorded());
  const CompareResult c = compare_host_frames(recorded_host_frames(log), r.produced, *s.map, 0.0);
  EXPECT_TRUE(c.bit_exact) << first_divergence(c);
}

// Iteration 600 was preempted in the middle of its sends: its commands to
// joints 3 and 4 are dated 1.5 periods after the first ones, and the next
// iteration, late with it, served deadline 603 (601 and 602 slept through). Still one
// iteration: the next one starts where a joint's command repeats.
TEST(ReplayTicks, SendsPreemptedMidBurstStayOneIteration) {
  Session s = load();
  for (auto& r : s.records) {
    const std::int64_t k = iteration_of(s, r);
    drivers::CanFrame on_bus = r.frame;
    on_bus.bus = static_cast<std::uint8_t>(*bus_of_interface(s.map->config(), r.interface));
    const HostFrameView v = describe_host_frame(on_bus, *s.map);
    if (k == 600 && !to_host(r) && v.joint && *v.joint >= 2) r.frame.timestamp_ns += s.period_ns * 3 / 2;
    if (k > 600) r.frame.timestamp_ns += 2 * s.period_ns;
  }
  std::stable_sort(s.records.begin(), s.records.end(), [](const drivers::LogRecord& a, const drivers::LogRecord& b) {
    return a.frame.timestamp_ns < b.frame.timestamp_ns;
  });
  const TickedLog log = split_into_ticks(s.records, *s.map, s.period_ns, "preempted.log");
  const Session plain = load();
  const TickedLog golden = split_into_ticks(plain.records, *plain.map, plain.period_ns, "golden.log");
  ASSERT_EQ(log.ticks.size(), golden.ticks.size());
  EXPECT_EQ(log.ticks[600].from_host.size(), golden.ticks[600].from_host.size());
  EXPECT_EQ(log.ticks[601].skipped_periods, 2u);
  EXPECT_EQ(log.deadlines_missed, 2u);
  const ReplayRun r = replay_through_runtime(s.config, log, stop_as_recorded());
  const CompareResult c = compare_host_frames(recorded_host_frames(log), r.produced, *s.map, 0.0);
  EXPECT_TRUE(c.bit_exact) << first_divergence(c);
}

// An outside capture: the loop wakes at t_k, drains its socket, sends its
// commands 150 µs later (they are dated then); every reply it read at t_k
// arrived 300 µs before (dated then by the kernel). Bit-exact: the replay
// feeds each reply to the first tick whose first command follows it.
// Then one reply of joint 2 read at tick K arrived 50 µs after the wake-up of
// K − 1, after that tick's drain but before its commands: the replay feeds it
// to K − 1, one tick early. The commands then differ from tick K − 1 on, by
// no more than one tick's torque change of the recording (the loop's commands
// move that much per tick of feedback) plus one code step.
TEST(ReplayTicks, ReplyLandingInTheNeighbouringTickStaysWithinOneTicksChange) {
  constexpr std::int64_t kCompute = 150'000, kReplyBefore = 300'000, kK = 1000;
  Session s = load();
  std::size_t moved = 0;
  std::vector<bool> is_reply(s.records.size());
  for (std::size_t i = 0; i < s.records.size(); ++i) {
    auto& r = s.records[i];
    is_reply[i] = to_host(r);
    r.direction = drivers::Direction::kUnknown;  // a plain candump -l: the protocol tells the direction
    r.frame.timestamp_ns += is_reply[i] ? -kReplyBefore : kCompute;
  }
  const auto capture = s.records;
  const TickedLog exact = split_into_ticks(capture, *s.map, s.period_ns, "capture.log");
  const ReplayRun r0 = replay_through_runtime(s.config, exact, stop_as_recorded());
  const CompareResult c0 = compare_host_frames(recorded_host_frames(exact), r0.produced, *s.map, 0.0);
  EXPECT_TRUE(c0.bit_exact) << first_divergence(c0);

  for (std::size_t i = 0; i < s.records.size(); ++i) {
    auto& r = s.records[i];
    drivers::CanFrame on_bus = r.frame;
    on_bus.bus = static_cast<std::uint8_t>(*bus_of_interface(s.map->config(), r.interface));
    std::size_t joint = 0;
    if (!is_reply[i] || !feedback_joint(on_bus, *s.map, joint) || joint != 1) continue;  // joint 2's replies
    const std::int64_t read_at = (r.frame.timestamp_ns + kReplyBefore - s.t0_ns + s.period_ns / 2) / s.period_ns;
    if (read_at != kK) continue;
    r.frame.timestamp_ns = s.t0_ns + (kK - 1) * s.period_ns + 50'000;
    ++moved;
  }
  ASSERT_EQ(moved, 1u);
  std::stable_sort(s.records.begin(), s.records.end(), [](const drivers::LogRecord& a, const drivers::LogRecord& b) {
    return a.frame.timestamp_ns < b.frame.timestamp_ns;  // candump prints in time order
  });
  const TickedLog off = split_into_ticks(s.records, *s.map, s.period_ns, "capture.log");
  ASSERT_EQ(off.ticks[kK - 1].to_host.size(), exact.ticks[kK - 1].to_host.size() + 1);
  ASSERT_EQ(off.ticks[kK].to_host.size(), exact.ticks[kK].to_host.size() - 1);
  const ReplayRun r1 = replay_through_runtime(s.config, off, stop_as_recorded());
  const CompareResult bit = compare_host_frames(recorded_host_frames(off), r1.produced, *s.map, 0.0);
  ASSERT_FALSE(bit.bit_exact);
  ASSERT_TRUE(bit.first.has_value());
  EXPECT_EQ(bit.first->tick, kK - 1);
  EXPECT_EQ(bit.first->field, "torque_Nm");
  EXPECT_TRUE(r1.summary.faults.empty());

  // One tick's change per joint, from the recorded commands decoded here.
  const HostFramesPerTick recorded = recorded_host_frames(off);
  const std::size_t n = s.map->joint_count();
  std::vector<double> step(n, 0.0), code(n, 0.0), last(n, NAN);
  for (const auto& tick : recorded) {
    for (const auto& f : tick) {
      const HostFrameView v = describe_host_frame(f, *s.map);
      if (!v.joint || !v.torque_Nm) continue;
      const std::size_t j = *v.joint;
      if (!std::isnan(last[j])) step[j] = std::max(step[j], std::abs(*v.torque_Nm - last[j]));
      last[j] = *v.torque_Nm;
      code[j] = v.torque_resolution_Nm;
    }
  }
  EXPECT_EQ(largest_torque_step_Nm(recorded, *s.map), step);
  std::vector<double> tolerance(n);
  for (std::size_t j = 0; j < n; ++j) tolerance[j] = step[j] + code[j];
  const CompareResult within = compare_host_frames(recorded, r1.produced, *s.map, tolerance);
  EXPECT_TRUE(within.within_tolerance) << first_divergence(within);
  for (std::size_t j = 0; j < n; ++j) {
    std::printf("joint %zu: max difference %.4g N·m (%zu ticks differ), one tick's change %.4g N·m\n", j + 1,
                within.per_joint[j].max_abs_Nm, within.per_joint[j].differing_ticks, step[j]);
    EXPECT_LE(within.per_joint[j].max_abs_Nm, tolerance[j]) << "joint " << j + 1;
  }
}
