#pragma once
// Damiao DM-J drives (the OpenArm's motors) in MIT mode behind the
// MotorProtocol seam. Two ids per motor: commands go to the ESC id
// (drive_id), replies come from the master id (reply_id); a reply is routed
// by its CAN id, never by byte 0 (whose low nibble is only ESC id & 0xF).
// The status nibble makes the feedback: enabled = operational, 8..E (and any
// code the manual does not list) = a drive error whose name status_name()
// gives; both temperatures are reported. On a CAN FD bus the commands go as
// FD frames (with BRS when the data phase is faster), and replies are taken
// as FD or classical frames, whichever the motor sends.
#include <cstdint>

#include "stiffrt/drivers/protocols/motor_protocol.hpp"
#include "stiffrt/drivers/protocols/damiao/damiao_codec.hpp"

namespace stiffrt::drivers {

class DamiaoMotorProtocol final : public MotorProtocol {
 public:
  // Throws std::invalid_argument on an id outside 1..127 / 11 bits, equal ids
  // or invalid ranges.
  DamiaoMotorProtocol(std::uint8_t esc_id, std::uint32_t reply_id, const MitRanges& ranges,
                      damiao::FrameFormat format, double kd_Nm_s_per_rad = 0.0);

  std::string_view name() const noexcept override { return "damiao"; }
  // Any 8-byte data frame from the reply id that is not a register reply.
  FeedbackClaim claim(const CanFrame& frame) const noexcept override;
  FeedbackStatus decode_feedback(const CanFrame& frame, DriveFeedback& out) const noexcept override;
  CommandStatus encode_torque(double torque_Nm, CanFrame& out) const noexcept override;
  // The enable frame every tick until the status nibble says enabled.
  std::size_t enable_frames(std::span<CanFrame> out, const DriveFeedback* last,
                            std::uint64_t tick) const noexcept override;
  std::size_t disable_frames(std::span<CanFrame> out) const noexcept override;
  std::size_t set_zero_frames(std::span<CanFrame> out) const noexcept override;
  // Command and reply, 8 bytes each, in the bus's format (FD/BRS or classical).
  std::size_t frames_per_tick(std::span<WireFrame> out) const noexcept override;
  std::uint8_t drive_id() const noexcept override { return esc_id_; }
  double max_abs_torque_Nm() const noexcept override;
  FeedbackResolution feedback_resolution() const noexcept override;
  // The status nibble by name: "over-current", "disabled", ...
  std::string_view status_name(std::uint8_t error_code, std::uint16_t status_word) const noexcept override;

  std::uint32_t reply_id() const noexcept { return reply_id_; }
  const MitRanges& ranges() const noexcept { return ranges_; }
  damiao::FrameFormat format() const noexcept { return format_; }

 private:
  std::uint8_t esc_id_;
  std::uint32_t reply_id_;
  MitRanges ranges_;
  damiao::FrameFormat format_;
  double kd_Nm_s_per_rad_;
};

}  // namespace stiffrt::drivers
