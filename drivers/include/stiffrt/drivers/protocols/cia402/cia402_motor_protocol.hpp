#pragma once
// CANopen CiA 402 cyclic synchronous torque behind the MotorProtocol seam,
// with the PDO mapping of docs/can-and-drivers.md: RPDO1 = controlword + target torque,
// TPDO1 = statusword + position actual + torque actual, both synchronous; one
// SYNC per bus per tick. TPDO1 carries no velocity (has_velocity = false).
#include "stiffrt/drivers/protocols/cia402/cia402_codec.hpp"
#include "stiffrt/drivers/protocols/motor_protocol.hpp"

namespace stiffrt::drivers {

struct Cia402Params {
  double counts_per_rad = 0.0;         // position actual (0x6064) counts per drive radian
  double rated_torque_Nm = 0.0;        // 0x6076: 1000 per mille
  std::int16_t max_torque_permille = 1000;  // host-side torque limit
};

class Cia402MotorProtocol final : public MotorProtocol {
 public:
  Cia402MotorProtocol(std::uint8_t node_id, const Cia402Params& params);

  std::string_view name() const noexcept override { return "cia402"; }
  FeedbackClaim claim(const CanFrame& frame) const noexcept override;
  FeedbackStatus decode_feedback(const CanFrame& frame, DriveFeedback& out) const noexcept override;
  CommandStatus encode_torque(double torque_Nm, CanFrame& out) const noexcept override;
  // Before any feedback: NMT start + shutdown; then one controlword step per
  // tick toward operation enabled (fault reset on alternate ticks).
  std::size_t enable_frames(std::span<CanFrame> out, const DriveFeedback* last,
                            std::uint64_t tick) const noexcept override;
  std::size_t disable_frames(std::span<CanFrame> out) const noexcept override;
  std::size_t set_zero_frames(std::span<CanFrame> /*out*/) const noexcept override { return 0; }
  std::size_t frames_per_tick(std::span<WireFrame> out) const noexcept override;
  std::size_t bus_frames(std::span<CanFrame> out) const noexcept override;
  std::size_t bus_frames_per_tick(std::span<WireFrame> out) const noexcept override;
  std::uint8_t drive_id() const noexcept override { return node_id_; }
  double max_abs_torque_Nm() const noexcept override;
  // One encoder count; TPDO1 carries no velocity.
  FeedbackResolution feedback_resolution() const noexcept override;

 private:
  std::uint8_t node_id_;
  Cia402Params params_;
};

}  // namespace stiffrt::drivers
