// Commands as bytes on the wire: whatever arrives on the COMMAND channel —
// a negative or absurd task dimension, a truncated payload, trailing bytes —
// is rejected with a reason and never takes the command thread down.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <lcm/lcm-cpp.hpp>
#include <memory>
#include <stiffrt_lcm/command.hpp>
#include <string>
#include <vector>

#include "stiffrt/firmware_rt/telemetry/command_receiver.hpp"

namespace stiffrt::firmware_rt {
namespace {

using Cmd = stiffrt_lcm::command;

// LCM layout of command: 8-byte type hash, int64 seq, int8 kind, int32 m, ...
constexpr std::size_t kOffsetOfM = 8 + 8 + 1;

std::vector<std::uint8_t> encode(const Cmd& c) {
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(c.getEncodedSize()));
  EXPECT_EQ(c.encode(bytes.data(), 0, static_cast<int>(bytes.size())), static_cast<int>(bytes.size()));
  return bytes;
}

void put_m(std::vector<std::uint8_t>& bytes, std::int32_t m) {  // big endian, as LCM writes it
  const auto u = static_cast<std::uint32_t>(m);
  for (int i = 0; i < 4; ++i) bytes[kOffsetOfM + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(u >> (24 - 8 * i));
}

Cmd reset_command() {
  Cmd c;
  c.seq = 7;
  c.kind = Cmd::KIND_RESET;
  c.m = 0;
  c.mode = 0;
  return c;
}

struct Wire : ::testing::Test {
  lcm::LCM lcm{"memq://"};
  std::unique_ptr<CommandRing> accepted = std::make_unique<CommandRing>();
  std::unique_ptr<EventRing> events = std::make_unique<EventRing>();
  CommandReceiver receiver{lcm, "W_COMMAND", CommandLimits{3, StiffnessBounds{1000.0, 100.0}}, *accepted, *events};

  std::string send_bytes(const std::vector<std::uint8_t>& bytes) {
    lcm.publish("W_COMMAND", bytes.data(), static_cast<unsigned>(bytes.size()));
    receiver.poll(0);
    EventSample e;
    if (!events->try_pop(e)) return "<no event>";
    EXPECT_EQ(e.kind, EventKind::kRejectedCommand) << e.reason.view();
    return std::string(e.reason.view());
  }
};

// A negative m: lcm-gen's decoder would resize its vectors to SIZE_MAX and
// throw out of the LCM callback (std::terminate on the command thread).
TEST_F(Wire, NegativeTaskDimensionIsRejected) {
  auto bytes = encode(reset_command());
  put_m(bytes, -1);
  const auto text = send_bytes(bytes);
  EXPECT_NE(text.find("rejected: task dimension m = -1 in the message; expected 0..6"), std::string::npos) << text;
  ValidatedCommand v;
  EXPECT_FALSE(accepted->try_pop(v));
}

// An m far beyond any task (here 2^30 in a 30-byte message): rejected from the
// size alone; the decoder must not be allowed to allocate m x m doubles first.
TEST_F(Wire, HugeTaskDimensionIsRejectedWithoutDecoding) {
  auto bytes = encode(reset_command());
  put_m(bytes, 1 << 30);
  const auto text = send_bytes(bytes);
  EXPECT_NE(text.find("rejected: task dimension m = 1073741824 in the message"), std::string::npos) << text;
  ValidatedCommand v;
  EXPECT_FALSE(accepted->try_pop(v));
}

// A stiffness payload cut short, and a valid message with bytes appended.
TEST_F(Wire, TruncatedAndOverlongMessagesAreRejected) {
  Cmd k;
  k.seq = 8;
  k.kind = Cmd::KIND_SET_STIFFNESS;
  k.m = 3;
  k.stiffness = {{500, 0, 0}, {0, 500, 0}, {0, 0, 500}};
  k.direction = {0, 0, 0};
  k.mode = 0;
  auto bytes = encode(k);
  auto cut = bytes;
  cut.resize(cut.size() - 9);
  EXPECT_NE(send_bytes(cut).find("could not decode"), std::string::npos);
  auto longer = bytes;
  longer.push_back(0);
  EXPECT_NE(send_bytes(longer).find("has " + std::to_string(bytes.size()) + " (wrong type or trailing bytes)"),
            std::string::npos);
  ValidatedCommand v;
  EXPECT_FALSE(accepted->try_pop(v));
  EXPECT_EQ(receiver.rejected_count(), 2u);
}

}  // namespace
}  // namespace stiffrt::firmware_rt
