// SHA-256 and HMAC-SHA256 against the published examples: FIPS 180-4's
// (as in NIST's "SHA256.pdf" example values: "abc", the 448-bit two-block
// message, one million 'a') and all seven test cases of RFC 4231 sec. 4.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "stiffrt/firmware_rt/telemetry/hmac_sha256.hpp"

namespace stiffrt::firmware_rt {
namespace {

std::vector<std::uint8_t> bytes_of(const std::string& s) { return {s.begin(), s.end()}; }

std::vector<std::uint8_t> from_hex(const std::string& hex) {
  std::vector<std::uint8_t> out;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2) out.push_back(static_cast<std::uint8_t>(std::stoi(hex.substr(i, 2), nullptr, 16)));
  return out;
}

std::string repeat(const std::string& s, int times) {
  std::string out;
  for (int i = 0; i < times; ++i) out += s;
  return out;
}

std::string to_hex(std::span<const std::uint8_t> bytes) {
  static const char* kDigits = "0123456789abcdef";
  std::string s;
  for (const auto b : bytes) {
    s += kDigits[b >> 4];
    s += kDigits[b & 15];
  }
  return s;
}

TEST(Sha256, MatchesTheFips180Examples) {
  EXPECT_EQ(to_hex(sha256(bytes_of(""))), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(to_hex(sha256(bytes_of("abc"))), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(to_hex(sha256(bytes_of("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"))),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(to_hex(sha256(std::vector<std::uint8_t>(1000000, 'a'))),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

// Fed in pieces of every size across the 64-byte block boundary, the digest
// is the one of the whole.
TEST(Sha256, IncrementalUpdatesGiveTheDigestOfTheWhole) {
  std::vector<std::uint8_t> message(200);
  for (std::size_t i = 0; i < message.size(); ++i) message[i] = static_cast<std::uint8_t>(i * 7 + 3);
  const auto whole = sha256(message);
  for (std::size_t piece = 1; piece <= 130; piece += 3) {
    Sha256 h;
    for (std::size_t at = 0; at < message.size(); at += piece) {
      h.update(std::span(message).subspan(at, std::min(piece, message.size() - at)));
    }
    EXPECT_EQ(h.finish(), whole) << "pieces of " << piece;
  }
}

struct Rfc4231Case {
  std::string key_hex, data_hex, mac_hex;  // mac_hex may be truncated (case 5: 128 bits)
};

TEST(HmacSha256, MatchesEveryRfc4231TestCase) {
  const std::string key131(262, 'a');  // 131 bytes of 0xaa
  const std::vector<Rfc4231Case> cases = {
      {"0b0b0b0b0b0b0b0b0b0b0b0b0b0b0b0b0b0b0b0b", to_hex(bytes_of("Hi There")),
       "b0344c61d8db38535ca8afceaf0bf12b881dc200c9833da726e9376c2e32cff7"},
      {to_hex(bytes_of("Jefe")), to_hex(bytes_of("what do ya want for nothing?")),
       "5bdcc146bf60754e6a042426089575c75a003f089d2739839dec58b964ec3843"},
      {std::string(40, 'a'), std::string(100, 'd'), "773ea91e36800e46854db8ebd09181a72959098b3ef8c122d9635514ced565fe"},
      {"0102030405060708090a0b0c0d0e0f10111213141516171819", repeat("cd", 50),
       "82558a389a443c0ea4cc819899f2083a85f0faa3e578f8077a2e3ff46729665b"},
      {repeat("0c", 20), to_hex(bytes_of("Test With Truncation")), "a3b6167473100ee06e0c796c2955552b"},
      {key131, to_hex(bytes_of("Test Using Larger Than Block-Size Key - Hash Key First")),
       "60e431591ee0b67f0d8a26aacbf5b77f8e0bc6213728c5140546040f0ee37f54"},
      {key131,
       to_hex(bytes_of("This is a test using a larger than block-size key and a larger than block-size data. The key "
                       "needs to be hashed before being used by the HMAC algorithm.")),
       "9b09ffa71b942fcb27635fbcd5b0e944bfdc63644f0713938a7f51535c3a35e2"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto key = from_hex(cases[i].key_hex);
    HmacSha256 mac(key);
    mac.update(from_hex(cases[i].data_hex));
    const std::string got = to_hex(mac.finish());
    EXPECT_EQ(got.substr(0, cases[i].mac_hex.size()), cases[i].mac_hex) << "RFC 4231 test case " << i + 1;
  }
}

TEST(HmacSha256, ConstantTimeCompareTellsEqualFromDifferentAtAnyByte) {
  std::vector<std::uint8_t> a(32, 7), b(32, 7);
  EXPECT_TRUE(equal_in_constant_time(a, b));
  for (std::size_t i = 0; i < a.size(); ++i) {
    b[i] ^= 1;
    EXPECT_FALSE(equal_in_constant_time(a, b)) << "byte " << i;
    b[i] ^= 1;
  }
  EXPECT_FALSE(equal_in_constant_time(a, std::span(b).first(31)));
}

}  // namespace
}  // namespace stiffrt::firmware_rt
