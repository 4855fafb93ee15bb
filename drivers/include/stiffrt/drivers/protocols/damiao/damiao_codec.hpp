#pragma once
// The Damiao DM-J drive protocol (the motors of the OpenArm) as data: the
// motor-type table, the status nibble, the MIT-mode command and reply, and
// the register protocol on CAN id 0x7FF. Motor-side units.
//
// Facts (written here from the published figures, not copied):
//  - Damiao DM-J4310-2EC manual and the OpenArm docs ("Motor CAN
//    Communication"): the reply layout D0 = status << 4 | (ESC id & 0xF),
//    D1..D5 position/velocity/torque as in MIT motor mode, D6 MOS and D7
//    rotor temperature in °C; the status codes; the 0x7FF register frames.
//  - enactic/openarm_can at commit 9866604 (include/openarm/damiao_motor/
//    dm_motor_constants.hpp: PMAX/VMAX/TMAX per motor type and the register
//    ids; src/openarm/damiao_motor/dm_motor_control.cpp: the packing, the
//    uint32 register ranges 7-10, 13-16, 35-36; setup/cli/commands/: the
//    0xAA save command on 0x7FF).
// The MIT packing itself (bit layout, float <-> uint) is MitCodec's.
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "stiffrt/drivers/buses/can_frame.hpp"
#include "stiffrt/drivers/protocols/mit/mit_protocol.hpp"

namespace stiffrt::drivers::damiao {

// One motor type: its name in the joint map and the ranges its firmware
// packs MIT values over (±PMAX rad, ±VMAX rad/s, ±TMAX N·m).
struct MotorType {
  std::string_view name;
  double pmax_rad = 0.0;
  double vmax_rad_s = 0.0;
  double tmax_Nm = 0.0;
};

// The ten DM-J types the OpenArm ecosystem uses, in the vendor library's
// table order without its hub motors.
std::span<const MotorType> motor_types() noexcept;
std::optional<MotorType> find_motor_type(std::string_view name) noexcept;
// "DM4310, DM4310_48V, ..." for error messages.
std::string_view motor_type_list() noexcept;
// The MIT ranges of a motor type: ±PMAX, ±VMAX, ±TMAX, kp 0..500, kd 0..5.
MitRanges ranges_of(const MotorType& type) noexcept;

// Status nibble, high half of reply byte 0.
enum class Status : std::uint8_t {
  kDisabled = 0x0,
  kEnabled = 0x1,
  kOverVoltage = 0x8,
  kUnderVoltage = 0x9,
  kOverCurrent = 0xA,
  kMosOverTemperature = 0xB,
  kCoilOverTemperature = 0xC,
  kCommunicationLost = 0xD,
  kOverload = 0xE,
};
// "disabled", "enabled", "over-voltage", ...; "unknown status" for the
// nibbles the manual does not list.
std::string_view status_name(std::uint8_t status) noexcept;
// A fault is every status but disabled and enabled (unknown codes included).
constexpr bool is_fault_status(std::uint8_t status) noexcept { return status != 0x0 && status != 0x1; }

// How a frame goes on the wire: classical, or CAN FD with or without BRS.
struct FrameFormat {
  bool fd = false;
  bool brs = false;
};

struct Reply {
  std::uint8_t status = 0;           // byte 0 high nibble
  std::uint8_t esc_id_low = 0;       // byte 0 low nibble (not used for routing)
  double position_rad = 0.0;
  double velocity_rad_s = 0.0;
  double torque_Nm = 0.0;
  double mos_temperature_C = 0.0;    // byte 6
  double rotor_temperature_C = 0.0;  // byte 7
};

// Register ids the start-up check and the probe use (the manual has more).
enum class Rid : std::uint8_t {
  kMstId = 7,
  kEscId = 8,
  kTimeout = 9,
  kCtrlMode = 10,
  kHwVer = 13,
  kSwVer = 14,
  kSerialNumber = 15,
  kPmax = 21,
  kVmax = 22,
  kTmax = 23,
  kCanBaudrate = 35,
  kSubVer = 36,
};
std::string_view rid_name(std::uint8_t rid) noexcept;  // "PMAX", "CTRL_MODE", ... or "RID n"
// RIDs 7-10, 13-16 and 35-36 hold a uint32, the others an IEEE float.
constexpr bool rid_is_uint32(std::uint8_t rid) noexcept {
  return (rid >= 7 && rid <= 10) || (rid >= 13 && rid <= 16) || (rid >= 35 && rid <= 36);
}
// CTRL_MODE values.
inline constexpr std::uint32_t kCtrlModeMit = 1;
std::string_view ctrl_mode_name(std::uint32_t mode) noexcept;  // "MIT", "POS_VEL", "VEL", "POS_FORCE", "unknown"

inline constexpr std::uint32_t kRegisterCanId = 0x7FF;
enum class RegisterOp : std::uint8_t { kRead = 0x33, kWrite = 0x55, kSave = 0xAA, kRefresh = 0xCC };

// A register request on 0x7FF (what a drive receives) or a register reply
// from the master id (what the host receives): [esc lo, esc hi, op, rid, value LE].
struct RegisterFrame {
  std::uint16_t esc_id = 0;
  RegisterOp op = RegisterOp::kRead;
  std::uint8_t rid = 0;
  std::uint32_t raw = 0;  // D4..D7 little-endian (uint32 or the float's bits)
  // The value as a number: the uint32, or the float the bits hold.
  double value() const noexcept;
};

struct DamiaoCodec {
  // MIT command to the ESC id (8 bytes), clamped to the ranges; the format
  // says classical or FD (+BRS). Same collision cap as MitCodec.
  static EncodeStatus encode_command(std::uint16_t esc_id, const MitCommand& cmd, const MitRanges& ranges,
                                     FrameFormat format, CanFrame& out) noexcept;
  // Enable FF..FC, disable FF..FD, set zero FF..FE, to the ESC id.
  static void encode_special(std::uint16_t esc_id, MitSpecial kind, FrameFormat format, CanFrame& out) noexcept;
  // The state reply (8 bytes, classical or FD): kWrongLength below 8 bytes,
  // kWrongKind for RTR, error and extended frames. The id is not checked.
  static DecodeStatus decode_reply(const CanFrame& frame, const MitRanges& ranges, Reply& out) noexcept;
  // The drive side (simulator): writes an 8-byte reply from `reply_id`.
  static void encode_reply(std::uint32_t reply_id, std::uint16_t esc_id, const Reply& reply, const MitRanges& ranges,
                           FrameFormat format, CanFrame& out) noexcept;

  // Register requests on 0x7FF: read, write (uint32 or float by the RID),
  // save to flash, and the state refresh. Always classical frames (the
  // vendor's set-up tools send them so; an FD controller takes them).
  static void encode_register_read(std::uint16_t esc_id, std::uint8_t rid, CanFrame& out) noexcept;
  static void encode_register_write(std::uint16_t esc_id, std::uint8_t rid, double value, CanFrame& out) noexcept;
  static void encode_save(std::uint16_t esc_id, CanFrame& out) noexcept;
  static void encode_refresh(std::uint16_t esc_id, CanFrame& out) noexcept;
  // A register frame (request on 0x7FF or reply from the master id): 8
  // bytes, op 0x33 / 0x55 / 0xAA / 0xCC. The id is not checked.
  static bool decode_register(const CanFrame& frame, RegisterFrame& out) noexcept;
  // The drive side: a register reply frame from `reply_id`.
  static void encode_register_reply(std::uint32_t reply_id, const RegisterFrame& reply, FrameFormat format,
                                    CanFrame& out) noexcept;
  // The value bits a register holds: the uint32, or the float's bits.
  static std::uint32_t register_bits(std::uint8_t rid, double value) noexcept;
};

}  // namespace stiffrt::drivers::damiao
