// Who may command the robot, without a network: the key file's checks, the
// signed envelope read against lcm-gen's own encoder, and the authenticator
// refusing what an attacker on the network can send (unknown key, forged or
// corrupted tag, another channel, a replay, a reordering, a capture from
// before the run, a counter far ahead of the clock).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stiffrt_lcm/signed_command.hpp>
#include <string>
#include <vector>

#include "stiffrt/firmware_rt/telemetry/command_auth.hpp"
#include "stiffrt/firmware_rt/telemetry/lcm_datagram.hpp"

namespace stiffrt::firmware_rt {
namespace {

namespace fs = std::filesystem;

const std::string kSecretHex = "000102030405060708090a0b0c0d0e0f101112131415161718191a1b1c1d1e1f";
constexpr std::int64_t kStart = 1'000'000'000'000;  // "run start", ns
constexpr std::int64_t kAhead = 10'000'000'000;     // 10 s

CommandKey test_key() { return parse_command_keys("ops " + kSecretHex + "\n", "test").front(); }

std::string temp_file(const std::string& name, const std::string& text, mode_t mode) {
  const fs::path dir = fs::temp_directory_path() / ("stiffrt_auth_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  chmod(path.c_str(), mode);
  return path;
}

std::vector<std::uint8_t> command_bytes() { return {1, 2, 3, 4, 5, 6, 7, 8, 9}; }

TEST(CommandKeys, ParsesIdsAndSecretsAndRefusesWhatIsNotAKey) {
  const auto keys = parse_command_keys("# site keys\n\nops " + kSecretHex + "\r\nlab-2 " + kSecretHex + kSecretHex + "\n", "k");
  ASSERT_EQ(keys.size(), 2u);
  EXPECT_EQ(keys[0].id, "ops");
  ASSERT_EQ(keys[0].secret.size(), 32u);
  EXPECT_EQ(keys[0].secret[31], 0x1f);
  EXPECT_EQ(keys[1].secret.size(), 64u);
  const auto error_of = [](const std::string& text) {
    try {
      parse_command_keys(text, "k");
    } catch (const CommandKeyError& e) {
      return std::string(e.what());
    }
    return std::string("<accepted>");
  };
  EXPECT_NE(error_of("ops 00ff\n").find("k:1: key 'ops': the secret must be 64 to 128 hex digits"), std::string::npos);
  EXPECT_NE(error_of("ops " + kSecretHex.substr(0, 62) + "zz\n").find("hex digits"), std::string::npos);
  EXPECT_NE(error_of("\nops\n").find("k:2: expected 'KEY_ID HEX_SECRET'"), std::string::npos);
  EXPECT_NE(error_of("o/ps " + kSecretHex).find("key id 'o/ps'"), std::string::npos);
  EXPECT_NE(error_of("a " + kSecretHex + "\na " + kSecretHex).find("k:2: key id 'a' appears twice"), std::string::npos);
  EXPECT_NE(error_of("# nothing\n").find("k: no key"), std::string::npos);
}

// Anyone who can read the key can command the robot: group or world bits
// on the file refuse it, and say how to fix it.
TEST(CommandKeys, AFileOthersCanReadIsRefusedWithTheFix) {
  const std::string text = "ops " + kSecretHex + "\n";
  EXPECT_EQ(load_command_keys(temp_file("good.keys", text, 0600)).size(), 1u);
  EXPECT_EQ(load_command_keys(temp_file("ro.keys", text, 0400)).size(), 1u);
  for (const mode_t mode : {0640, 0604, 0660, 0620}) {
    const std::string path = temp_file("bad" + std::to_string(mode) + ".keys", text, mode);
    try {
      load_command_keys(path);
      ADD_FAILURE() << "mode " << std::oct << mode << " accepted";
    } catch (const CommandKeyError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path + ": mode 0" + (std::ostringstream() << std::oct << mode).str() +
                          " lets group or others read or change the command keys"),
                std::string::npos) << what;
      EXPECT_NE(what.find("chmod 600 " + path), std::string::npos) << what;
    }
  }
  EXPECT_THROW(load_command_keys(fs::temp_directory_path().string()), CommandKeyError);
  EXPECT_THROW(load_command_keys("/nonexistent/stiffrt.keys"), CommandKeyError);
}

// The envelope as lcm-gen's encoder writes it is the one the parser reads.
TEST(SignedCommand, OurEncodingIsTheLcmTypeAndParsesBack) {
  const CommandKey key = test_key();
  const auto ours = encode_signed_command(key, "X_COMMAND", 42, command_bytes());
  stiffrt_lcm::signed_command m;
  m.key_id = "ops";
  m.counter = 42;
  m.command_size = 9;
  m.command = command_bytes();
  const auto tag = command_tag(key.secret, "X_COMMAND", "ops", 42, command_bytes());
  std::copy(tag.begin(), tag.end(), m.tag);
  std::vector<std::uint8_t> lcm_gen(static_cast<std::size_t>(m.getEncodedSize()));
  ASSERT_EQ(m.encode(lcm_gen.data(), 0, static_cast<int>(lcm_gen.size())), static_cast<int>(lcm_gen.size()));
  EXPECT_EQ(ours, lcm_gen);
  std::string why;
  const auto e = parse_signed_command(ours, why);
  ASSERT_TRUE(e) << why;
  EXPECT_EQ(e->key_id, "ops");
  EXPECT_EQ(e->counter, 42);
  const auto expected = command_bytes();
  EXPECT_TRUE(std::equal(e->command.begin(), e->command.end(), expected.begin(), expected.end()));
}

// Every cut of a valid envelope, and hostile sizes, parse to a reason.
TEST(SignedCommand, TruncatedAndHostileSizesAreMalformedNeverRead) {
  const auto good = encode_signed_command(test_key(), "X_COMMAND", 42, command_bytes());
  std::string why;
  for (std::size_t n = 0; n < good.size(); ++n) {
    EXPECT_FALSE(parse_signed_command(std::span(good).first(n), why)) << n << " bytes";
  }
  auto longer = good;
  longer.push_back(0);
  EXPECT_FALSE(parse_signed_command(longer, why));
  auto negative = good;
  const std::size_t size_at = 8 + 4 + 4 + 8;  // hash, strlen, "ops\0", counter
  negative[size_at] = 0xff;                   // command_size < 0
  EXPECT_FALSE(parse_signed_command(negative, why));
  EXPECT_NE(why.find("command_size -"), std::string::npos) << why;
}

struct Authenticator : ::testing::Test {
  CommandKey key = test_key();
  CommandAuthenticator auth{{key}, kStart, kAhead};
  std::vector<std::uint8_t> signed_at(std::int64_t counter, const std::string& channel = "X_COMMAND") {
    return encode_signed_command(key, channel, counter, command_bytes());
  }
  std::string refusal(const std::vector<std::uint8_t>& bytes, std::int64_t now = kStart + 1000) {
    const auto v = auth.check(bytes, "X_COMMAND", now);
    return v.accepted ? "<accepted>" : v.refusal;
  }
};

TEST_F(Authenticator, AcceptsASignedCommandAndHandsOutItsBytes) {
  const auto bytes = signed_at(kStart + 1);  // the verdict's command is a view into these bytes
  const auto v = auth.check(bytes, "X_COMMAND", kStart + 1000);
  ASSERT_TRUE(v.accepted) << v.refusal;
  const auto expected = command_bytes();
  EXPECT_TRUE(std::equal(v.command.begin(), v.command.end(), expected.begin(), expected.end()));
}

TEST_F(Authenticator, RefusesAReplayAndAReordering) {
  const auto first = signed_at(kStart + 500), second = signed_at(kStart + 600);
  EXPECT_EQ(refusal(second), "<accepted>");
  EXPECT_NE(refusal(second).find("is not above the last accepted"), std::string::npos);  // replayed
  EXPECT_NE(refusal(first).find("is not above the last accepted"), std::string::npos);   // older, arrives later
  EXPECT_EQ(refusal(signed_at(kStart + 601)), "<accepted>");
}

TEST_F(Authenticator, RefusesACaptureFromBeforeThisRunAndACounterFarAhead) {
  EXPECT_NE(refusal(signed_at(kStart)).find("is not above this run's start"), std::string::npos);
  EXPECT_NE(refusal(signed_at(kStart + 1000 + kAhead + 1)).find("ahead of this host's clock"), std::string::npos);
  // The refused far-ahead counter did not raise the floor.
  EXPECT_EQ(refusal(signed_at(kStart + 10)), "<accepted>");
}

TEST_F(Authenticator, RefusesEveryFlippedBitAnUnknownKeyAndAnotherChannel) {
  const auto good = signed_at(kStart + 7);
  for (std::size_t i = 8; i < good.size(); ++i) {  // past the type hash: every field is covered
    auto forged = good;
    forged[i] ^= 0x01;
    EXPECT_NE(refusal(forged), "<accepted>") << "byte " << i;
  }
  EXPECT_NE(refusal(signed_at(kStart + 8, "Y_COMMAND")).find("bad signature for key 'ops'"), std::string::npos);
  CommandKey stranger = parse_command_keys("ops " + std::string(64, 'f'), "s").front();
  EXPECT_NE(refusal(encode_signed_command(stranger, "X_COMMAND", kStart + 9, command_bytes())).find("bad signature"),
            std::string::npos);
  stranger.id = "who";
  EXPECT_NE(refusal(encode_signed_command(stranger, "X_COMMAND", kStart + 9, command_bytes()))
                .find("key 'who' is not in lcm.command_key_file"),
            std::string::npos);
  EXPECT_EQ(refusal(good), "<accepted>");  // none of the above consumed its counter
}

// The datagram reader: only a complete small message has a channel and a
// payload; every other shape is named, never read past its end.
TEST(LcmDatagram, OnlyACompleteSmallMessageIsAMessage) {
  const std::vector<std::uint8_t> payload = {9, 8, 7};
  const auto good = encode_lcm_small_message(5, "A_COMMAND", payload);
  const auto d = parse_lcm_datagram(good);
  ASSERT_EQ(d.verdict, DatagramVerdict::kMessage);
  EXPECT_EQ(d.sequence, 5u);
  EXPECT_EQ(d.channel, "A_COMMAND");
  EXPECT_TRUE(std::equal(d.payload.begin(), d.payload.end(), payload.begin(), payload.end()));
  for (std::size_t n = 0; n < 8; ++n) EXPECT_EQ(parse_lcm_datagram(std::span(good).first(n)).verdict, DatagramVerdict::kTooShort);
  for (std::size_t n = 8; n < 8 + 10; ++n) {
    EXPECT_EQ(parse_lcm_datagram(std::span(good).first(n)).verdict, DatagramVerdict::kChannelUnterminated) << n;
  }
  auto fragment = good;
  fragment[3] = 0x33;
  EXPECT_EQ(parse_lcm_datagram(fragment).verdict, DatagramVerdict::kFragment);
  auto other = good;
  other[0] = 'X';
  EXPECT_EQ(parse_lcm_datagram(other).verdict, DatagramVerdict::kBadMagic);
  EXPECT_EQ(parse_lcm_datagram(encode_lcm_small_message(1, std::string(64, 'C'), payload)).verdict,
            DatagramVerdict::kChannelInvalid);
  EXPECT_EQ(parse_lcm_datagram(encode_lcm_small_message(1, std::string(63, 'C'), payload)).verdict,
            DatagramVerdict::kMessage);
  EXPECT_EQ(parse_lcm_datagram(encode_lcm_small_message(1, "", payload)).verdict, DatagramVerdict::kChannelInvalid);
  EXPECT_EQ(parse_lcm_datagram(encode_lcm_small_message(1, "A B", payload)).verdict, DatagramVerdict::kChannelInvalid);
  const std::vector<std::uint8_t> big(kLcmSmallMessageMaxPayload + 1);
  EXPECT_EQ(parse_lcm_datagram(encode_lcm_small_message(1, std::string(63, 'C'), big)).verdict, DatagramVerdict::kOversize);
}

}  // namespace
}  // namespace stiffrt::firmware_rt
