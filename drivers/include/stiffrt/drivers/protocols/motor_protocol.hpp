#pragma once
// The seam between the joint bus map (and so the loop) and one drive protocol.
// The map holds one MotorProtocol per joint, made at start-up by
// make_motor_protocol(). Two protocols sit behind it today: MIT motor mode
// (mit_protocol.hpp) and CANopen CiA 402 cyclic synchronous torque
// (cia402_motor_protocol.hpp); each is a subclass and a name in the factory,
// and the loop does not know which one it drives. All per-tick methods are
// noexcept and allocation-free.
// Per-bus frames (CiA 402 SYNC) and enable sequences that advance on the
// drive's feedback over several ticks are part of the seam.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string_view>

#include "stiffrt/drivers/buses/can_frame.hpp"
#include "stiffrt/drivers/protocols/protocol_status.hpp"

namespace stiffrt::drivers {

// Drive-side (motor shaft, after the drive's own gearbox) feedback.
struct DriveFeedback {
  std::uint8_t drive_id = 0;
  double position_rad = 0.0;
  double velocity_rad_s = 0.0;
  double torque_Nm = 0.0;
  bool has_velocity = true;     // false when the protocol's feedback carries none (CiA 402 TPDO1)
  bool has_status = false;
  double temperature_C = 0.0;
  std::uint8_t error_code = 0;  // 0 = no fault reported
  bool has_bus_voltage = false;  // MIT 7-byte reply (current bgkatz firmware)
  double bus_voltage_V = 0.0;
  std::uint16_t status_word = 0;  // CiA 402 statusword (0 for MIT)
  bool operational = true;      // the drive says it applies torque commands (MIT: assumed)
};

// The smallest step of a reply's position and velocity (drive side): the
// quantisation of the wire format, for the feedback plausibility check.
struct FeedbackResolution {
  double position_rad = 0.0;
  double velocity_rad_s = 0.0;  // 0 when the protocol reports no velocity
};

// What a protocol makes of a received frame.
struct FeedbackClaim {
  bool is_feedback = false;        // the frame is this protocol's feedback kind
  std::optional<std::uint8_t> drive_id;  // the drive it names, when readable
};

class MotorProtocol {
 public:
  virtual ~MotorProtocol() = default;
  virtual std::string_view name() const noexcept = 0;

  // Does `frame` look like this protocol's feedback, and from which drive?
  virtual FeedbackClaim claim(const CanFrame& frame) const noexcept = 0;
  virtual FeedbackStatus decode_feedback(const CanFrame& frame, DriveFeedback& out) const noexcept = 0;
  // One torque command (drive-side torque) for this protocol's drive.
  virtual CommandStatus encode_torque(double torque_Nm, CanFrame& out) const noexcept = 0;

  // Start-up / shut-down sequences; return the number of frames written.
  // enable_frames is sent every tick until the drive is operational: `last`
  // is its latest feedback (nullptr before the first one), `tick` the tick.
  virtual std::size_t enable_frames(std::span<CanFrame> out, const DriveFeedback* last,
                                    std::uint64_t tick) const noexcept = 0;
  virtual std::size_t disable_frames(std::span<CanFrame> out) const noexcept = 0;
  virtual std::size_t set_zero_frames(std::span<CanFrame> out) const noexcept = 0;

  // The frames one tick puts on the bus for this drive (command + reply), for
  // the start-up bus budget: {data length, extended id} pairs.
  struct WireFrame { std::uint8_t len; bool extended; };
  virtual std::size_t frames_per_tick(std::span<WireFrame> out) const noexcept = 0;
  // Frames a bus needs once per tick for all drives of this protocol (CiA 402:
  // SYNC), sent after the commands; the map sends them once per bus.
  virtual std::size_t bus_frames(std::span<CanFrame> /*out*/) const noexcept { return 0; }
  virtual std::size_t bus_frames_per_tick(std::span<WireFrame> /*out*/) const noexcept { return 0; }

  // Which drive this instance talks to, and the largest torque it can command.
  virtual std::uint8_t drive_id() const noexcept = 0;
  virtual double max_abs_torque_Nm() const noexcept = 0;
  virtual FeedbackResolution feedback_resolution() const noexcept = 0;
};

}  // namespace stiffrt::drivers
