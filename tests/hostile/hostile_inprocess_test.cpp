// The hostile table, in-process part: LCM commands, UDP datagrams and drive
// replies, each row with the acceptance, event or counter it must give.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <span>
#include <stdexcept>
#include <stiffrt_lcm/command.hpp>
#include <stiffrt_lcm/event.hpp>
#include <string>
#include <vector>

#include "loopback_udp_socket.hpp"
#include "one_joint_map.hpp"
#include "stiffrt/drivers/buses/cannelloni.hpp"
#include "stiffrt/drivers/joint_map/joint_bus_map.hpp"
#include "stiffrt/drivers/protocols/mit/mit_protocol.hpp"
#include "stiffrt/drivers/buses/udp_bus.hpp"
#include "stiffrt/firmware_rt/safety/command_validation.hpp"
#include "stiffrt/firmware_rt/telemetry/events.hpp"
#include "stiffrt/firmware_rt/telemetry/telemetry_publisher.hpp"

namespace stiffrt::firmware_rt {
namespace {

constexpr double kBig = 1e308;
constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- commands: validate_command is what the command thread applies to each
struct CommandRow {
  std::string name;
  std::int8_t kind;
  std::vector<double> payload;  // m x m stiffness (row major) or m direction entries
  bool accepted;
  std::string words;  // in the rejection (empty when accepted)
};

stiffrt_lcm::command make(const CommandRow& row, int m) {
  stiffrt_lcm::command c;
  c.seq = 7;
  c.kind = row.kind;
  c.m = m;
  c.stiffness.assign(static_cast<std::size_t>(m), std::vector<double>(static_cast<std::size_t>(m), 0.0));
  c.direction.assign(static_cast<std::size_t>(m), 0.0);
  if (row.kind == stiffrt_lcm::command::KIND_SET_STIFFNESS) {
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < m; ++j) c.stiffness[i][j] = row.payload[static_cast<std::size_t>(i * m + j)];
    }
  } else {
    for (int i = 0; i < m; ++i) c.direction[i] = row.payload[static_cast<std::size_t>(i)];
  }
  c.mode = 0;
  return c;
}

std::vector<CommandRow> command_table() {
  const auto S = stiffrt_lcm::command::KIND_SET_STIFFNESS;
  const auto D = stiffrt_lcm::command::KIND_SET_DISTURBANCE_DIRECTION;
  return {
      {"DirectionOverflowingNorm", D, {kBig, kBig}, true, ""},
      {"DirectionTinyButNormal", D, {1e-300, 0.0}, true, ""},
      {"DirectionSubnormal", D, {4e-320, 0.0}, false, "subnormal"},
      {"DirectionZero", D, {0.0, 0.0}, false, "zero"},
      {"DirectionInfinite", D, {kInf, 1.0}, false, "not finite"},
      {"DirectionNaN", D, {std::nan(""), 1.0}, false, "not finite"},
      {"StiffnessSoftButAllowed", S, {100, 0, 0, 100}, true, ""},
      {"StiffnessBelowTheLowerBound", S, {5, 0, 0, 5}, false, "too soft"},
      {"StiffnessDenormal", S, {1e-300, 0, 0, 1e-300}, false, "too soft"},
      {"StiffnessNearSingular", S, {1000, 999.999, 999.999, 1000}, false, "too soft"},
      {"StiffnessAboveTheBound", S, {1e5, 0, 0, 1e5}, false, "exceeds the bound"},
      {"StiffnessAsymmetric", S, {1000, 10, 0, 1000}, false, "not symmetric"},
      {"StiffnessInfinite", S, {kInf, 0, 0, 1000}, false, "not finite"},
  };
}

class HostileCommand : public ::testing::TestWithParam<CommandRow> {};

TEST_P(HostileCommand, IsAcceptedOnlyAsAFiniteUnitDirectionOrABoundedKc) {
  const CommandRow& row = GetParam();
  CommandLimits limits;
  limits.task_dim = 2;
  const CommandCheck check = validate_command(make(row, 2), limits);
  EXPECT_EQ(check.accepted, row.accepted) << check.rejection;
  if (!row.accepted) {
    EXPECT_NE(check.rejection.find(row.words), std::string::npos) << check.rejection;
  }
  if (check.accepted && row.kind == stiffrt_lcm::command::KIND_SET_DISTURBANCE_DIRECTION) {
    // What reaches the loop: finite, unit, the direction given (equal entries -> 1/√2 each).
    const TaskVector d = check.command.direction_vector();
    ASSERT_TRUE(d.allFinite());
    EXPECT_NEAR(d.norm(), 1.0, 1e-12);
    const double scale = std::max(std::abs(row.payload[0]), std::abs(row.payload[1]));
    EXPECT_NEAR(d(0), row.payload[0] / scale / std::hypot(row.payload[0] / scale, row.payload[1] / scale), 1e-12);
  }
}

INSTANTIATE_TEST_SUITE_P(Table, HostileCommand, ::testing::ValuesIn(command_table()),
                         [](const ::testing::TestParamInfo<CommandRow>& i) { return i.param.name; });

// Events the command thread raises carry the loop's mode, not "boot": the
// publisher stamps them with the mode of the loop's last event. Checked on
// the wire, through an in-process LCM (memq://).
void collect_event(const lcm::ReceiveBuffer*, const std::string&, const stiffrt_lcm::event* m,
                   std::vector<stiffrt_lcm::event>* out) {
  out->push_back(*m);
}

TEST(HostileCommand, CommandThreadEventsReportTheLoopsMode) {
  lcm::LCM lcm("memq://");
  ASSERT_TRUE(lcm.good());
  const ChannelNames ch = ChannelNames::with_prefix("HOSTILE_");
  std::vector<stiffrt_lcm::event> got;
  lcm.subscribeFunction(ch.event, &collect_event, &got);
  auto rings = std::make_unique<TelemetryRings>();
  TelemetryPublisher publisher(&lcm, *rings, ch);
  EventSample loop_event;
  loop_event.tick = 500;
  loop_event.from_mode = Mode::kHold;
  loop_event.mode = Mode::kActive;
  ASSERT_TRUE(rings->events.try_push(loop_event));
  EventSample rejected;
  rejected.kind = EventKind::kRejectedCommand;  // from_mode/mode left at boot, as the command thread leaves them
  ASSERT_TRUE(rings->command_events.try_push(rejected));
  publisher.drain_once();
  while (lcm.handleTimeout(0) > 0) {
  }
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[1].kind, stiffrt_lcm::event::KIND_REJECTED_COMMAND);
  EXPECT_EQ(got[1].from_mode, stiffrt_lcm::event::MODE_ACTIVE);
  EXPECT_EQ(got[1].mode, stiffrt_lcm::event::MODE_ACTIVE);
}

// ---- datagrams: only the configured peer's reach the loop
using Socket = stiffrt::test_support::LoopbackUdpSocket;

std::vector<std::uint8_t> mit_reply_packet() {
  drivers::MitReply r;
  r.drive_id = 1;
  r.position_rad = 1.0;
  r.torque_Nm = 17.9;  // saturating, plausible
  drivers::CanFrame f;
  drivers::MitCodec::encode_reply(r, drivers::MitRanges{}, 0, 6, f);
  std::vector<std::uint8_t> out(128);
  out.resize(drivers::cannelloni_encode(std::span<const drivers::CanFrame>(&f, 1), 0, out));
  return out;
}

// Receives until `want` frames or the socket is drained twice in a row
// (loopback datagrams are delivered before sendto returns).
std::size_t drain(drivers::UdpBus& bus) {
  std::array<drivers::CanFrame, 64> frames{};
  std::size_t n = 0;
  for (int empty = 0; empty < 2;) {
    const std::size_t got = bus.receive(frames);
    n += got;
    empty = got == 0 ? empty + 1 : 0;
  }
  return n;
}

TEST(HostileDatagram, ForgedRepliesFromAThirdProcessAreCountedNotDecoded) {
  Socket peer, intruder;
  drivers::UdpBusOptions o;
  o.remote_port = peer.port();
  drivers::UdpBus bus(o);
  const auto packet = mit_reply_packet();
  // The 600 forged replies, in batches the socket buffer holds.
  for (int batch = 0; batch < 6; ++batch) {
    for (int i = 0; i < 100; ++i) intruder.send_to(bus.local_port(), packet);
    EXPECT_EQ(drain(bus), 0u);
  }
  ASSERT_EQ(bus.stats().rx_overflow, 0u);
  EXPECT_EQ(bus.stats().rx_foreign, 600u);
  EXPECT_EQ(bus.stats().frames_in, 0u);
  peer.send_to(bus.local_port(), packet);  // the configured peer still gets through
  EXPECT_EQ(drain(bus), 1u);
  EXPECT_EQ(bus.stats().frames_in, 1u);
  EXPECT_EQ(bus.stats().rx_foreign, 600u);
}

// Issue 21, bug 10: a flood from a foreign port used to fill the socket's
// receive buffer between two drains, and the peer's replies found no room
// (feedback stale, a fault). The kernel now drops foreign datagrams before
// they are queued: after 3000 datagrams of 60 kB (far more than any receive
// buffer holds) the peer's one reply is still there, and every foreign one
// is counted.
TEST(HostileDatagram, AFloodFromAForeignPortCannotCrowdOutThePeer) {
  Socket peer, intruder;
  drivers::UdpBusOptions o;
  o.remote_port = peer.port();
  drivers::UdpBus bus(o);
  const std::vector<std::uint8_t> big(60'000, 0x5a);
  constexpr int kFlood = 3000;
  for (int i = 0; i < kFlood; ++i) intruder.send_to(bus.local_port(), big);
  peer.send_to(bus.local_port(), mit_reply_packet());
  EXPECT_EQ(drain(bus), 1u);
  EXPECT_EQ(bus.stats().frames_in, 1u);
  EXPECT_EQ(bus.stats().rx_foreign, static_cast<std::uint64_t>(kFlood));
}

// The same from the peer's own address (the real peer gone mad, or a
// spoofer): one receive() reads at most kMaxDatagramsPerReceive datagrams,
// so the tick is not held in the drain; the rest waits for the next one.
TEST(HostileDatagram, OneReceiveReadsABoundedNumberOfDatagrams) {
  Socket peer;
  drivers::UdpBusOptions o;
  o.remote_port = peer.port();
  drivers::UdpBus bus(o);
  const auto packet = mit_reply_packet();
  constexpr std::size_t kSent = 3 * drivers::kMaxDatagramsPerReceive;
  for (std::size_t i = 0; i < kSent; ++i) peer.send_to(bus.local_port(), packet);
  std::array<drivers::CanFrame, 1024> frames{};
  EXPECT_EQ(bus.receive(frames), drivers::kMaxDatagramsPerReceive);
  EXPECT_EQ(drain(bus), kSent - drivers::kMaxDatagramsPerReceive);  // nothing lost, only later
}

TEST(HostileDatagram, TheRightAddressFromTheWrongPortIsForeign) {
  Socket peer, same_host_other_port;
  drivers::UdpBusOptions o;
  o.remote_port = peer.port();
  drivers::UdpBus bus(o);
  same_host_other_port.send_to(bus.local_port(), mit_reply_packet());
  EXPECT_EQ(drain(bus), 0u);
  EXPECT_EQ(bus.stats().rx_foreign, 1u);
}

TEST(HostileDatagram, GarbageFromThePeerIsMalformedNotForeign) {
  Socket peer;
  drivers::UdpBusOptions o;
  o.remote_port = peer.port();
  drivers::UdpBus bus(o);
  const std::array<std::uint8_t, 5> junk{0xde, 0xad, 0xbe, 0xef, 0x00};
  peer.send_to(bus.local_port(), junk);
  EXPECT_EQ(drain(bus), 0u);
  EXPECT_EQ(bus.stats().rx_malformed, 1u);
  EXPECT_EQ(bus.stats().rx_foreign, 0u);
}

// ---- drive replies: error codes and temperatures in 8-byte MIT replies
struct ReplyRow {
  std::string name;
  std::uint8_t error_code;
  double temperature_C;
  bool fault_on_drive_error;
  std::uint64_t drive_faults;      // expected counters after one reply
  std::uint64_t over_temperature;
  bool status_fault;               // JointBusMap::drive_status_fault
};

std::vector<ReplyRow> reply_table() {
  return {
      {"Healthy", 0, 40.0, true, 0, 0, false},
      {"ErrorCode3", 3, 40.0, true, 1, 0, true},
      {"ErrorCode3NotConfiguredToFault", 3, 40.0, false, 1, 0, false},
      {"At200DegreesC", 0, 200.0, true, 0, 1, true},
      {"ErrorCode3At200DegreesC", 3, 200.0, false, 1, 1, true},  // the reply
  };
}

class HostileReply : public ::testing::TestWithParam<ReplyRow> {};

TEST_P(HostileReply, IsDecodedCountedAndFaultsWhenConfigured) {
  const ReplyRow& row = GetParam();
  drivers::JointConfig j = test_support::one_mit_joint();
  j.reply_len = 8;
  j.max_temperature_C = 90.0;
  j.fault_on_drive_error = row.fault_on_drive_error;
  drivers::JointBusMap map(test_support::one_joint_map_config("hostile_reply", j));
  drivers::MitReply r;
  r.drive_id = 1;
  r.has_status = true;
  r.error_code = row.error_code;
  r.temperature_C = row.temperature_C;
  drivers::CanFrame f;
  drivers::MitCodec::encode_reply(r, j.ranges, 0, 8, f);
  map.decode(f, 1);
  EXPECT_EQ(map.counters(0).replies, 1u);
  EXPECT_EQ(map.feedback(0).error_code, row.error_code);
  EXPECT_NEAR(map.feedback(0).temperature_C, row.temperature_C, 1.0);
  EXPECT_EQ(map.counters(0).drive_faults, row.drive_faults);
  EXPECT_EQ(map.counters(0).over_temperature, row.over_temperature);
  EXPECT_EQ(map.drive_status_fault(0), row.status_fault);
}

INSTANTIATE_TEST_SUITE_P(Table, HostileReply, ::testing::ValuesIn(reply_table()),
                         [](const ::testing::TestParamInfo<ReplyRow>& i) { return i.param.name; });

}  // namespace
}  // namespace stiffrt::firmware_rt
