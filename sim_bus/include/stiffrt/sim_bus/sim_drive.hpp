#pragma once
// One emulated drive on the far side of the wire, whatever protocol it
// speaks (MitDrive, DamiaoDrive): the simulator routes the frames addressed
// to it, collects its replies and asks it for the torque it produces at
// every plant substep. Everything is noexcept and allocation-free.
#include <cstdint>

#include "stiffrt/drivers/buses/can_frame.hpp"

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
  std::uint64_t register_reads = 0;  // Damiao: register reads answered
  std::uint64_t register_writes = 0;  // Damiao: register writes (RAM)
  std::uint64_t register_saves = 0;   // Damiao: save-to-flash commands
};

class SimDrive {
 public:
  virtual ~SimDrive() = default;
  // The CAN id its commands come on (the simulator's routing key).
  virtual std::uint16_t address() const noexcept = 0;
  virtual bool addressed(const drivers::CanFrame& frame) const noexcept = 0;
  // One addressed frame; true when the drive answers it (the reply in `reply`).
  virtual bool handle(const drivers::CanFrame& frame, const JointMeasurement& meas, drivers::CanFrame& reply) noexcept = 0;
  // Once per tick after all frames (the watchdog).
  virtual void end_tick() noexcept = 0;
  // Joint-side torque at joint state (q, q̇), at every plant substep.
  virtual double joint_torque_Nm(double q_rad, double qd_rad_s) const noexcept = 0;
  virtual bool motor_mode() const noexcept = 0;
  virtual const DriveCounters& counters() const noexcept = 0;
  virtual void reset() noexcept = 0;
};

}  // namespace stiffrt::sim_bus
