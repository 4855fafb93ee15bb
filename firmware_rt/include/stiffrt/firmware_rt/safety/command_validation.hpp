#pragma once
// Validation of operator commands (command.lcm) before they may reach the RT
// loop: Kc must be finite, symmetric positive definite, of the configured task
// dimension and within the configured bounds; a disturbance direction must be
// finite and non-zero (it is normalised here); a mode request must name a
// requestable mode (hold, active, shutdown). Whether the request is legal in
// the current mode is decided by the SafetyStateMachine on the RT side.
#include <array>
#include <cstdint>
#include <string>

#include "stiffrt/firmware_rt/telemetry/events.hpp"
#include "stiffrt/firmware_rt/tick/spsc_ring.hpp"
#include "stiffrt/firmware_rt/safety/stiffness_check.hpp"

namespace stiffrt_lcm {
class command;
}

namespace stiffrt::firmware_rt {

enum class CommandKind : std::uint8_t {
  kSetStiffness = 1,
  kSetDisturbanceDirection = 2,
  kRequestMode = 3,
  kReset = 4,
};
const char* to_string(CommandKind kind) noexcept;

// What the RT loop receives: fixed size, already checked.
struct ValidatedCommand {
  std::int64_t seq = 0;
  CommandKind kind = CommandKind::kReset;
  std::int32_t m = 0;
  std::array<double, kMaxTaskDim * kMaxTaskDim> stiffness{};  // row-major m x m [N/m | N·m/rad]
  std::array<double, kMaxTaskDim> direction{};                  // unit vector, m entries
  Mode mode = Mode::kHold;                                      // kRequestMode only

  StiffnessMatrix stiffness_matrix() const;
  TaskVector direction_vector() const;
};

inline constexpr std::size_t kCommandRingCapacity = 64;
using CommandRing = SpscRing<ValidatedCommand, kCommandRingCapacity>;

struct CommandLimits {
  int task_dim = 3;  // m of controller.stiffness
  StiffnessBounds stiffness;
};

struct CommandCheck {
  bool accepted = false;
  ValidatedCommand command;
  std::string rejection;  // why not, when !accepted
};

CommandCheck validate_command(const stiffrt_lcm::command& message, const CommandLimits& limits);

}  // namespace stiffrt::firmware_rt
