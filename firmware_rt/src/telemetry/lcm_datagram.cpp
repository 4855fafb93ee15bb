#include "stiffrt/firmware_rt/telemetry/lcm_datagram.hpp"

#include <algorithm>

namespace stiffrt::firmware_rt {

namespace {

std::uint32_t read_u32_big_endian(const std::uint8_t* b) noexcept {
  return (std::uint32_t{b[0]} << 24) | (std::uint32_t{b[1]} << 16) | (std::uint32_t{b[2]} << 8) | b[3];
}

void append_u32_big_endian(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<std::uint8_t>(v >> shift));
}

}  // namespace

const char* to_string(DatagramVerdict verdict) noexcept {
  switch (verdict) {
    case DatagramVerdict::kMessage: return "message";
    case DatagramVerdict::kFragment: return "fragment (commands must fit one datagram)";
    case DatagramVerdict::kTooShort: return "shorter than the 8-byte LCM header";
    case DatagramVerdict::kBadMagic: return "not an LCM datagram (bad magic)";
    case DatagramVerdict::kChannelUnterminated: return "channel name not terminated";
    case DatagramVerdict::kChannelInvalid: return "invalid channel name";
    case DatagramVerdict::kOversize: return "larger than an LCM small message";
  }
  return "?";
}

LcmDatagram parse_lcm_datagram(std::span<const std::uint8_t> bytes) noexcept {
  LcmDatagram d;
  constexpr std::size_t kHeader = 8;
  if (bytes.size() < kHeader) return d;  // kTooShort
  const std::uint32_t magic = read_u32_big_endian(bytes.data());
  d.sequence = read_u32_big_endian(bytes.data() + 4);
  if (magic == kLcmFragmentMagic) {
    d.verdict = DatagramVerdict::kFragment;
    return d;
  }
  if (magic != kLcmSmallMagic) {
    d.verdict = DatagramVerdict::kBadMagic;
    return d;
  }
  if (bytes.size() > kLcmSmallDatagramMax) {
    d.verdict = DatagramVerdict::kOversize;
    return d;
  }
  const auto rest = bytes.subspan(kHeader);
  const auto nul = std::find(rest.begin(), rest.end(), std::uint8_t{0});
  if (nul == rest.end()) {
    d.verdict = DatagramVerdict::kChannelUnterminated;
    return d;
  }
  const auto channel_length = static_cast<std::size_t>(nul - rest.begin());
  const bool printable = std::all_of(rest.begin(), nul, [](std::uint8_t c) { return c > 0x20 && c < 0x7f; });
  if (channel_length == 0 || channel_length > kLcmMaxChannelLength || !printable) {
    d.verdict = DatagramVerdict::kChannelInvalid;
    return d;
  }
  d.verdict = DatagramVerdict::kMessage;
  d.channel = std::string_view(reinterpret_cast<const char*>(rest.data()), channel_length);
  d.payload = rest.subspan(channel_length + 1);
  return d;
}

std::vector<std::uint8_t> encode_lcm_small_message(std::uint32_t sequence, std::string_view channel,
                                                   std::span<const std::uint8_t> payload) {
  std::vector<std::uint8_t> out;
  out.reserve(8 + channel.size() + 1 + payload.size());
  append_u32_big_endian(out, kLcmSmallMagic);
  append_u32_big_endian(out, sequence);
  out.insert(out.end(), channel.begin(), channel.end());
  out.push_back(0);
  out.insert(out.end(), payload.begin(), payload.end());
  return out;
}

}  // namespace stiffrt::firmware_rt
