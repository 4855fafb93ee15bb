#include "stiffrt/firmware_rt/telemetry/command_auth.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <regex>
#include <sstream>
#include <stiffrt_lcm/signed_command.hpp>

namespace stiffrt::firmware_rt {

namespace {

constexpr std::string_view kTagDomain = "stiffrt-command-v1";

int hex_value(char c) noexcept {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::uint64_t read_big_endian(const std::uint8_t* b, int bytes) noexcept {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v = (v << 8) | b[i];
  return v;
}

void append_big_endian(std::vector<std::uint8_t>& out, std::uint64_t v, int bytes) {
  for (int i = bytes - 1; i >= 0; --i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

std::span<const std::uint8_t> as_bytes(std::string_view s) noexcept {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

std::string format_octal_mode(mode_t mode) {
  std::ostringstream os;
  os << '0' << std::oct << (mode & 07777);
  return os.str();
}

}  // namespace

std::vector<CommandKey> parse_command_keys(const std::string& text, const std::string& source) {
  static const std::regex kId(R"(^[A-Za-z0-9_.-]{1,32}$)");
  std::vector<CommandKey> keys;
  std::istringstream lines(text);
  std::string line;
  for (int number = 1; std::getline(lines, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream fields(line);
    std::string id, hex, extra;
    fields >> id >> hex;
    const std::string where = source + ":" + std::to_string(number) + ": ";
    if (hex.empty() || (fields >> extra)) {
      throw CommandKeyError(where + "expected 'KEY_ID HEX_SECRET' (two fields)");
    }
    if (!std::regex_match(id, kId)) {
      throw CommandKeyError(where + "key id '" + id + "': expected 1 to 32 characters of A-Z a-z 0-9 _ . -");
    }
    CommandKey key{id, {}};
    const bool all_hex = hex.size() % 2 == 0 && std::all_of(hex.begin(), hex.end(), [](char c) { return hex_value(c) >= 0; });
    if (!all_hex || hex.size() < 64 || hex.size() > 128) {
      throw CommandKeyError(where + "key '" + id + "': the secret must be 64 to 128 hex digits (32 to 64 random bytes; " +
                            "make one with: head -c 32 /dev/urandom | od -An -tx1 | tr -d ' \\n')");
    }
    for (std::size_t i = 0; i < hex.size(); i += 2) {
      key.secret.push_back(static_cast<std::uint8_t>(hex_value(hex[i]) * 16 + hex_value(hex[i + 1])));
    }
    for (const auto& k : keys) {
      if (k.id == id) throw CommandKeyError(where + "key id '" + id + "' appears twice");
    }
    keys.push_back(std::move(key));
  }
  if (keys.empty()) throw CommandKeyError(source + ": no key (expected lines 'KEY_ID HEX_SECRET')");
  return keys;
}

std::vector<CommandKey> load_command_keys(const std::string& path) {
  const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK);
  if (fd < 0) throw CommandKeyError(path + ": cannot open the command key file: " + std::strerror(errno));
  struct stat st {};
  if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    close(fd);
    throw CommandKeyError(path + ": the command key file is not a regular file");
  }
  if ((st.st_mode & (S_IRWXG | S_IRWXO)) != 0) {
    close(fd);
    throw CommandKeyError(path + ": mode " + format_octal_mode(st.st_mode) +
                          " lets group or others read or change the command keys (anyone who can read them can "
                          "command the robot); expected 0600 or 0400: chmod 600 " + path);
  }
  if (st.st_uid != geteuid()) {
    close(fd);
    throw CommandKeyError(path + ": owned by uid " + std::to_string(st.st_uid) + ", not by the user stiffrt runs as (uid " +
                          std::to_string(geteuid()) + "); expected: chown that user " + path);
  }
  std::string text;
  char buffer[4096];
  for (;;) {
    const ssize_t n = read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const std::string why = std::strerror(errno);
      close(fd);
      throw CommandKeyError(path + ": cannot read the command key file: " + why);
    }
    if (n == 0) break;
    text.append(buffer, static_cast<std::size_t>(n));
    if (text.size() > 64 * 1024) {
      close(fd);
      throw CommandKeyError(path + ": larger than 64 KiB; expected a few 'KEY_ID HEX_SECRET' lines");
    }
  }
  close(fd);
  return parse_command_keys(text, path);
}

bool has_signed_command_hash(std::span<const std::uint8_t> bytes) noexcept {
  return bytes.size() >= 8 &&
         read_big_endian(bytes.data(), 8) == static_cast<std::uint64_t>(stiffrt_lcm::signed_command::getHash());
}

// LCM layout: i64 type hash, i32 string length (with the NUL), the string
// and its NUL, i64 counter, i32 command_size, command bytes, 32 tag bytes.
std::optional<SignedEnvelope> parse_signed_command(std::span<const std::uint8_t> bytes, std::string& why) {
  const auto fail = [&why](std::string text) -> std::optional<SignedEnvelope> {
    why = std::move(text);
    return std::nullopt;
  };
  if (!has_signed_command_hash(bytes)) return fail("not a stiffrt_lcm.signed_command");
  std::size_t at = 8;
  const auto remaining = [&] { return bytes.size() - at; };
  if (remaining() < 4) return fail("truncated before key_id");
  const std::uint64_t id_length = read_big_endian(bytes.data() + at, 4);
  at += 4;
  if (id_length < 2 || id_length > 33 || id_length > remaining() || bytes[at + id_length - 1] != 0) {
    return fail("key_id of " + std::to_string(id_length) + " bytes; expected 1 to 32 characters");
  }
  SignedEnvelope e;
  e.key_id = std::string_view(reinterpret_cast<const char*>(bytes.data() + at), id_length - 1);
  at += id_length;
  if (remaining() < 12) return fail("truncated before command_size");
  e.counter = static_cast<std::int64_t>(read_big_endian(bytes.data() + at, 8));
  const std::uint64_t size = read_big_endian(bytes.data() + at + 8, 4);
  at += 12;
  if (size < 1 || size > kMaxSignedCommandBytes) {
    return fail("command_size " + std::to_string(static_cast<std::int32_t>(size)) + "; expected 1.." +
                 std::to_string(kMaxSignedCommandBytes));
  }
  if (remaining() != size + 32) {
    return fail(std::to_string(bytes.size()) + " bytes, but a signed_command with command_size " + std::to_string(size) +
                 " and key_id '" + std::string(e.key_id) + "' has " + std::to_string(at + size + 32));
  }
  e.command = bytes.subspan(at, size);
  e.tag = bytes.subspan(at + size, 32);
  return e;
}

Sha256Digest command_tag(std::span<const std::uint8_t> secret, std::string_view channel, std::string_view key_id,
                         std::int64_t counter, std::span<const std::uint8_t> command) noexcept {
  HmacSha256 mac(secret);
  const std::uint8_t nul = 0;
  mac.update(as_bytes(kTagDomain));
  mac.update({&nul, 1});
  mac.update(as_bytes(channel));
  mac.update({&nul, 1});
  mac.update(as_bytes(key_id));
  mac.update({&nul, 1});
  std::array<std::uint8_t, 8> counter_bytes{};
  for (int i = 0; i < 8; ++i) counter_bytes[i] = static_cast<std::uint8_t>(static_cast<std::uint64_t>(counter) >> (56 - 8 * i));
  mac.update(counter_bytes);
  mac.update(command);
  return mac.finish();
}

std::vector<std::uint8_t> encode_signed_command(const CommandKey& key, std::string_view channel, std::int64_t counter,
                                                std::span<const std::uint8_t> command) {
  std::vector<std::uint8_t> out;
  append_big_endian(out, static_cast<std::uint64_t>(stiffrt_lcm::signed_command::getHash()), 8);
  append_big_endian(out, key.id.size() + 1, 4);
  out.insert(out.end(), key.id.begin(), key.id.end());
  out.push_back(0);
  append_big_endian(out, static_cast<std::uint64_t>(counter), 8);
  append_big_endian(out, command.size(), 4);
  out.insert(out.end(), command.begin(), command.end());
  const Sha256Digest tag = command_tag(key.secret, channel, key.id, counter, command);
  out.insert(out.end(), tag.begin(), tag.end());
  return out;
}

CommandAuthenticator::CommandAuthenticator(std::vector<CommandKey> keys, std::int64_t run_start_ns,
                                           std::int64_t max_ahead_ns)
    : keys_(std::move(keys)), run_start_ns_(run_start_ns), max_ahead_ns_(max_ahead_ns) {}

CommandAuthenticator::Verdict CommandAuthenticator::check(std::span<const std::uint8_t> bytes, std::string_view channel,
                                                          std::int64_t now_ns) {
  Verdict v;
  const auto refuse = [&v](std::string text) {
    v.refusal = std::move(text);
    return v;
  };
  std::string why;
  const auto envelope = parse_signed_command(bytes, why);
  if (!envelope) return refuse("malformed signed command: " + why);
  const CommandKey* key = nullptr;
  for (const auto& k : keys_) {
    if (k.id == envelope->key_id) key = &k;
  }
  if (key == nullptr) return refuse("key '" + std::string(envelope->key_id) + "' is not in lcm.command_key_file");
  // The tag first: nothing about an unauthenticated message (its counter
  // included) may change what the receiver remembers.
  const Sha256Digest expected = command_tag(key->secret, channel, key->id, envelope->counter, envelope->command);
  if (!equal_in_constant_time(expected, envelope->tag)) {
    return refuse("bad signature for key '" + key->id + "' (forged, corrupted, or signed for another channel)");
  }
  const auto last = last_counter_.find(key->id);
  const std::int64_t floor = last == last_counter_.end() ? run_start_ns_ : last->second;
  if (envelope->counter <= floor) {
    return refuse("counter " + std::to_string(envelope->counter) + " of key '" + key->id + "' is not above " +
                       (last == last_counter_.end() ? "this run's start " : "the last accepted ") + std::to_string(floor) +
                       " (a replayed or reordered command, or the sender's clock is behind)");
  }
  if (envelope->counter - now_ns > max_ahead_ns_) {
    return refuse("counter " + std::to_string(envelope->counter) + " of key '" + key->id + "' is " +
                       std::to_string((envelope->counter - now_ns) / 1000000) + " ms ahead of this host's clock " +
                       "(lcm.command_max_clock_ahead_s); is the sender's clock right?");
  }
  last_counter_[key->id] = envelope->counter;
  v.accepted = true;
  v.command = envelope->command;
  return v;
}

}  // namespace stiffrt::firmware_rt
