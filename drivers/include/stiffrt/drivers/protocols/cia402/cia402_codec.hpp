#pragma once
// CANopen CiA 402 cyclic synchronous torque (mode 10), as data: the frames
// (NMT, SYNC, RPDO1 = controlword + target torque, TPDO1 = statusword +
// position actual + torque actual), the statusword state decode and the
// controlword that moves a drive one step toward "operation enabled".
// Codec only: not yet behind MotorProtocol (that needs a per-bus SYNC and a
// multi-tick enable sequence; see motor_protocol.hpp). Little-endian payloads.
#include <cstdint>
#include <string_view>

#include "stiffrt/drivers/buses/can_frame.hpp"
#include "stiffrt/drivers/protocols/protocol_status.hpp"

namespace stiffrt::drivers {

inline constexpr std::uint32_t kCanopenNmtId = 0x000;
inline constexpr std::uint32_t kCanopenSyncId = 0x080;
inline constexpr std::uint32_t kCanopenEmcyBase = 0x080;
inline constexpr std::uint32_t kCanopenTpdo1Base = 0x180;
inline constexpr std::uint32_t kCanopenRpdo1Base = 0x200;
inline constexpr std::uint32_t kCanopenHeartbeatBase = 0x700;

enum class NmtCommand : std::uint8_t {
  kStart = 0x01, kStop = 0x02, kPreOperational = 0x80, kResetNode = 0x81, kResetCommunication = 0x82,
};

enum class Cia402State : std::uint8_t {
  kNotReadyToSwitchOn, kSwitchOnDisabled, kReadyToSwitchOn, kSwitchedOn, kOperationEnabled,
  kQuickStopActive, kFaultReactionActive, kFault,
};
std::string_view to_string(Cia402State s) noexcept;

inline constexpr std::uint16_t kControlShutdown = 0x0006;
inline constexpr std::uint16_t kControlSwitchOn = 0x0007;
inline constexpr std::uint16_t kControlEnableOperation = 0x000F;
inline constexpr std::uint16_t kControlDisableVoltage = 0x0000;
inline constexpr std::uint16_t kControlQuickStop = 0x0002;
inline constexpr std::uint16_t kControlFaultReset = 0x0080;  // acts on the rising edge of bit 7

struct Cia402Feedback {
  std::uint8_t node_id = 0;
  std::uint16_t statusword = 0;
  std::int32_t position_counts = 0;   // 0x6064 position actual
  std::int16_t torque_permille = 0;   // 0x6077 torque actual, per mille of rated torque
};

struct Cia402Codec {
  // State from the statusword (0x6041) with the masks of CiA 402.
  static Cia402State state_of(std::uint16_t statusword) noexcept;
  // The controlword that takes a drive in `state` one step toward operation
  // enabled (shutdown -> switch on -> enable). In fault: fault reset when
  // `reset_edge` is true, else 0 so that the next call makes a rising edge.
  static std::uint16_t controlword_toward_enabled(Cia402State state, bool reset_edge) noexcept;

  static void encode_nmt(NmtCommand command, std::uint8_t node_id, CanFrame& out) noexcept;
  static void encode_sync(CanFrame& out) noexcept;
  // RPDO1: controlword (2 bytes) + target torque 0x6071 (INT16, per mille).
  static void encode_rpdo1(std::uint8_t node_id, std::uint16_t controlword, std::int16_t target_torque_permille,
                           CanFrame& out) noexcept;
  // Torque in N m -> per mille of the rated torque, clamped to +-max_permille
  // and to INT16. NaN gives 0. Returns kClamped/kNonFinite like the MIT codec.
  static CommandStatus torque_to_permille(double torque_Nm, double rated_torque_Nm, std::int16_t max_permille,
                                         std::int16_t& out) noexcept;
  // TPDO1: statusword (2) + position actual (4) + torque actual (2) = 8 bytes.
  static FeedbackStatus decode_tpdo1(const CanFrame& frame, Cia402Feedback& out) noexcept;
};

}  // namespace stiffrt::drivers
