#pragma once
// The cannelloni packet format (CAN over UDP):
//   version (1 byte, = 2) | op code (1 byte, 0 = data) | sequence number (1 byte)
//   | frame count (2 bytes, big-endian) | frames...
// each frame: can_id (4 bytes big-endian, EFF 0x80000000 / RTR 0x40000000 /
// ERR 0x20000000 flags kept) | len (1 byte; bit 0x80 = CAN FD, then one FD
// flags byte) | data (len & 0x7F bytes; RTR frames carry none).
// Encoder and decoder never allocate and never read or write out of bounds.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "stiffrt/drivers/buses/can_frame.hpp"

namespace stiffrt::drivers {

inline constexpr std::uint8_t kCannelloniVersion = 2;
inline constexpr std::uint8_t kCannelloniOpData = 0;
inline constexpr std::size_t kCannelloniHeaderBytes = 5;
// Largest encoding of one frame: id 4 + len 1 + FD flags 1 + 64 data.
inline constexpr std::size_t kCannelloniMaxFrameBytes = 70;

// Bytes one frame takes in a packet.
std::size_t cannelloni_frame_bytes(const CanFrame& frame) noexcept;

// Writes a data packet holding `frames`; returns its size, or 0 when out is
// too small, a frame is invalid, or there are more than 65535 frames.
std::size_t cannelloni_encode(std::span<const CanFrame> frames, std::uint8_t sequence,
                              std::span<std::uint8_t> out) noexcept;

// The error text for a well-formed packet that holds more frames than `out`.
inline constexpr std::string_view kCannelloniTooManyFrames = "packet holds more frames than the receive buffer";

struct CannelloniDecoded {
  std::size_t frames = 0;       // frames written to out
  std::uint8_t sequence = 0;
  std::string_view error;       // empty when the packet was well formed
  bool ok() const noexcept { return error.empty(); }
};

// Decodes a whole packet into out. A malformed packet (bad version/op code,
// truncated, bad length, trailing bytes, more frames than out holds) gives an
// error and frames = 0: nothing from it is used.
CannelloniDecoded cannelloni_decode(std::span<const std::uint8_t> packet, std::span<CanFrame> out) noexcept;

}  // namespace stiffrt::drivers
