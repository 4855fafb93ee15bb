#pragma once
// The MIT motor-mode protocol behind the MotorProtocol seam: one drive, its
// per-motor ranges (MitRanges), replies on the bus's host id. The codec
// itself (MitCodec, its EncodeStatus / DecodeStatus with the MIT-only
// kSpecial) is mit_protocol.hpp.
#include <cstdint>

#include "stiffrt/drivers/protocols/mit/mit_protocol.hpp"
#include "stiffrt/drivers/protocols/motor_protocol.hpp"

namespace stiffrt::drivers {

// MIT motor mode with per-motor ranges; replies come on `host_id`.
class MitMotorProtocol final : public MotorProtocol {
 public:
  MitMotorProtocol(std::uint8_t drive_id, std::uint32_t host_id, const MitRanges& ranges,
                   std::uint8_t reply_len, double kd_Nm_s_per_rad = 0.0);

  std::string_view name() const noexcept override { return "mit"; }
  FeedbackClaim claim(const CanFrame& frame) const noexcept override;
  // MitCodec's cases mapped onto the neutral ones (kSpecial stays MIT-side:
  // a special frame is never feedback, so it maps to kWrongKind).
  FeedbackStatus decode_feedback(const CanFrame& frame, DriveFeedback& out) const noexcept override;
  CommandStatus encode_torque(double torque_Nm, CanFrame& out) const noexcept override;
  std::size_t enable_frames(std::span<CanFrame> out, const DriveFeedback* last,
                            std::uint64_t tick) const noexcept override;
  std::size_t disable_frames(std::span<CanFrame> out) const noexcept override;
  std::size_t set_zero_frames(std::span<CanFrame> out) const noexcept override;
  std::size_t frames_per_tick(std::span<WireFrame> out) const noexcept override;
  std::uint8_t drive_id() const noexcept override { return drive_id_; }
  double max_abs_torque_Nm() const noexcept override;
  // 16-bit position and 12-bit velocity over the configured ranges.
  FeedbackResolution feedback_resolution() const noexcept override;
  const MitRanges& ranges() const noexcept { return ranges_; }

 private:
  std::uint8_t drive_id_;
  std::uint32_t host_id_;
  MitRanges ranges_;
  std::uint8_t reply_len_;
  double kd_Nm_s_per_rad_;
};

}  // namespace stiffrt::drivers
