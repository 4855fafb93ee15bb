#include "stiffrt/drivers/buses/can_bus.hpp"

#include <algorithm>

namespace stiffrt::drivers {

bool same_on_wire(const CanFrame& a, const CanFrame& b) noexcept {
  if (a.id != b.id || a.len != b.len || a.extended != b.extended || a.rtr != b.rtr ||
      a.error != b.error || a.fd != b.fd || a.fd_flags != b.fd_flags) {
    return false;
  }
  if (a.rtr) return true;  // an RTR frame has no payload on the wire
  const std::size_t n = std::min<std::size_t>(a.len, kFdMaxLen);
  return std::equal(a.data.begin(), a.data.begin() + static_cast<std::ptrdiff_t>(n), b.data.begin());
}

std::string_view to_string(BusState s) noexcept {
  switch (s) {
    case BusState::kActive: return "active";
    case BusState::kWarning: return "warning";
    case BusState::kPassive: return "passive";
    case BusState::kBusOff: return "bus-off";
  }
  return "?";
}

std::string_view to_string(ErrorClass c) noexcept {
  switch (c) {
    case ErrorClass::kTxTimeout: return "tx-timeout";
    case ErrorClass::kLostArbitration: return "lost-arbitration";
    case ErrorClass::kController: return "controller";
    case ErrorClass::kProtocol: return "protocol";
    case ErrorClass::kTransceiver: return "transceiver";
    case ErrorClass::kAck: return "no-ack";
    case ErrorClass::kBusOff: return "bus-off";
    case ErrorClass::kBusError: return "bus-error";
    case ErrorClass::kRestarted: return "restarted";
    case ErrorClass::kErrorCounter: return "error-counter";
  }
  return "?";
}

std::string_view to_string(SendStatus s) noexcept {
  switch (s) {
    case SendStatus::kOk: return "ok";
    case SendStatus::kQueueFull: return "tx queue full";
    case SendStatus::kInvalid: return "invalid frame";
    case SendStatus::kIoError: return "i/o error";
  }
  return "?";
}

namespace {
// Controller status bits in data[1] of a CAN_ERR_CRTL frame (linux/can/error.h).
constexpr std::uint8_t kCtrlRxOverflow = 0x01;
constexpr std::uint8_t kCtrlTxOverflow = 0x02;
constexpr std::uint8_t kCtrlWarning = 0x04 | 0x08;
constexpr std::uint8_t kCtrlPassive = 0x10 | 0x20;
constexpr std::uint8_t kCtrlActive = 0x40;
constexpr std::uint32_t kClassController = 0x004;
constexpr std::uint32_t kClassBusOff = 0x040;
constexpr std::uint32_t kClassRestarted = 0x100;
}  // namespace

void apply_error_frame(const CanFrame& frame, BusStats& stats) noexcept {
  ++stats.error_frames;
  for (std::size_t bit = 0; bit < kErrorClassCount; ++bit) {
    if (frame.id & (1u << bit)) ++stats.error_frames_by_class[bit];
  }
  if (frame.id & kClassController) {
    const std::uint8_t ctrl = frame.len > 1 ? frame.data[1] : 0;
    if (ctrl & (kCtrlRxOverflow | kCtrlTxOverflow)) ++stats.rx_overflow;
    // The controller reports each change of level (also on the way down);
    // only a restart or an explicit "active" leaves bus-off.
    if (ctrl & kCtrlActive) {
      stats.state = BusState::kActive;
    } else if (stats.state != BusState::kBusOff) {
      if (ctrl & kCtrlPassive) {
        stats.state = BusState::kPassive;
      } else if (ctrl & kCtrlWarning) {
        stats.state = BusState::kWarning;
      }
    }
  }
  if (frame.id & kClassBusOff) stats.state = BusState::kBusOff;
  if (frame.id & kClassRestarted) stats.state = BusState::kActive;
}

}  // namespace stiffrt::drivers
