#pragma once
// One UDP datagram of LCM's udpm transport, read with every length checked.
// The command path accepts only LCM's "small message" (one datagram: magic
// "LC02", sequence number, NUL-terminated channel, payload) and never
// reassembles fragments ("LC03"): liblcm 1.3.1's reassembly checks a
// fragment's offset + size in 32 bits, which wraps (offset 2^32 - 100 writes
// 4 GB past its buffer), and a command never needs more than one datagram.
// Layout (big endian), as liblcm's udpm provider writes it:
//   small:    u32 magic 0x4c433032, u32 sequence, channel '\0', payload
//   fragment: u32 magic 0x4c433033, u32 sequence, u32 message size,
//             u32 fragment offset, u16 fragment number, u16 fragment count, ...
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace stiffrt::firmware_rt {

inline constexpr std::uint32_t kLcmSmallMagic = 0x4c433032;     // "LC02"
inline constexpr std::uint32_t kLcmFragmentMagic = 0x4c433033;  // "LC03"
inline constexpr std::size_t kLcmMaxChannelLength = 63;         // LCM_MAX_CHANNEL_NAME_LENGTH
// liblcm sends a message as one small datagram only below this payload size
// (LCM_SHORT_MESSAGE_MAX_SIZE); bigger ones it fragments. A small datagram
// beyond header + channel + this is no LCM sender's and is refused.
inline constexpr std::size_t kLcmSmallMessageMaxPayload = 1400;
inline constexpr std::size_t kLcmSmallDatagramMax = 8 + kLcmMaxChannelLength + 1 + kLcmSmallMessageMaxPayload;

enum class DatagramVerdict {
  kMessage,             // a complete small message: channel and payload valid
  kFragment,            // LC03: refused (commands are never fragmented)
  kTooShort,            // fewer than the 8 header bytes
  kBadMagic,            // neither LC02 nor LC03
  kChannelUnterminated, // no '\0' after the channel within the datagram
  kChannelInvalid,      // empty, longer than 63 bytes, or not printable ASCII
  kOversize,            // longer than kLcmSmallDatagramMax
};

const char* to_string(DatagramVerdict verdict) noexcept;

struct LcmDatagram {
  DatagramVerdict verdict = DatagramVerdict::kTooShort;
  std::uint32_t sequence = 0;
  std::string_view channel;              // points into the bytes parsed
  std::span<const std::uint8_t> payload; // points into the bytes parsed
};

// Never reads outside bytes; channel and payload are set only for kMessage.
LcmDatagram parse_lcm_datagram(std::span<const std::uint8_t> bytes) noexcept;

// The small-message datagram an LCM publisher would send (the command tool
// writes its own so that it can choose the interface it sends on).
std::vector<std::uint8_t> encode_lcm_small_message(std::uint32_t sequence, std::string_view channel,
                                                   std::span<const std::uint8_t> payload);

}  // namespace stiffrt::firmware_rt
