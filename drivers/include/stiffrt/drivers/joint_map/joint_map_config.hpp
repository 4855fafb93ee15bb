#pragma once
// The joint bus map as configured: which bus, drive and protocol each joint
// uses, and how drive-side values turn into joint values. Loaded from YAML at
// start-up; every error names the file, the key, the value and what was
// expected.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "stiffrt/drivers/protocols/cia402/cia402_motor_protocol.hpp"
#include "stiffrt/drivers/protocols/mit/mit_protocol.hpp"
#include "stiffrt/drivers/protocols/mit/mit_motor_protocol.hpp"
#include "stiffrt/drivers/protocols/mit/mit_protocol.hpp"
#include "stiffrt/drivers/protocols/motor_protocol.hpp"

namespace stiffrt::drivers {

struct BusConfig {
  std::string name;                   // referred to by joints[].bus
  std::string uri;                    // see open_bus()
  std::uint32_t bitrate_bps = 1'000'000;
  std::uint32_t host_id = 0;          // CAN id the MIT drives reply on (0 is also the
                                      // CANopen NMT id: not with cia402 joints on the bus)
};

// joint = direction * (drive - zero_offset) / gear_ratio for position;
// velocity likewise without the offset; torque_joint = direction * gear_ratio * torque_drive.
struct JointConfig {
  std::string name;
  std::string bus;
  std::size_t bus_index = 0;          // filled by the loader / validate()
  std::uint8_t drive_id = 1;
  std::string protocol = "mit";       // "mit" or "cia402"
  MitRanges ranges;                   // mit only
  Cia402Params cia402;                // cia402 only: counts_per_rad, rated_torque_Nm, max_torque_permille
  std::uint8_t reply_len = 6;         // 6 (older bgkatz builds, SPIne), 7 (current bgkatz
                                      // motorcontrol: + bus voltage) or 8 (CubeMars: +
                                      // temperature, error code); sets the bus budget and
                                      // the simulated drive; the decoder reads any of them
  double kd_Nm_s_per_rad = 0.0;       // drive-side damping sent with every torque command
  int direction = 1;                  // +1 or -1
  double zero_offset_rad = 0.0;       // drive position at joint zero
  double gear_ratio = 1.0;            // external transmission, drive turns per joint turn
  // Drive status in 8-byte MIT replies (reply_len 8): replies above this
  // temperature are counted (JointCounters::over_temperature); 0 = not checked.
  double max_temperature_C = 0.0;
  // A reply with a non-zero error code (always counted, drive_faults) makes
  // the joint's feedback unhealthy (JointBusMap::drive_status_fault) when set.
  bool fault_on_drive_error = true;
};

struct JointMapConfig {
  std::string source = "<config>";    // file name for messages
  double tick_rate_hz = 1000.0;
  std::uint32_t stale_after_ticks = 3;  // feedback older than this is not fresh
  std::vector<BusConfig> buses;
  std::vector<JointConfig> joints;
};

// Throws std::runtime_error("FILE: KEY: value V: expected E") on any error.
JointMapConfig load_joint_map(const std::string& path);
JointMapConfig parse_joint_map(const std::string& yaml_text, const std::string& source_name);
// Cross-checks (bus names, duplicate drive ids on a bus, ranges) and fills
// bus_index. Called by the loaders; call it on a config built in code.
void validate(JointMapConfig& config);

// The protocol instance of one joint (start-up; throws on an unknown protocol).
std::unique_ptr<MotorProtocol> make_motor_protocol(const JointConfig& joint, const BusConfig& bus);

}  // namespace stiffrt::drivers
