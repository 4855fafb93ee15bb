#pragma once
// Who may command the robot. A command from the network must be signed
// (stiffrt_lcm.signed_command): HMAC-SHA256 with a key the site put in
// lcm.command_key_file, over the channel, the key's name, a counter and the
// command bytes. The counter is the sender's wall clock in ns and must grow
// per key: a replayed, reordered or forged command is refused, and so is one
// signed before this run started (a capture cannot be replayed after a
// restart) or too far ahead of this host's clock. Key files readable by
// group or others are refused at start-up.
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "stiffrt/error.hpp"
#include "stiffrt/firmware_rt/telemetry/hmac_sha256.hpp"

namespace stiffrt::firmware_rt {

class CommandKeyError : public Error {
 public:
  explicit CommandKeyError(const std::string& message) : Error(ErrorKind::kConfig, message) {}
};

struct CommandKey {
  std::string id;                   // [A-Za-z0-9_.-]{1,32}
  std::vector<std::uint8_t> secret; // 32..64 bytes
};

// The text of a key file: one "KEY_ID HEX_SECRET" per line, '#' comments.
// Throws CommandKeyError naming source, line and what was expected.
std::vector<CommandKey> parse_command_keys(const std::string& text, const std::string& source);

// Reads path after checking that only its owner (this process's user) can
// read or write it; throws CommandKeyError with the cause and the fix.
std::vector<CommandKey> load_command_keys(const std::string& path);

// The signed envelope as it stands in the bytes; every length checked
// before anything is read (lcm-gen's decoder would resize to a hostile
// command_size first).
struct SignedEnvelope {
  std::string_view key_id;
  std::int64_t counter = 0;
  std::span<const std::uint8_t> command;
  std::span<const std::uint8_t> tag;
};
inline constexpr std::size_t kMaxSignedCommandBytes = 1024;
std::optional<SignedEnvelope> parse_signed_command(std::span<const std::uint8_t> bytes, std::string& why);
bool has_signed_command_hash(std::span<const std::uint8_t> bytes) noexcept;

Sha256Digest command_tag(std::span<const std::uint8_t> secret, std::string_view channel, std::string_view key_id,
                         std::int64_t counter, std::span<const std::uint8_t> command) noexcept;

// The encoded stiffrt_lcm.signed_command the operator's tool sends.
std::vector<std::uint8_t> encode_signed_command(const CommandKey& key, std::string_view channel, std::int64_t counter,
                                                std::span<const std::uint8_t> command);

class CommandAuthenticator {
 public:
  // run_start_ns: CLOCK_REALTIME when the receiver started; counters at or
  // below it are refused. max_ahead_ns: how far a counter may lead this
  // host's clock (sender clocks drift; a counter far ahead would lock its
  // key out for the rest of the run).
  CommandAuthenticator(std::vector<CommandKey> keys, std::int64_t run_start_ns, std::int64_t max_ahead_ns);

  struct Verdict {
    bool accepted = false;
    std::span<const std::uint8_t> command;  // accepted: the inner command bytes, a view into check's `bytes`
    std::string refusal;                    // not accepted: why, one line
  };
  // The verdict's `command` points into `bytes`: keep them alive while it is read.
  Verdict check(std::span<const std::uint8_t> bytes, std::string_view channel, std::int64_t now_ns);

 private:
  std::vector<CommandKey> keys_;
  std::map<std::string, std::int64_t, std::less<>> last_counter_;  // per key id
  std::int64_t run_start_ns_;
  std::int64_t max_ahead_ns_;
};

}  // namespace stiffrt::firmware_rt
