#include "stiffrt/drivers/protocols/cia402/cia402_motor_protocol.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace stiffrt::drivers {

Cia402MotorProtocol::Cia402MotorProtocol(std::uint8_t node_id, const Cia402Params& params)
    : node_id_(node_id), params_(params) {
  if (node_id < 1 || node_id > 127) {
    throw std::invalid_argument("cia402: node id " + std::to_string(node_id) + " outside 1..127");
  }
  if (!(params.counts_per_rad > 0.0) || !std::isfinite(params.counts_per_rad)) {
    throw std::invalid_argument("cia402: counts_per_rad must be a finite number > 0");
  }
  if (!(params.rated_torque_Nm > 0.0) || !std::isfinite(params.rated_torque_Nm)) {
    throw std::invalid_argument("cia402: rated_torque_Nm must be a finite number > 0");
  }
  if (params.max_torque_permille < 1) throw std::invalid_argument("cia402: max_torque_permille must be 1..32767");
}

FeedbackClaim Cia402MotorProtocol::claim(const CanFrame& f) const noexcept {
  FeedbackClaim c;
  if (f.extended || f.rtr || f.error || f.fd) return c;
  if (f.id <= kCanopenTpdo1Base || f.id > kCanopenTpdo1Base + 0x7F) return c;
  c.is_feedback = true;
  c.drive_id = static_cast<std::uint8_t>(f.id - kCanopenTpdo1Base);  // the COB-ID names the node
  return c;
}

FeedbackStatus Cia402MotorProtocol::decode_feedback(const CanFrame& f, DriveFeedback& out) const noexcept {
  Cia402Feedback fb;
  const FeedbackStatus s = Cia402Codec::decode_tpdo1(f, fb);
  if (s != FeedbackStatus::kOk) return s;
  out = DriveFeedback{};
  out.drive_id = fb.node_id;
  out.position_rad = static_cast<double>(fb.position_counts) / params_.counts_per_rad;
  out.velocity_rad_s = 0.0;
  out.has_velocity = false;
  out.torque_Nm = static_cast<double>(fb.torque_permille) * params_.rated_torque_Nm / 1000.0;
  out.status_word = fb.statusword;
  const Cia402State state = Cia402Codec::state_of(fb.statusword);
  out.operational = state == Cia402State::kOperationEnabled;
  out.error_code = state == Cia402State::kFault || state == Cia402State::kFaultReactionActive ? 1 : 0;
  return s;
}

CommandStatus Cia402MotorProtocol::encode_torque(double torque_Nm, CanFrame& out) const noexcept {
  std::int16_t pm = 0;
  const CommandStatus s = Cia402Codec::torque_to_permille(torque_Nm, params_.rated_torque_Nm,
                                                         params_.max_torque_permille, pm);
  Cia402Codec::encode_rpdo1(node_id_, kControlEnableOperation, pm, out);
  return s;
}

std::size_t Cia402MotorProtocol::enable_frames(std::span<CanFrame> out, const DriveFeedback* last,
                                               std::uint64_t tick) const noexcept {
  if (last == nullptr) {
    if (out.size() < 2) return 0;
    Cia402Codec::encode_nmt(NmtCommand::kStart, node_id_, out[0]);
    Cia402Codec::encode_rpdo1(node_id_, kControlShutdown, 0, out[1]);
    return 2;
  }
  if (out.empty()) return 0;
  const Cia402State state = Cia402Codec::state_of(last->status_word);
  Cia402Codec::encode_rpdo1(node_id_, Cia402Codec::controlword_toward_enabled(state, tick % 2 == 1), 0, out[0]);
  return 1;
}

std::size_t Cia402MotorProtocol::disable_frames(std::span<CanFrame> out) const noexcept {
  if (out.empty()) return 0;
  Cia402Codec::encode_rpdo1(node_id_, kControlDisableVoltage, 0, out[0]);
  return 1;
}

std::size_t Cia402MotorProtocol::frames_per_tick(std::span<WireFrame> out) const noexcept {
  if (out.size() < 2) return 0;
  out[0] = {4, false};  // RPDO1
  out[1] = {8, false};  // TPDO1
  return 2;
}

std::size_t Cia402MotorProtocol::bus_frames(std::span<CanFrame> out) const noexcept {
  if (out.empty()) return 0;
  Cia402Codec::encode_sync(out[0]);
  return 1;
}

std::size_t Cia402MotorProtocol::bus_frames_per_tick(std::span<WireFrame> out) const noexcept {
  if (out.empty()) return 0;
  out[0] = {0, false};  // SYNC
  return 1;
}

double Cia402MotorProtocol::max_abs_torque_Nm() const noexcept {
  return params_.rated_torque_Nm * params_.max_torque_permille / 1000.0;
}

FeedbackResolution Cia402MotorProtocol::feedback_resolution() const noexcept {
  return {1.0 / params_.counts_per_rad, 0.0};
}

}  // namespace stiffrt::drivers
