// Damiao DM-J MIT mode behind the MotorProtocol seam (damiao_motor_protocol.hpp).
#include "stiffrt/drivers/protocols/damiao/damiao_motor_protocol.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace stiffrt::drivers {

using damiao::DamiaoCodec;

DamiaoMotorProtocol::DamiaoMotorProtocol(std::uint8_t esc_id, std::uint32_t reply_id, const MitRanges& ranges,
                                         damiao::FrameFormat format, double kd_Nm_s_per_rad)
    : esc_id_(esc_id), reply_id_(reply_id), ranges_(ranges), format_(format), kd_Nm_s_per_rad_(kd_Nm_s_per_rad) {
  if (esc_id < 1 || esc_id > 127) {
    throw std::invalid_argument("damiao: drive (ESC) id " + std::to_string(esc_id) + " outside 1..127");
  }
  if (reply_id > kStandardIdMask || reply_id == damiao::kRegisterCanId || reply_id == esc_id) {
    throw std::invalid_argument("damiao: reply (master) id " + std::to_string(reply_id) +
                                " must be an 11-bit id other than 0x7FF and the ESC id");
  }
  if (const auto why = check_ranges(ranges); !why.empty()) throw std::invalid_argument("damiao: " + std::string(why));
}

FeedbackClaim DamiaoMotorProtocol::claim(const CanFrame& f) const noexcept {
  FeedbackClaim c;
  if (f.extended || f.rtr || f.error || f.id != reply_id_) return c;
  // A register reply comes from the same id: [ESC lo, ESC hi, 0x33|0x55, RID, value].
  // A state reply starts the same only when disabled, ESC id < 16 and the
  // position is at -PMAX: treated as a register reply, not feedback.
  damiao::RegisterFrame reg;
  if (DamiaoCodec::decode_register(f, reg) && reg.esc_id == esc_id_ &&
      (reg.op == damiao::RegisterOp::kRead || reg.op == damiao::RegisterOp::kWrite)) {
    return c;
  }
  c.is_feedback = true;
  c.drive_id = esc_id_;  // routed by the CAN id
  return c;
}

FeedbackStatus DamiaoMotorProtocol::decode_feedback(const CanFrame& f, DriveFeedback& out) const noexcept {
  damiao::Reply r;
  const DecodeStatus s = DamiaoCodec::decode_reply(f, ranges_, r);
  if (s == DecodeStatus::kWrongLength) return FeedbackStatus::kWrongLength;
  if (s != DecodeStatus::kOk) return FeedbackStatus::kWrongKind;
  out = DriveFeedback{};
  out.drive_id = esc_id_;
  out.position_rad = r.position_rad;
  out.velocity_rad_s = r.velocity_rad_s;
  out.torque_Nm = r.torque_Nm;
  out.has_status = true;
  out.temperature_C = r.mos_temperature_C;
  out.has_rotor_temperature = true;
  out.rotor_temperature_C = r.rotor_temperature_C;
  out.status_word = r.status;
  out.error_code = damiao::is_fault_status(r.status) ? r.status : 0;
  out.operational = r.status == static_cast<std::uint8_t>(damiao::Status::kEnabled);
  out.fd = f.fd;
  return FeedbackStatus::kOk;
}

CommandStatus DamiaoMotorProtocol::encode_torque(double torque_Nm, CanFrame& out) const noexcept {
  MitCommand c;
  c.position_rad = std::clamp(0.0, ranges_.position_min_rad, ranges_.position_max_rad);
  c.velocity_rad_s = std::clamp(0.0, ranges_.velocity_min_rad_s, ranges_.velocity_max_rad_s);
  c.kp_Nm_per_rad = ranges_.kp_min_Nm_per_rad;
  c.kd_Nm_s_per_rad = kd_Nm_s_per_rad_;
  c.torque_Nm = torque_Nm;
  switch (DamiaoCodec::encode_command(esc_id_, c, ranges_, format_, out)) {
    case EncodeStatus::kOk: return CommandStatus::kOk;
    case EncodeStatus::kClamped: return CommandStatus::kClamped;
    case EncodeStatus::kNonFinite: return CommandStatus::kNonFinite;
  }
  return CommandStatus::kNonFinite;
}

std::size_t DamiaoMotorProtocol::enable_frames(std::span<CanFrame> out, const DriveFeedback* /*last*/,
                                               std::uint64_t /*tick*/) const noexcept {
  if (out.empty()) return 0;
  DamiaoCodec::encode_special(esc_id_, MitSpecial::kEnterMotorMode, format_, out[0]);
  return 1;
}

std::size_t DamiaoMotorProtocol::disable_frames(std::span<CanFrame> out) const noexcept {
  if (out.empty()) return 0;
  DamiaoCodec::encode_special(esc_id_, MitSpecial::kExitMotorMode, format_, out[0]);
  return 1;
}

std::size_t DamiaoMotorProtocol::set_zero_frames(std::span<CanFrame> out) const noexcept {
  if (out.empty()) return 0;
  DamiaoCodec::encode_special(esc_id_, MitSpecial::kSetZero, format_, out[0]);
  return 1;
}

std::size_t DamiaoMotorProtocol::frames_per_tick(std::span<WireFrame> out) const noexcept {
  if (out.size() < 2) return 0;
  out[0] = {8, false, format_.fd, format_.brs};  // command
  out[1] = {8, false, format_.fd, format_.brs};  // the state reply, assumed in the command's format
  return 2;
}

double DamiaoMotorProtocol::max_abs_torque_Nm() const noexcept {
  return std::max(std::abs(ranges_.torque_min_Nm), std::abs(ranges_.torque_max_Nm));
}

FeedbackResolution DamiaoMotorProtocol::feedback_resolution() const noexcept {
  return {(ranges_.position_max_rad - ranges_.position_min_rad) / 65535.0,
          (ranges_.velocity_max_rad_s - ranges_.velocity_min_rad_s) / 4095.0};
}

std::string_view DamiaoMotorProtocol::status_name(std::uint8_t /*error_code*/, std::uint16_t status_word) const noexcept {
  return damiao::status_name(static_cast<std::uint8_t>(status_word & 0xF));
}

}  // namespace stiffrt::drivers
