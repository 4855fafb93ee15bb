#pragma once
// Applies an operator's mode command (request_mode / reset) that came
// through the CommandRing to the safety state machine. Legality is decided
// by the state machine's table alone; a request that is illegal in the
// current mode is rejected there and shows up as a rejected_request event
// naming the command's sequence number. RT-safe.
#include <cstdint>

#include "stiffrt/firmware_rt/safety/command_validation.hpp"
#include "stiffrt/firmware_rt/safety/safety_state_machine.hpp"

namespace stiffrt::firmware_rt {

// For kRequestMode and kReset; any other kind is not a mode command and is
// returned as rejected without touching the state machine.
TransitionResult apply_mode_command(SafetyStateMachine& safety, const ValidatedCommand& command,
                                    std::int64_t tick) noexcept;

}  // namespace stiffrt::firmware_rt
