#pragma once
// One CAN or CAN FD frame, fixed size, so that buffers of frames can be
// preallocated and copied without touching the heap.
#include <array>
#include <cstddef>
#include <cstdint>

namespace stiffrt::drivers {

// CAN FD flags (the kernel's CANFD_BRS / CANFD_ESI bits).
inline constexpr std::uint8_t kFdFlagBrs = 0x01;  // bit-rate switch
inline constexpr std::uint8_t kFdFlagEsi = 0x02;  // error state indicator
// The kernel's CANFD_FDF ("this is a CAN FD frame"), which kernels since 6.0
// set on every received FD frame and candump prints in the flags nibble. A
// CanFrame says the same with `fd`, so fd_flags never holds it; the candump
// and socketcan code add it on the way out and drop it on the way in.
inline constexpr std::uint8_t kFdFlagFdf = 0x04;

inline constexpr std::uint32_t kStandardIdMask = 0x7FFu;
inline constexpr std::uint32_t kExtendedIdMask = 0x1FFFFFFFu;
inline constexpr std::size_t kClassicalMaxLen = 8;
inline constexpr std::size_t kFdMaxLen = 64;

struct CanFrame {
  std::uint32_t id = 0;        // 11-bit (standard) or 29-bit (extended) id; for an
                               // error frame the error class bits (CAN_ERR_*)
  std::uint8_t len = 0;        // data length in bytes; for RTR the requested length
  bool extended = false;       // 29-bit id
  bool rtr = false;            // remote transmission request (classical only)
  bool error = false;          // error frame reported by the controller/driver
  bool fd = false;             // CAN FD frame
  std::uint8_t fd_flags = 0;   // kFdFlagBrs | kFdFlagEsi (FD only)
  std::uint8_t bus = 0;        // index of the bus it came from / goes to
  std::int64_t timestamp_ns = 0;  // receive time (CLOCK_REALTIME for socketcan,
                                  // virtual time for loopback), 0 if unknown
  std::array<std::uint8_t, kFdMaxLen> data{};
};

// The data lengths CAN FD allows (0..8, 12, 16, 20, 24, 32, 48, 64).
constexpr bool is_valid_fd_length(std::size_t len) noexcept {
  return len <= 8 || len == 12 || len == 16 || len == 20 || len == 24 || len == 32 ||
         len == 48 || len == 64;
}

// A frame a bus may carry: id fits its width, length fits its kind, no RTR on FD.
constexpr bool is_valid(const CanFrame& f) noexcept {
  const std::uint32_t mask = f.extended || f.error ? kExtendedIdMask : kStandardIdMask;
  if ((f.id & ~mask) != 0) return false;
  if (f.fd) return !f.rtr && is_valid_fd_length(f.len);
  return f.len <= kClassicalMaxLen && f.fd_flags == 0;
}

// Frames compare equal on everything that travels on the wire (id, flags,
// length, payload); timestamp and bus index are local bookkeeping.
bool same_on_wire(const CanFrame& a, const CanFrame& b) noexcept;

}  // namespace stiffrt::drivers
