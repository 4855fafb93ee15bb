#pragma once
// The bus interface of the 1 kHz loop: non-blocking send, non-blocking batch
// receive into caller memory, statistics. Implementations allocate only in
// their constructors (open); send/receive never allocate, lock, block or throw.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "stiffrt/drivers/buses/can_frame.hpp"

namespace stiffrt::drivers {

enum class BusState : std::uint8_t { kActive, kWarning, kPassive, kBusOff };
std::string_view to_string(BusState s) noexcept;

// Error frame classes, in the order of the kernel's CAN_ERR_* bits 0..9.
enum class ErrorClass : std::uint8_t {
  kTxTimeout, kLostArbitration, kController, kProtocol, kTransceiver,
  kAck, kBusOff, kBusError, kRestarted, kErrorCounter,
};
inline constexpr std::size_t kErrorClassCount = 10;
std::string_view to_string(ErrorClass c) noexcept;

struct BusStats {
  std::uint64_t frames_out = 0;       // frames handed to the bus
  std::uint64_t frames_in = 0;        // data frames received (error frames not included)
  std::uint64_t tx_queue_full = 0;    // ENOBUFS/EAGAIN (or ring full) events, retries included
  std::uint64_t tx_dropped = 0;       // sends given up after the retry budget
  std::uint64_t tx_invalid = 0;       // frames refused because is_valid() was false
  std::uint64_t rx_overflow = 0;      // frames lost before we read them
  std::uint64_t rx_malformed = 0;     // undecodable input (bad packet, short read)
  std::uint64_t rx_foreign = 0;       // datagrams from a sender other than the configured peer (udp), dropped
  std::uint64_t io_errors = 0;        // other socket errors
  std::uint64_t error_frames = 0;     // error frames received, all classes
  std::array<std::uint64_t, kErrorClassCount> error_frames_by_class{};
  BusState state = BusState::kActive;
};

// Fold one received error frame into the statistics and the bus state, the way
// the kernel's CAN_ERR_* classes describe it (controller data[1] carries
// warning/passive/active, bus-off and restarted are classes of their own).
void apply_error_frame(const CanFrame& frame, BusStats& stats) noexcept;

enum class SendStatus : std::uint8_t {
  kOk,          // accepted by the bus
  kQueueFull,   // TX queue stayed full for the whole retry budget: frame dropped
  kInvalid,     // frame not valid for this bus (see is_valid, FD not enabled)
  kIoError,     // any other failure
};
std::string_view to_string(SendStatus s) noexcept;

class CanBus {
 public:
  virtual ~CanBus() = default;
  CanBus() = default;
  CanBus(const CanBus&) = delete;
  CanBus& operator=(const CanBus&) = delete;

  // Queue one frame for transmission; never blocks.
  virtual SendStatus send(const CanFrame& frame) noexcept = 0;
  // Move up to out.size() received frames into out; returns how many. Never
  // blocks; returns 0 when nothing is waiting. Sets frame.bus to bus_index().
  virtual std::size_t receive(std::span<CanFrame> out) noexcept = 0;

  virtual const BusStats& stats() const noexcept = 0;
  virtual bool fd_enabled() const noexcept = 0;
  // The URI or name the bus was opened with, for messages.
  virtual std::string_view name() const noexcept = 0;

  std::uint8_t bus_index() const noexcept { return bus_index_; }
  void set_bus_index(std::uint8_t index) noexcept { bus_index_ = index; }

 private:
  std::uint8_t bus_index_ = 0;
};

}  // namespace stiffrt::drivers
