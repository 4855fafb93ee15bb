#include "stiffrt/firmware_rt/safety/mode_command.hpp"

namespace stiffrt::firmware_rt {

TransitionResult apply_mode_command(SafetyStateMachine& safety, const ValidatedCommand& command,
                                    std::int64_t tick) noexcept {
  std::optional<Trigger> trigger;
  if (command.kind == CommandKind::kReset) {
    trigger = Trigger::kReset;
  } else if (command.kind == CommandKind::kRequestMode) {
    trigger = trigger_for_requested_mode(command.mode);
  }
  if (!trigger) return {false, safety.mode(), safety.mode(), "not a mode command"};
  ReasonText reason;
  reason.assign("operator command seq ");
  reason.append_int(command.seq);
  return safety.handle(*trigger, reason.view(), tick);
}

}  // namespace stiffrt::firmware_rt
