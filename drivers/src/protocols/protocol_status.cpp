#include "stiffrt/drivers/protocols/protocol_status.hpp"

namespace stiffrt::drivers {

std::string_view to_string(CommandStatus s) noexcept {
  switch (s) {
    case CommandStatus::kOk: return "ok";
    case CommandStatus::kClamped: return "clamped";
    case CommandStatus::kNonFinite: return "non-finite";
  }
  return "?";
}

std::string_view to_string(FeedbackStatus s) noexcept {
  switch (s) {
    case FeedbackStatus::kOk: return "ok";
    case FeedbackStatus::kWrongLength: return "wrong length";
    case FeedbackStatus::kWrongKind: return "wrong frame kind";
  }
  return "?";
}

}  // namespace stiffrt::drivers
