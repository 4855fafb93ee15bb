#pragma once
// The MIT "motor mode" protocol (bgkatz motorcontrol, Mini Cheetah, CubeMars
// AK series) as data: Command/Reply structs and static encode/decode over
// CanFrame. Motor-side units (after the drive's own gearbox). Every range is a
// per-motor value from config; the defaults are the Mini Cheetah ones.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

#include "stiffrt/drivers/buses/can_frame.hpp"

namespace stiffrt::drivers {

struct MitRanges {
  double position_min_rad = -12.5, position_max_rad = 12.5;
  double velocity_min_rad_s = -65.0, velocity_max_rad_s = 65.0;
  double kp_min_Nm_per_rad = 0.0, kp_max_Nm_per_rad = 500.0;
  double kd_min_Nm_s_per_rad = 0.0, kd_max_Nm_s_per_rad = 5.0;
  double torque_min_Nm = -18.0, torque_max_Nm = 18.0;
  // temperature_C = data[6] + temperature_offset_C on 8-byte replies; firmware
  // versions differ, so it is a config value.
  double temperature_offset_C = 0.0;
  // Bus voltage in data[6] of a 7-byte reply (current bgkatz motorcontrol,
  // Core/Src/can.c pack_reply: float_to_uint(vb, VB_MIN, VB_MAX, 8) with
  // VB_MIN 0 V and VB_MAX 40 V in Core/Inc/can.h).
  double bus_voltage_min_V = 0.0, bus_voltage_max_V = 40.0;
};

// Empty string when every range is finite with min < max, else what is wrong.
std::string_view check_ranges(const MitRanges& r) noexcept;

struct MitCommand {
  std::uint8_t drive_id = 1;  // CAN id of the drive, 1..127
  double position_rad = 0.0;
  double velocity_rad_s = 0.0;
  double kp_Nm_per_rad = 0.0;
  double kd_Nm_s_per_rad = 0.0;
  double torque_Nm = 0.0;  // feed-forward torque
};

// CubeMars error codes in byte 7 of an 8-byte reply.
enum class MitFault : std::uint8_t {
  kNone = 0, kOverTemperature = 1, kOverCurrent = 2, kOverVoltage = 3,
  kUnderVoltage = 4, kEncoder = 5, kPhaseCurrentUnbalance = 6, kUnknown = 255,
};
std::string_view to_string(MitFault f) noexcept;

struct MitReply {
  std::uint8_t drive_id = 0;  // data[0]: identifies the drive (not the CAN id)
  double position_rad = 0.0;
  double velocity_rad_s = 0.0;
  double torque_Nm = 0.0;
  bool has_status = false;     // 8-byte reply: temperature and error code valid
  double temperature_C = 0.0;
  std::uint8_t error_code = 0;
  MitFault fault = MitFault::kNone;
  bool has_bus_voltage = false;  // 7-byte reply: bus voltage valid
  double bus_voltage_V = 0.0;
};

// Reply lengths by firmware: 6 older bgkatz builds and the SPIne host code;
// 7 current bgkatz motorcontrol (+ bus voltage); 8 CubeMars (+ temperature,
// error code). Bytes 0..5 are the same in all three.
constexpr bool is_mit_reply_length(std::size_t len) noexcept { return len >= 6 && len <= 8; }

enum class MitSpecial : std::uint8_t { kEnterMotorMode, kExitMotorMode, kSetZero };

enum class EncodeStatus : std::uint8_t {
  kOk,
  kClamped,    // at least one field was outside its range and was clamped
  kNonFinite,  // a field was NaN/inf: a limp command (zero gains, zero torque) was sent instead
};

enum class DecodeStatus : std::uint8_t {
  kOk,
  kWrongLength,  // not a length this message has
  kWrongKind,    // extended id, RTR, error or FD frame
  kSpecial,      // a special frame (enter/exit/zero), not a command
};
std::string_view to_string(DecodeStatus s) noexcept;

struct MitCodec {
  static constexpr std::uint16_t kTorqueCollisionCap = 0xFFB;

  // Command frame: standard id = drive_id, 8 bytes. Clamps to the ranges.
  static EncodeStatus encode_command(const MitCommand& cmd, const MitRanges& ranges,
                                     CanFrame& out) noexcept;
  static void encode_special(std::uint8_t drive_id, MitSpecial kind, CanFrame& out) noexcept;
  static std::optional<MitSpecial> special_kind(const CanFrame& frame) noexcept;

  // Reply frame: standard id = host_id; reply_len 6, 7 (+ bus voltage) or 8
  // (+ temperature/error); any other length writes a 6-byte reply.
  static EncodeStatus encode_reply(const MitReply& reply, const MitRanges& ranges,
                                   std::uint32_t host_id, std::uint8_t reply_len, CanFrame& out) noexcept;
  static DecodeStatus decode_reply(const CanFrame& frame, const MitRanges& ranges,
                                   MitReply& out) noexcept;
  // The drive side (simulator): what a drive makes of a command frame.
  static DecodeStatus decode_command(const CanFrame& frame, const MitRanges& ranges,
                                     MitCommand& out) noexcept;

  // The float <-> unsigned conversion of the protocol (truncating, as the
  // firmware does). float_to_uint clamps x to [min, max] first.
  static std::uint32_t float_to_uint(double x, double min, double max, int bits) noexcept;
  static double uint_to_float(std::uint32_t u, double min, double max, int bits) noexcept;
};

}  // namespace stiffrt::drivers
