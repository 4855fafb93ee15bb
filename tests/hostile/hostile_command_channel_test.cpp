// The hostile table, command channel over real UDP (issue 21, bug 4): with
// lcm.command_channel_enabled, fragment 0 of a <prefix>COMMAND message and a
// fragment whose offset is 2^32 - 100 crashed the runtime inside liblcm
// 1.3.1's reassembly (its offset + size check wraps in 32 bits). Now the
// receiver reads the group with its own socket and accepts only complete
// small messages: every hostile datagram is counted, the loop runs on and a
// good command after them is still accepted. Inside a private network
// namespace (scripts/netns-run).
#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stiffrt_lcm/command.hpp>
#include <string>
#include <vector>

#include "command_channel_support.hpp"
#include "private_netns.hpp"
#include "stiffrt/firmware_rt/telemetry/command_receiver.hpp"
#include "stiffrt/firmware_rt/telemetry/lcm_datagram.hpp"
#include "subprocess.hpp"

namespace stiffrt::hostile {
namespace {

std::string temp_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("stiffrt_hostile_cmd_" + std::to_string(getpid())) / name;
  std::filesystem::create_directories(dir);
  return dir.string();
}

void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out.push_back(static_cast<std::uint8_t>(v >> s));
}

// An LC03 fragment as liblcm writes it: magic, sequence, message size,
// fragment offset, fragment number and count (u16 each), then the data
// (fragment 0: the channel and its NUL first).
std::vector<std::uint8_t> fragment(std::uint32_t sequence, std::uint32_t message_size, std::uint32_t offset,
                                   std::uint16_t number, std::uint16_t count, const std::string& channel,
                                   std::size_t data_bytes) {
  std::vector<std::uint8_t> out;
  put_u32(out, firmware_rt::kLcmFragmentMagic);
  put_u32(out, sequence);
  put_u32(out, message_size);
  put_u32(out, offset);
  put_u32(out, (std::uint32_t{number} << 16) | count);
  if (number == 0) {
    out.insert(out.end(), channel.begin(), channel.end());
    out.push_back(0);
  }
  out.insert(out.end(), data_bytes, 0x41);
  return out;
}

// The datagrams an attacker sends to the group; each one must be counted.
std::vector<std::vector<std::uint8_t>> hostile_datagrams(const std::string& channel) {
  std::vector<std::vector<std::uint8_t>> d;
  d.push_back(fragment(42, 1000, 0, 0, 2, channel, 100));                    // fragment 0 ...
  d.push_back(fragment(42, 1000, 0xFFFFFFFFu - 99u, 1, 2, channel, 300));   // ... and the wrapped offset
  d.push_back(fragment(43, 0xFFFFFFFFu, 0, 0, 0, channel, 10));             // absurd size, zero fragments
  d.push_back({0x4c, 0x43, 0x30});                                          // 3 bytes: truncated header
  d.push_back({0x4c, 0x43, 0x30, 0x32, 0, 0, 0});                           // 7 bytes
  d.push_back({});                                                          // empty
  auto bad_magic = firmware_rt::encode_lcm_small_message(1, channel, std::vector<std::uint8_t>{1, 2, 3});
  bad_magic[3] = 0x31;  // "LC01"
  d.push_back(bad_magic);
  std::vector<std::uint8_t> unterminated = {0x4c, 0x43, 0x30, 0x32, 0, 0, 0, 1};
  unterminated.insert(unterminated.end(), channel.begin(), channel.end());  // no NUL, no payload
  d.push_back(unterminated);
  d.push_back(firmware_rt::encode_lcm_small_message(2, std::string(64, 'C'), std::vector<std::uint8_t>{1}));
  d.push_back(firmware_rt::encode_lcm_small_message(3, channel, std::vector<std::uint8_t>(2000, 0)));  // oversize
  d.push_back(std::vector<std::uint8_t>(65000, 0x4c));                       // near the UDP maximum
  return d;
}

stiffrt_lcm::command reset_command() {
  stiffrt_lcm::command c;
  c.seq = 1;
  c.kind = stiffrt_lcm::command::KIND_RESET;
  c.m = 0;
  c.mode = 0;
  return c;
}

// noipa: inlined with a constant m = 0 command, GCC 12 warns (-Warray-bounds)
// inside lcm-gen's encoder about the empty arrays it never writes.
[[gnu::noipa]] std::vector<std::uint8_t> encoded(const stiffrt_lcm::command& c) {
  std::vector<std::uint8_t> b(static_cast<std::size_t>(c.getEncodedSize()));
  c.encode(b.data(), 0, static_cast<int>(b.size()));
  return b;
}

#define STIFFRT_IN_PRIVATE_NETNS()                                                             \
  const auto netns = stiffrt::test::run_current_test_in_private_netns(STIFFRT_NETNS_RUN);      \
  if (netns.where == stiffrt::test::NetnsOutcome::kSkipped) GTEST_SKIP() << netns.reason;      \
  if (netns.where == stiffrt::test::NetnsOutcome::kOutside) {                                  \
    ASSERT_EQ(netns.exit_code, 0) << netns.output;                                             \
    return;                                                                                    \
  }

// Through the receiver's real socket: every hostile datagram is counted as
// malformed (none is a command, none reaches liblcm), a datagram of another
// channel is ignored, and the good command after them is accepted.
TEST(CommandChannelUdp, HostileDatagramsOnTheRealSocketAreCountedAndTheReceiverGoesOn) {
  STIFFRT_IN_PRIVATE_NETNS();
  const std::string channel = "H_COMMAND";
  auto accepted = std::make_unique<firmware_rt::CommandRing>();
  auto events = std::make_unique<firmware_rt::EventRing>();
  firmware_rt::CommandReceiver receiver(std::make_unique<firmware_rt::CommandSocket>(udpm(kGroupUrl)), channel,
                                        firmware_rt::CommandLimits{2, firmware_rt::StiffnessBounds{}}, *accepted,
                                        *events);
  const auto hostile = hostile_datagrams(channel);
  firmware_rt::GroupSender attacker(udpm(kGroupUrl), true);  // one source port: liblcm pairs fragments by it
  for (const auto& d : hostile) ASSERT_EQ(attacker.send(d), "");
  const auto other = firmware_rt::encode_lcm_small_message(9, "H_TIMING", encoded(reset_command()));
  ASSERT_EQ(attacker.send(other), "");
  const auto good = firmware_rt::encode_lcm_small_message(10, channel, encoded(reset_command()));
  ASSERT_EQ(attacker.send(good), "");
  for (int polls = 0; polls < 100 && receiver.accepted_count() == 0; ++polls) receiver.poll(1000);
  EXPECT_EQ(receiver.malformed_datagram_count(), hostile.size());
  EXPECT_EQ(receiver.accepted_count(), 1u);
  EXPECT_EQ(receiver.rejected_count(), 0u);
  EXPECT_EQ(receiver.refused_count(), 0u);
  firmware_rt::ValidatedCommand c;
  EXPECT_TRUE(accepted->try_pop(c));
  EXPECT_EQ(c.kind, firmware_rt::CommandKind::kReset);
}

// The reported crash, end to end: the runtime on udpm with the command
// channel on gets the fragment pair (and the rest of the hostile list),
// counts them on timing_stats, accepts a good command after them, and stops
// cleanly on TERM with the counters in its summary.
TEST(CommandChannelUdp, AWrappedFragmentOffsetDoesNotCrashTheRuntime) {
  STIFFRT_IN_PRIVATE_NETNS();
  const std::string dir = temp_dir("wrapped_fragment");
  const std::string config = command_channel_config(dir + "/runtime.yaml");
  const std::string summary = dir + "/summary.json";
  TimingWatcher timing(kGroupUrl, "STIFFRT_TIMING");
  const auto runtime = stiffrt::test::spawn(
      {STIFFRT_BIN, "--config", config, "--lcm-url", kGroupUrl, "--summary-json", summary}, "wrapped_fragment_runtime");
  stiffrt_lcm::timing_stats last;
  const bool up = timing.wait_until([](const auto&) { return true; }, 120, last, runtime.pid);
  const auto hostile = hostile_datagrams("STIFFRT_COMMAND");
  firmware_rt::GroupSender attacker(udpm(kGroupUrl), true);  // one source port: liblcm pairs fragments by it
  for (const auto& d : hostile) EXPECT_EQ(attacker.send(d), "");
  const auto good = firmware_rt::encode_lcm_small_message(10, "STIFFRT_COMMAND", encoded(reset_command()));
  EXPECT_EQ(attacker.send(good), "");
  const auto counted = [&](const stiffrt_lcm::timing_stats& m) {
    return m.command_datagrams_malformed == static_cast<std::int64_t>(hostile.size()) && m.commands_accepted == 1;
  };
  const bool seen = up && timing.wait_until(counted, 300, last, runtime.pid);
  kill(runtime.pid, SIGTERM);
  const int exit_code = stiffrt::test::wait_exit(runtime);
  ASSERT_TRUE(seen) << "last timing_stats: " << last.command_datagrams_malformed << " malformed, "
                    << last.commands_accepted << " accepted; runtime exit " << exit_code << "\n"
                    << stiffrt::test::read_file(runtime.err_path);
  ASSERT_EQ(exit_code, 0) << stiffrt::test::read_file(runtime.err_path);
  const auto out = stiffrt::test::read_file(runtime.out_path);
  EXPECT_NE(out.find("torque ramped down"), std::string::npos) << out;
  const auto json = nlohmann::json::parse(stiffrt::test::read_file(summary));
  EXPECT_EQ(json["counters"]["command_datagrams_malformed"], hostile.size());
  EXPECT_EQ(json["counters"]["commands_accepted"], 1);
  EXPECT_EQ(json["counters"]["commands_refused"], 0);
}

// Anyone who can read the key file can command the robot: a key file with
// group or world bits stops the start with the reason and the fix.
TEST(CommandKeyFile, AGroupReadableKeyFileStopsTheStartWithTheReason) {
  const std::string dir = temp_dir("key_mode");
  const std::string keys = dir + "/command.keys";
  std::ofstream(keys) << "ops " << std::string(64, '7') << "\n";
  std::filesystem::permissions(keys, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write |
                                         std::filesystem::perms::group_read | std::filesystem::perms::others_read);
  const std::string config = command_channel_config(dir + "/runtime.yaml", "  command_key_file: " + keys + "\n");
  const auto r = stiffrt::test::run(
      {"/usr/bin/timeout", "20", STIFFRT_BIN, "--config", config, "--lcm-url", "memq://", "--lockstep", "--seconds", "0.01"},
      "key_mode");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("lcm.command_key_file: " + keys + ": mode 0644 lets group or others read or change the command "
                       "keys"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("chmod 600 " + keys), std::string::npos) << r.err;
}

// Commands over a provider the receiver cannot read safely are refused at
// start-up (tcpq/file/mpudpm would hand network bytes to liblcm).
TEST(CommandKeyFile, CommandsOverAnotherLcmProviderAreRefusedAtStart) {
  const std::string dir = temp_dir("provider");
  const std::string config = command_channel_config(dir + "/runtime.yaml");
  const auto r = stiffrt::test::run({"/usr/bin/timeout", "20", STIFFRT_BIN, "--config", config, "--lcm-url",
                                     "tcpq://127.0.0.1:7700", "--lockstep", "--seconds", "0.01"},
                                    "provider");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("commands are received only on a udpm:// or memq:// URL"), std::string::npos) << r.err;
}

// A key file that is not there, and the operator's tool given no command or
// a malformed one: one line each, exit 2.
TEST(CommandKeyFile, AMissingKeyFileAndBadToolInputAreNamed) {
  const std::string dir = temp_dir("missing_key");
  const std::string config = command_channel_config(dir + "/runtime.yaml", "  command_key_file: " + dir + "/none.keys\n");
  const auto r = stiffrt::test::run({"/usr/bin/timeout", "20", STIFFRT_BIN, "--config", config, "--lockstep", "--seconds",
                                     "0.01"},
                                    "missing_key");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("lcm.command_key_file"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("none.keys"), std::string::npos) << r.err;
  const auto none = stiffrt::test::run({STIFFRT_BIN, "command", "--lcm-url", kGroupUrl}, "tool_no_command");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("give exactly one of --set-stiffness, --set-direction, --request-mode, --reset"),
            std::string::npos)
      << none.err;
  const auto bad = stiffrt::test::run({STIFFRT_BIN, "command", "--lcm-url", kGroupUrl, "--set-stiffness", "1,2,3"},
                                      "tool_bad_stiffness");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--set-stiffness: 3 numbers; expected m*m for m in 1..6"), std::string::npos) << bad.err;
  const auto url = stiffrt::test::run({STIFFRT_BIN, "command", "--lcm-url", "udpm://10.0.0.1:7667", "--reset"},
                                      "tool_bad_url");
  EXPECT_EQ(url.exit_code, 2);
  EXPECT_NE(url.err.find("is not an IPv4 multicast group"), std::string::npos) << url.err;
}

}  // namespace
}  // namespace stiffrt::hostile
