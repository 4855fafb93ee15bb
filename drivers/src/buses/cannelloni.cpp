#include "stiffrt/drivers/buses/cannelloni.hpp"

namespace stiffrt::drivers {
namespace {
constexpr std::uint32_t kEff = 0x80000000u;
constexpr std::uint32_t kRtr = 0x40000000u;
constexpr std::uint32_t kErr = 0x20000000u;
constexpr std::uint8_t kFdLenBit = 0x80;

bool frame_ok(const CanFrame& f) noexcept {
  if (f.error) return !f.fd && !f.rtr && f.len <= 8 && (f.id & ~kExtendedIdMask) == 0;
  return is_valid(f);
}
}  // namespace

std::size_t cannelloni_frame_bytes(const CanFrame& f) noexcept {
  return 4 + 1 + (f.fd ? 1 : 0) + (f.rtr ? 0 : f.len);
}

std::size_t cannelloni_encode(std::span<const CanFrame> frames, std::uint8_t sequence,
                              std::span<std::uint8_t> out) noexcept {
  if (frames.size() > 0xFFFF || out.size() < kCannelloniHeaderBytes) return 0;
  std::size_t n = 0;
  out[n++] = kCannelloniVersion;
  out[n++] = kCannelloniOpData;
  out[n++] = sequence;
  out[n++] = static_cast<std::uint8_t>(frames.size() >> 8);
  out[n++] = static_cast<std::uint8_t>(frames.size() & 0xFF);
  for (const CanFrame& f : frames) {
    if (!frame_ok(f) || out.size() - n < cannelloni_frame_bytes(f)) return 0;
    const std::uint32_t id = f.id | (f.extended ? kEff : 0u) | (f.rtr ? kRtr : 0u) | (f.error ? kErr : 0u);
    out[n++] = static_cast<std::uint8_t>(id >> 24);
    out[n++] = static_cast<std::uint8_t>(id >> 16);
    out[n++] = static_cast<std::uint8_t>(id >> 8);
    out[n++] = static_cast<std::uint8_t>(id);
    out[n++] = static_cast<std::uint8_t>(f.len | (f.fd ? kFdLenBit : 0));
    if (f.fd) out[n++] = f.fd_flags;
    if (!f.rtr) {
      for (std::size_t i = 0; i < f.len; ++i) out[n++] = f.data[i];
    }
  }
  return n;
}

CannelloniDecoded cannelloni_decode(std::span<const std::uint8_t> p, std::span<CanFrame> out) noexcept {
  CannelloniDecoded r;
  auto fail = [&](std::string_view why) {
    r.frames = 0;
    r.error = why;
    return r;
  };
  if (p.size() < kCannelloniHeaderBytes) return fail("packet shorter than the 5-byte header");
  if (p[0] != kCannelloniVersion) return fail("unsupported cannelloni version (expected 2)");
  if (p[1] != kCannelloniOpData) return fail("not a data packet (op code is not 0)");
  r.sequence = p[2];
  const std::size_t count = (std::size_t{p[3]} << 8) | p[4];
  if (count > out.size()) return fail(kCannelloniTooManyFrames);
  std::size_t i = kCannelloniHeaderBytes;
  for (std::size_t k = 0; k < count; ++k) {
    if (p.size() - i < 5) return fail("packet truncated inside a frame header");
    const std::uint32_t id = (std::uint32_t{p[i]} << 24) | (std::uint32_t{p[i + 1]} << 16) |
                             (std::uint32_t{p[i + 2]} << 8) | p[i + 3];
    const std::uint8_t len_byte = p[i + 4];
    i += 5;
    CanFrame f;
    f.fd = (len_byte & kFdLenBit) != 0;
    f.len = len_byte & 0x7F;
    f.error = (id & kErr) != 0;
    f.extended = (id & kEff) != 0;
    f.rtr = (id & kRtr) != 0;
    if (f.error && (f.extended || f.rtr)) return fail("error frame with EFF/RTR flags");
    f.id = id & (f.extended || f.error ? kExtendedIdMask : kStandardIdMask);
    if ((id & ~(kEff | kRtr | kErr)) != f.id) return fail("id does not fit its 11/29-bit format");
    if (f.fd) {
      if (p.size() - i < 1) return fail("packet truncated before the CAN FD flags byte");
      f.fd_flags = p[i++];
      if (f.fd_flags & ~(kFdFlagBrs | kFdFlagEsi)) return fail("unknown CAN FD flags");
    }
    if (!frame_ok(f)) return fail("frame length not valid for its kind");
    if (!f.rtr) {
      if (p.size() - i < f.len) return fail("packet truncated inside frame data");
      for (std::size_t b = 0; b < f.len; ++b) f.data[b] = p[i + b];
      i += f.len;
    }
    out[k] = f;
  }
  if (i != p.size()) return fail("trailing bytes after the last frame");
  r.frames = count;
  return r;
}

}  // namespace stiffrt::drivers
