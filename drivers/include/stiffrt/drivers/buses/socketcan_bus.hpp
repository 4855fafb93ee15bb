#pragma once
// A raw SocketCAN socket on a Linux CAN interface (can0, vcan0). Non-blocking;
// CAN FD when asked; receive filters; error frames folded into the statistics
// and bus state (and delivered, so that logs keep them); ENOBUFS/EAGAIN
// counted and retried within a fixed budget without sleeping; receive
// timestamps (SO_TIMESTAMP) and kernel drop counts (SO_RXQ_OVFL).
// Compiles everywhere Linux headers exist; on a kernel without AF_CAN the
// constructor throws BusOpenError(kNoAfCan) with a clear message.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "stiffrt/drivers/buses/bus_error.hpp"
#include "stiffrt/drivers/buses/can_bus.hpp"

namespace stiffrt::drivers {

// Accept a frame when (received_id & mask) == (id & mask); extended selects
// 29-bit ids; invert accepts the frames that do not match.
struct CanFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;
  bool extended = false;
  bool invert = false;
};

struct SocketCanOptions {
  bool fd = false;                    // CAN_RAW_FD_FRAMES: send and receive CAN FD
  std::vector<CanFilter> filters;     // empty: receive everything
  bool error_frames = true;           // CAN_RAW_ERR_FILTER = every error class
  std::uint32_t tx_retry_budget = 8;  // extra write() attempts on a full TX queue
};

class SocketCanBus final : public CanBus {
 public:
  // Start-up: throws BusOpenError naming the interface and the cause.
  SocketCanBus(std::string interface, SocketCanOptions options = {});
  ~SocketCanBus() override;

  SendStatus send(const CanFrame& frame) noexcept override;
  std::size_t receive(std::span<CanFrame> out) noexcept override;
  const BusStats& stats() const noexcept override { return stats_; }
  bool fd_enabled() const noexcept override { return options_.fd; }
  std::string_view name() const noexcept override { return name_; }
  // The socket, for poll()/epoll in non-real-time code (never read from it).
  int native_handle() const noexcept { return fd_; }

 private:
  std::string interface_;
  std::string name_;
  SocketCanOptions options_;
  int fd_ = -1;
  std::uint32_t kernel_drops_seen_ = 0;
  BusStats stats_;
};

// Conversions to and from the kernel's struct can_frame / canfd_frame bytes
// (native layout), used by SocketCanBus and testable without AF_CAN.
inline constexpr std::size_t kSocketCanMtu = 16;    // sizeof(struct can_frame)
inline constexpr std::size_t kSocketCanFdMtu = 72;  // sizeof(struct canfd_frame)
// Returns the number of bytes to write (16 or 72), 0 for an invalid frame.
std::size_t to_socketcan(const CanFrame& frame, std::span<std::uint8_t, kSocketCanFdMtu> out) noexcept;
// `bytes` is what read() returned (16 or 72 bytes); false when malformed.
bool from_socketcan(std::span<const std::uint8_t> bytes, CanFrame& out) noexcept;

}  // namespace stiffrt::drivers
