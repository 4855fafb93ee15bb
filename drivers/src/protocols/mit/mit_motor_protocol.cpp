#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "stiffrt/drivers/protocols/mit/mit_motor_protocol.hpp"

namespace stiffrt::drivers {

MitMotorProtocol::MitMotorProtocol(std::uint8_t drive_id, std::uint32_t host_id, const MitRanges& ranges,
                                   std::uint8_t reply_len, double kd_Nm_s_per_rad)
    : drive_id_(drive_id), host_id_(host_id), ranges_(ranges), reply_len_(reply_len),
      kd_Nm_s_per_rad_(kd_Nm_s_per_rad) {
  if (drive_id < 1 || drive_id > 127) {
    throw std::invalid_argument("mit: drive id " + std::to_string(drive_id) + " outside 1..127");
  }
  if (host_id > kStandardIdMask) {
    throw std::invalid_argument("mit: host id " + std::to_string(host_id) + " is not an 11-bit id");
  }
  if (!is_mit_reply_length(reply_len)) {
    throw std::invalid_argument("mit: reply length " + std::to_string(reply_len) + " must be 6, 7 or 8");
  }
  if (const auto why = check_ranges(ranges); !why.empty()) {
    throw std::invalid_argument("mit: " + std::string(why));
  }
}

FeedbackClaim MitMotorProtocol::claim(const CanFrame& f) const noexcept {
  FeedbackClaim c;
  if (f.extended || f.rtr || f.error || f.fd || f.id != host_id_) return c;
  c.is_feedback = true;
  if (f.len >= 1) c.drive_id = f.data[0];  // the reply names its drive in data[0]
  return c;
}

namespace {

FeedbackStatus neutral(DecodeStatus s) noexcept {
  switch (s) {
    case DecodeStatus::kOk: return FeedbackStatus::kOk;
    case DecodeStatus::kWrongLength: return FeedbackStatus::kWrongLength;
    case DecodeStatus::kWrongKind:
    case DecodeStatus::kSpecial:  // an enter/exit/zero frame is not feedback
      return FeedbackStatus::kWrongKind;
  }
  return FeedbackStatus::kWrongKind;
}

CommandStatus neutral(EncodeStatus s) noexcept {
  switch (s) {
    case EncodeStatus::kOk: return CommandStatus::kOk;
    case EncodeStatus::kClamped: return CommandStatus::kClamped;
    case EncodeStatus::kNonFinite: return CommandStatus::kNonFinite;
  }
  return CommandStatus::kNonFinite;
}

}  // namespace

FeedbackStatus MitMotorProtocol::decode_feedback(const CanFrame& f, DriveFeedback& out) const noexcept {
  MitReply r;
  const DecodeStatus s = MitCodec::decode_reply(f, ranges_, r);
  if (s != DecodeStatus::kOk) return neutral(s);
  out.drive_id = r.drive_id;
  out.position_rad = r.position_rad;
  out.velocity_rad_s = r.velocity_rad_s;
  out.torque_Nm = r.torque_Nm;
  out.has_status = r.has_status;
  out.temperature_C = r.temperature_C;
  out.error_code = r.error_code;
  out.has_bus_voltage = r.has_bus_voltage;
  out.bus_voltage_V = r.bus_voltage_V;
  return FeedbackStatus::kOk;
}

CommandStatus MitMotorProtocol::encode_torque(double torque_Nm, CanFrame& out) const noexcept {
  MitCommand c;
  c.drive_id = drive_id_;
  // Pure torque: position/velocity are irrelevant with kp = 0; optional
  // drive-side damping around zero velocity.
  c.position_rad = std::clamp(0.0, ranges_.position_min_rad, ranges_.position_max_rad);
  c.velocity_rad_s = std::clamp(0.0, ranges_.velocity_min_rad_s, ranges_.velocity_max_rad_s);
  c.kp_Nm_per_rad = ranges_.kp_min_Nm_per_rad;
  c.kd_Nm_s_per_rad = kd_Nm_s_per_rad_;
  c.torque_Nm = torque_Nm;
  return neutral(MitCodec::encode_command(c, ranges_, out));
}

std::size_t MitMotorProtocol::enable_frames(std::span<CanFrame> out, const DriveFeedback* /*last*/,
                                           std::uint64_t /*tick*/) const noexcept {
  if (out.empty()) return 0;
  MitCodec::encode_special(drive_id_, MitSpecial::kEnterMotorMode, out[0]);
  return 1;
}

std::size_t MitMotorProtocol::disable_frames(std::span<CanFrame> out) const noexcept {
  if (out.empty()) return 0;
  MitCodec::encode_special(drive_id_, MitSpecial::kExitMotorMode, out[0]);
  return 1;
}

std::size_t MitMotorProtocol::set_zero_frames(std::span<CanFrame> out) const noexcept {
  if (out.empty()) return 0;
  MitCodec::encode_special(drive_id_, MitSpecial::kSetZero, out[0]);
  return 1;
}

std::size_t MitMotorProtocol::frames_per_tick(std::span<WireFrame> out) const noexcept {
  if (out.size() < 2) return 0;
  out[0] = {8, false};           // command
  out[1] = {reply_len_, false};  // one reply per received frame
  return 2;
}

double MitMotorProtocol::max_abs_torque_Nm() const noexcept {
  return std::max(std::abs(ranges_.torque_min_Nm), std::abs(ranges_.torque_max_Nm));
}

FeedbackResolution MitMotorProtocol::feedback_resolution() const noexcept {
  // The reply packs position in 16 bits and velocity in 12 bits, each
  // linearly over its range (mit_protocol.hpp).
  return {(ranges_.position_max_rad - ranges_.position_min_rad) / 65535.0,
          (ranges_.velocity_max_rad_s - ranges_.velocity_min_rad_s) / 4095.0};
}

}  // namespace stiffrt::drivers
