#include <gtest/gtest.h>

#include <chrono>

#include <cmath>
#include <lcm/lcm-cpp.hpp>
#include <limits>
#include <memory>
#include <stiffrt_lcm/command.hpp>
#include <stiffrt_lcm/event.hpp>
#include <string>

#include "stiffrt/firmware_rt/telemetry/command_receiver.hpp"
#include "stiffrt/firmware_rt/telemetry/telemetry_publisher.hpp"

namespace stiffrt::firmware_rt {
namespace {

using Cmd = stiffrt_lcm::command;

Cmd stiffness_command(std::int64_t seq, std::vector<std::vector<double>> k) {
  Cmd c;
  c.seq = seq;
  c.kind = Cmd::KIND_SET_STIFFNESS;
  c.m = static_cast<std::int32_t>(k.size());
  c.stiffness = std::move(k);
  c.direction.assign(static_cast<std::size_t>(c.m), 0.0);
  c.mode = 0;
  return c;
}

Cmd direction_command(std::int64_t seq, std::vector<double> d) {
  Cmd c;
  c.seq = seq;
  c.kind = Cmd::KIND_SET_DISTURBANCE_DIRECTION;
  c.m = static_cast<std::int32_t>(d.size());
  c.stiffness.assign(d.size(), std::vector<double>(d.size(), 0.0));
  c.direction = std::move(d);
  c.mode = 0;
  return c;
}

Cmd simple_command(std::int64_t seq, std::int8_t kind, std::int8_t mode = 0) {
  Cmd c;
  c.seq = seq;
  c.kind = kind;
  c.m = 0;
  c.mode = mode;
  return c;
}

struct Fixture : ::testing::Test {
  lcm::LCM lcm{"memq://"};
  std::unique_ptr<CommandRing> accepted = std::make_unique<CommandRing>();
  std::unique_ptr<EventRing> events = std::make_unique<EventRing>();
  CommandLimits limits{3, StiffnessBounds{1000.0, 100.0}};
  CommandReceiver receiver{lcm, "X_COMMAND", limits, *accepted, *events};

  // Publishes one command, lets the receiver handle it, returns the event text.
  std::string send(const Cmd& c, EventKind expected_kind) {
    lcm.publish("X_COMMAND", &c);
    receiver.poll(0);
    EventSample e;
    if (!events->try_pop(e)) return "<no event>";
    EXPECT_EQ(e.kind, expected_kind) << e.reason.view();
    return std::string(e.reason.view());
  }
};

// Valid commands arrive on the RT ring in order, checked and normalised.
TEST_F(Fixture, ValidCommandsReachTheRtRing) {
  send(stiffness_command(1, {{500, 10, 0}, {10, 400, 0}, {0, 0, 300}}), EventKind::kAcceptedCommand);
  send(direction_command(2, {3.0, 0.0, 4.0}), EventKind::kAcceptedCommand);
  send(simple_command(3, Cmd::KIND_REQUEST_MODE, stiffrt_lcm::event::MODE_ACTIVE), EventKind::kAcceptedCommand);
  send(simple_command(4, Cmd::KIND_RESET), EventKind::kAcceptedCommand);

  ValidatedCommand v;
  ASSERT_TRUE(accepted->try_pop(v));
  EXPECT_EQ(v.seq, 1);
  EXPECT_EQ(v.kind, CommandKind::kSetStiffness);
  const auto k = v.stiffness_matrix();
  EXPECT_EQ(k(0, 1), 10.0);
  EXPECT_EQ(k(2, 2), 300.0);
  ASSERT_TRUE(accepted->try_pop(v));
  EXPECT_EQ(v.kind, CommandKind::kSetDisturbanceDirection);
  EXPECT_DOUBLE_EQ(v.direction[0], 0.6);  // (3,0,4)/5
  EXPECT_DOUBLE_EQ(v.direction[2], 0.8);
  ASSERT_TRUE(accepted->try_pop(v));
  EXPECT_EQ(v.kind, CommandKind::kRequestMode);
  EXPECT_EQ(v.mode, Mode::kActive);
  ASSERT_TRUE(accepted->try_pop(v));
  EXPECT_EQ(v.kind, CommandKind::kReset);
  EXPECT_FALSE(accepted->try_pop(v));
  EXPECT_EQ(receiver.accepted_count(), 4u);
}

struct BadCommand {
  const char* name;
  Cmd command;
  const char* reason;
};

// Every bad command is rejected with its reason, and nothing reaches the RT ring.
TEST_F(Fixture, EveryBadCommandGivesItsRejectionReason) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const BadCommand cases[] = {
      {"asymmetric", stiffness_command(10, {{500, 10, 0}, {20, 400, 0}, {0, 0, 300}}),
       "command seq 10 (set_stiffness) rejected: Kc not symmetric: entry (1,2) = 10 but (2,1) = 20"},
      {"indefinite", stiffness_command(11, {{100, 0, 0}, {0, -5, 0}, {0, 0, 100}}),
       "Kc not positive definite: smallest eigenvalue is -5"},
      {"above bound", stiffness_command(12, {{1500, 0, 0}, {0, 100, 0}, {0, 0, 100}}),
       "Kc diagonal entry (1,1) = 1500 N/m exceeds the bound 1000"},
      {"nan entry", stiffness_command(13, {{100, 0, 0}, {0, nan, 0}, {0, 0, 100}}), "Kc entry (2,2) is not finite"},
      {"wrong dimension", stiffness_command(14, {{100, 0}, {0, 100}}),
       "stiffness is 2x2, expected 3x3 (the configured task dimension)"},
      {"zero direction", direction_command(15, {0.0, 0.0, 0.0}), "direction is zero"},
      {"inf direction", direction_command(16, {1.0, inf, 0.0}), "direction entry 2 is not finite"},
      {"short direction", direction_command(17, {1.0, 0.0}), "direction has 2 entries, expected 3"},
      {"request fault", simple_command(18, Cmd::KIND_REQUEST_MODE, stiffrt_lcm::event::MODE_FAULT),
       "mode 4 (fault) cannot be requested; expected hold (2), active (3) or shutdown (5)"},
      {"request boot", simple_command(19, Cmd::KIND_REQUEST_MODE, stiffrt_lcm::event::MODE_BOOT),
       "mode 0 (boot) cannot be requested"},
      {"request unknown mode", simple_command(20, Cmd::KIND_REQUEST_MODE, 42), "mode 42 cannot be requested"},
      {"unknown kind", simple_command(21, 9), "command seq 21 (kind 9) rejected: unknown command kind"},
  };
  for (const auto& c : cases) {
    const std::string text = send(c.command, EventKind::kRejectedCommand);
    EXPECT_NE(text.find(c.reason), std::string::npos) << c.name << ": got " << text;
  }
  ValidatedCommand v;
  EXPECT_FALSE(accepted->try_pop(v));
  EXPECT_EQ(receiver.rejected_count(), std::size(cases));
}

// Bytes that are not a command (another type, garbage) are rejected, not lost.
TEST_F(Fixture, UndecodableBytesAreRejected) {
  const unsigned char garbage[5] = {1, 2, 3, 4, 5};
  lcm.publish("X_COMMAND", garbage, sizeof(garbage));
  receiver.poll(0);
  EventSample e;
  ASSERT_TRUE(events->try_pop(e));
  EXPECT_EQ(e.kind, EventKind::kRejectedCommand);
  EXPECT_NE(e.reason.view().find("could not decode 5 bytes as stiffrt_lcm.command"), std::string_view::npos);
}

// A full RT command ring rejects the overflow with its own reason.
TEST_F(Fixture, FullCommandRingRejects) {
  for (std::size_t i = 0; i < kCommandRingCapacity; ++i) {
    send(simple_command(static_cast<std::int64_t>(i), Cmd::KIND_RESET), EventKind::kAcceptedCommand);
  }
  const auto text = send(simple_command(999, Cmd::KIND_RESET), EventKind::kRejectedCommand);
  EXPECT_NE(text.find("command ring is full"), std::string::npos) << text;
}

// The receiver thread delivers commands published from another thread.
TEST_F(Fixture, ThreadDeliversCommands) {
  receiver.start();
  const Cmd reset = simple_command(1, Cmd::KIND_RESET);
  lcm.publish("X_COMMAND", &reset);
  ValidatedCommand v;
  // Wait for the command without a timing assertion, but not forever: a
  // receiver that never delivers fails here instead of hanging the suite.
  // The bound is generous (10 s on a loaded machine; delivery takes micro-
  // to milliseconds) and only decides between "delivered" and "lost".
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  bool delivered = false;
  while (!(delivered = accepted->try_pop(v)) && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::yield();
  }
  receiver.stop();
  ASSERT_TRUE(delivered) << "the receiver thread delivered no command within 10 s";
  EXPECT_EQ(v.kind, CommandKind::kReset);
}

void collect_event(const lcm::ReceiveBuffer*, const std::string&, const stiffrt_lcm::event* e,
                   std::vector<stiffrt_lcm::event>* out) {
  out->push_back(*e);
}

// End to end over LCM: a bad command comes back on the EVENT channel as a
// rejected_command event carrying the reason.
TEST(CommandOverLcm, RejectionIsPublishedAsEvent) {
  lcm::LCM lcm("memq://");
  const auto channels = ChannelNames::with_prefix("E2E_");
  auto rings = std::make_unique<TelemetryRings>();
  auto accepted = std::make_unique<CommandRing>();
  TelemetryPublisher publisher(&lcm, *rings, channels);
  CommandReceiver receiver(lcm, channels.command, CommandLimits{2, {}}, *accepted, rings->command_events);
  std::vector<stiffrt_lcm::event> events;
  lcm.subscribeFunction(channels.event, &collect_event, &events);

  const Cmd bad = direction_command(5, {0.0, 0.0});
  lcm.publish(channels.command, &bad);
  receiver.poll(0);
  publisher.drain_once();
  // memq delivers synchronously; the bound only turns a runaway into a failure.
  for (int i = 0; i < 1000 && lcm.handleTimeout(0) > 0; ++i) {
  }
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].seq, 0);
  EXPECT_EQ(events[0].tick, -1);
  EXPECT_EQ(events[0].kind, stiffrt_lcm::event::KIND_REJECTED_COMMAND);
  EXPECT_NE(events[0].reason.find("command seq 5 (set_disturbance_direction) rejected: direction is zero"),
            std::string::npos)
      << events[0].reason;
}

}  // namespace
}  // namespace stiffrt::firmware_rt
