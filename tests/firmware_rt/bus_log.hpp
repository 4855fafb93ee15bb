#pragma once
// A recorded candump log (--record-can, or the loop's CanRecorder) decoded
// with the drivers' MIT codec and the joint map, independently of the
// runtime: what torque each joint was sent at each tick, what each joint
// answered, and when each drive was told to leave motor mode. Ticks are
// counted from a reference time (the loop's clock at a known tick).
#include <cstdint>
#include <string>
#include <vector>

#include "stiffrt/drivers/joint_map/joint_map_config.hpp"

namespace stiffrt::firmware_rt::test {

struct SentTorque {
  std::int64_t tick = 0;
  double torque_Nm = 0.0;  // joint side: direction · gear · τ_ff of the drive
  double kp = 0.0;         // drive side, as sent
  double kd = 0.0;
};

struct Reply {
  std::int64_t tick = 0;
  double position_rad = 0.0;  // joint side
  double velocity_rad_s = 0.0;
  double torque_Nm = 0.0;
};

struct JointLog {
  std::vector<SentTorque> commands;
  std::vector<Reply> replies;
  std::vector<std::int64_t> exit_motor_mode;   // ticks of exit frames sent
  std::vector<std::int64_t> enter_motor_mode;  // ticks of enter frames sent
};

struct BusLog {
  std::vector<JointLog> joints;  // 0-based joint
  std::size_t frames = 0;
  std::size_t unmatched = 0;     // frames no joint of the map claims
};

// tick = round((t − t0_ns) / period_ns) + tick0 for a frame stamped t.
BusLog decode_bus_log(const std::string& path, const drivers::JointMapConfig& map, std::int64_t t0_ns,
                      std::int64_t tick0, std::int64_t period_ns);

// One LSB of the MIT torque field of a joint, joint side (12 bits over its range).
double torque_lsb_Nm(const drivers::JointConfig& joint);

}  // namespace stiffrt::firmware_rt::test
