#include "stiffrt/drivers/protocols/cia402/cia402_codec.hpp"

#include <algorithm>
#include <cmath>

namespace stiffrt::drivers {

std::string_view to_string(Cia402State s) noexcept {
  switch (s) {
    case Cia402State::kNotReadyToSwitchOn: return "not ready to switch on";
    case Cia402State::kSwitchOnDisabled: return "switch on disabled";
    case Cia402State::kReadyToSwitchOn: return "ready to switch on";
    case Cia402State::kSwitchedOn: return "switched on";
    case Cia402State::kOperationEnabled: return "operation enabled";
    case Cia402State::kQuickStopActive: return "quick stop active";
    case Cia402State::kFaultReactionActive: return "fault reaction active";
    case Cia402State::kFault: return "fault";
  }
  return "?";
}

Cia402State Cia402Codec::state_of(std::uint16_t sw) noexcept {
  // Masks 0x4F / 0x6F as CiA 402 defines them.
  if ((sw & 0x4F) == 0x08) return Cia402State::kFault;
  if ((sw & 0x4F) == 0x0F) return Cia402State::kFaultReactionActive;
  if ((sw & 0x4F) == 0x40) return Cia402State::kSwitchOnDisabled;
  if ((sw & 0x6F) == 0x21) return Cia402State::kReadyToSwitchOn;
  if ((sw & 0x6F) == 0x23) return Cia402State::kSwitchedOn;
  if ((sw & 0x6F) == 0x27) return Cia402State::kOperationEnabled;
  if ((sw & 0x6F) == 0x07) return Cia402State::kQuickStopActive;
  return Cia402State::kNotReadyToSwitchOn;
}

std::uint16_t Cia402Codec::controlword_toward_enabled(Cia402State s, bool reset_edge) noexcept {
  switch (s) {
    case Cia402State::kSwitchOnDisabled: return kControlShutdown;
    case Cia402State::kReadyToSwitchOn: return kControlSwitchOn;
    case Cia402State::kSwitchedOn: return kControlEnableOperation;
    case Cia402State::kOperationEnabled: return kControlEnableOperation;
    case Cia402State::kQuickStopActive: return kControlDisableVoltage;  // back to switch on disabled
    case Cia402State::kFault: return reset_edge ? kControlFaultReset : kControlDisableVoltage;
    case Cia402State::kFaultReactionActive: return kControlDisableVoltage;
    case Cia402State::kNotReadyToSwitchOn: return kControlDisableVoltage;
  }
  return kControlDisableVoltage;
}

void Cia402Codec::encode_nmt(NmtCommand command, std::uint8_t node_id, CanFrame& out) noexcept {
  out = CanFrame{};
  out.id = kCanopenNmtId;
  out.len = 2;
  out.data[0] = static_cast<std::uint8_t>(command);
  out.data[1] = node_id;
}

void Cia402Codec::encode_sync(CanFrame& out) noexcept {
  out = CanFrame{};
  out.id = kCanopenSyncId;
  out.len = 0;
}

void Cia402Codec::encode_rpdo1(std::uint8_t node_id, std::uint16_t controlword, std::int16_t torque,
                               CanFrame& out) noexcept {
  out = CanFrame{};
  out.id = kCanopenRpdo1Base + (node_id & 0x7F);
  out.len = 4;
  const auto t = static_cast<std::uint16_t>(torque);
  out.data[0] = static_cast<std::uint8_t>(controlword & 0xFF);
  out.data[1] = static_cast<std::uint8_t>(controlword >> 8);
  out.data[2] = static_cast<std::uint8_t>(t & 0xFF);
  out.data[3] = static_cast<std::uint8_t>(t >> 8);
}

CommandStatus Cia402Codec::torque_to_permille(double torque_Nm, double rated_torque_Nm, std::int16_t max_permille,
                                             std::int16_t& out) noexcept {
  if (!std::isfinite(torque_Nm) || !(rated_torque_Nm > 0.0)) {
    out = 0;
    return CommandStatus::kNonFinite;
  }
  const double limit = std::clamp<double>(std::abs(static_cast<double>(max_permille)), 0.0, 32767.0);
  const double pm = torque_Nm / rated_torque_Nm * 1000.0;
  const double clamped = std::clamp(pm, -limit, limit);
  out = static_cast<std::int16_t>(std::lround(clamped));
  return clamped != pm ? CommandStatus::kClamped : CommandStatus::kOk;
}

FeedbackStatus Cia402Codec::decode_tpdo1(const CanFrame& f, Cia402Feedback& out) noexcept {
  if (f.extended || f.rtr || f.error || f.fd) return FeedbackStatus::kWrongKind;
  if (f.id <= kCanopenTpdo1Base || f.id > kCanopenTpdo1Base + 0x7F) return FeedbackStatus::kWrongKind;
  if (f.len != 8) return FeedbackStatus::kWrongLength;
  const auto& d = f.data;
  out.node_id = static_cast<std::uint8_t>(f.id - kCanopenTpdo1Base);
  out.statusword = static_cast<std::uint16_t>(d[0] | (d[1] << 8));
  out.position_counts = static_cast<std::int32_t>(static_cast<std::uint32_t>(d[2]) | (static_cast<std::uint32_t>(d[3]) << 8) |
                                                  (static_cast<std::uint32_t>(d[4]) << 16) |
                                                  (static_cast<std::uint32_t>(d[5]) << 24));
  out.torque_permille = static_cast<std::int16_t>(static_cast<std::uint16_t>(d[6] | (d[7] << 8)));
  return FeedbackStatus::kOk;
}

}  // namespace stiffrt::drivers
