#pragma once
// Fixed-size event records (mode changes, faults, rejected requests and
// commands). They travel through SPSC rings to the telemetry thread and are
// published on the EVENT channel; the numeric values match event.lcm.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "stiffrt/firmware_rt/tick/spsc_ring.hpp"

namespace stiffrt::firmware_rt {

enum class Mode : std::uint8_t { kBoot = 0, kConnect = 1, kHold = 2, kActive = 3, kFault = 4, kShutdown = 5 };
inline constexpr std::size_t kModeCount = 6;

enum class EventKind : std::uint8_t {
  kTransition = 1,
  kRejectedRequest = 2,
  kFaultWhileLatched = 3,
  kRejectedCommand = 4,
  kAcceptedCommand = 5,
  kWarning = 6,
};

const char* to_string(Mode mode) noexcept;
const char* to_string(EventKind kind) noexcept;

// Reason text stored inline (no heap); longer text is cut at kCapacity - 1.
struct ReasonText {
  static constexpr std::size_t kCapacity = 160;
  char text[kCapacity] = {};
  std::size_t length = 0;

  void assign(std::string_view s) noexcept;
  void append(std::string_view s) noexcept;
  // Number formatting without heap (std::to_chars), for RT-side reasons.
  void append_int(long long v) noexcept;
  void append_number(double v) noexcept;  // shortest round-trip form, e.g. 3.2, 1e-05, nan
  std::string_view view() const noexcept { return {text, length}; }
};

struct EventSample {
  std::int64_t tick = -1;  // -1: raised outside the RT loop
  EventKind kind = EventKind::kTransition;
  Mode from_mode = Mode::kBoot;
  Mode mode = Mode::kBoot;
  ReasonText reason;
};

inline constexpr std::size_t kEventRingCapacity = 256;
using EventRing = SpscRing<EventSample, kEventRingCapacity>;

}  // namespace stiffrt::firmware_rt
