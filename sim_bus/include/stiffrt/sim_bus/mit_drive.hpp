#pragma once
// One emulated MIT-mode drive (bgkatz motorcontrol behaviour), on the far
// side of the wire from drivers::MitMotorProtocol:
//  - enter/exit motor mode and set zero on the special frames;
//  - a command frame (standard id = drive id, 8 bytes) sets the set point,
//    decoded through the same codec (so it is quantised exactly as on the wire);
//  - every frame addressed to it is answered once, with position, velocity
//    and torque (6 bytes, or 8 with temperature and error code);
//  - the law τ_m = kp (p_des − p) + kd (v_des − v) + τ_ff in motor space,
//    clipped to the drive's torque range, runs at every plant substep;
//  - after watchdog_ticks ticks with no command the command is zeroed.
// Joint ↔ motor space uses the joint map's direction, gear ratio and zero
// offset: p_motor = direction·gear·q + zero_offset, τ_joint = direction·gear·τ_m.
#include <cstdint>

#include "stiffrt/drivers/buses/can_frame.hpp"
#include "stiffrt/drivers/joint_map/joint_map_config.hpp"
#include "stiffrt/drivers/protocols/mit/mit_protocol.hpp"

namespace stiffrt::sim_bus {

// What the joint's sensors report this tick, joint side, after faults.
struct JointMeasurement {
  double position_rad = 0.0;
  double velocity_rad_s = 0.0;
  double torque_Nm = 0.0;
};

struct DriveCounters {
  std::uint64_t commands = 0;        // command frames applied
  std::uint64_t ignored_commands = 0;  // command frames received outside motor mode
  std::uint64_t malformed = 0;       // frames for this drive that were not a command
  std::uint64_t specials = 0;        // enter/exit/zero frames
  std::uint64_t replies = 0;
  std::uint64_t watchdog_trips = 0;  // times the command was zeroed by the watchdog
};

class MitDrive {
 public:
  MitDrive(const drivers::JointConfig& joint, std::uint32_t host_id, std::uint32_t watchdog_ticks);

  std::uint8_t drive_id() const noexcept { return joint_.drive_id; }
  // Is this frame addressed to this drive (standard data frame, id = drive id)?
  bool addressed(const drivers::CanFrame& frame) const noexcept;
  // Process one addressed frame; writes the reply (always one). noexcept.
  void handle(const drivers::CanFrame& frame, const JointMeasurement& meas, drivers::CanFrame& reply) noexcept;
  // Once per tick after all frames: the watchdog.
  void end_tick() noexcept;

  // Joint-side torque the drive produces at joint state (q, q̇).
  double joint_torque_Nm(double q_rad, double qd_rad_s) const noexcept;
  // The law itself in motor space (clipped to the drive's torque range).
  double motor_torque_Nm(double p_motor_rad, double v_motor_rad_s) const noexcept;

  double to_motor_position(double q_rad) const noexcept;
  double to_motor_velocity(double qd_rad_s) const noexcept;
  double to_motor_torque(double tau_joint_Nm) const noexcept;

  bool motor_mode() const noexcept { return motor_mode_; }
  const drivers::MitCommand& command() const noexcept { return command_; }
  std::uint32_t missed_ticks() const noexcept { return missed_; }
  const DriveCounters& counters() const noexcept { return counters_; }
  void reset() noexcept;

 private:
  void zero_command() noexcept;

  drivers::JointConfig joint_;
  std::uint32_t host_id_;
  std::uint32_t watchdog_ticks_;
  bool motor_mode_ = false;
  bool got_command_ = false;  // this tick
  std::uint32_t missed_ = 0;
  double zero_shift_rad_ = 0.0;  // set by the set-zero frame
  drivers::MitCommand command_{};
  DriveCounters counters_;
};

}  // namespace stiffrt::sim_bus
