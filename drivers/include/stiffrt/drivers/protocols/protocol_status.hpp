#pragma once
// Protocol-neutral outcomes of the MotorProtocol seam (motor_protocol.hpp):
// what the joint map and the loop need to know about one command or one
// feedback frame, whatever the drive speaks. Each protocol maps its own
// codec's cases onto these (MIT: mit_motor_protocol.cpp, whose codec keeps
// its MIT-only cases such as a special enter/exit/zero frame; CiA 402:
// cia402_codec.hpp, which has none of its own).
#include <cstdint>
#include <string_view>

namespace stiffrt::drivers {

enum class CommandStatus : std::uint8_t {
  kOk,
  kClamped,    // the command was outside what the protocol can carry and was clamped
  kNonFinite,  // NaN/inf: the protocol's limp (zero-torque) command was sent instead
};

enum class FeedbackStatus : std::uint8_t {
  kOk,
  kWrongLength,  // not a length this protocol's feedback has
  kWrongKind,    // not this protocol's feedback frame (id, extended, RTR, error, FD, ...)
};

std::string_view to_string(CommandStatus s) noexcept;
std::string_view to_string(FeedbackStatus s) noexcept;

}  // namespace stiffrt::drivers
