#pragma once
// One emulated Damiao DM-J motor in MIT mode, on the far side of the wire
// from drivers::DamiaoMotorProtocol (facts: drivers/protocols/damiao/damiao_codec.hpp):
//  - commands to its ESC id (classical or CAN FD), enable / disable / set
//    zero on FF..FC / FD / FE; commands count only while enabled;
//  - every addressed frame is answered once from its master id with the
//    state reply: status nibble (0 disabled, 1 enabled), position, velocity,
//    torque over its motor type's ±PMAX/±VMAX/±TMAX, MOS and rotor
//    temperature; the reply has the frame kind of the request (FD or
//    classical), unless set up to answer classically;
//  - register frames on 0x7FF naming its ESC id: read (0x33) answers from the
//    register table (CTRL_MODE, PMAX, VMAX, TMAX, ESC_ID, MST_ID, sw_ver, ...),
//    write (0x55) changes RAM and echoes, save (0xAA) is counted and not
//    answered, refresh (0xCC) answers with the state reply;
//  - the MIT law τ_m = kp (p_des − p) + kd (v_des − v) + τ_ff, clipped to
//    ±TMAX, and the command watchdog, as MitDrive.
// The set-up (DamiaoSetup) may differ from the joint map: another motor type
// (values then scale by the motor's own ranges, as on a real mis-configured
// arm), other ids, another control mode, silent, classical replies.
// Temperatures: 30 °C rotor and 32 °C MOS plus 20 / 10 °C at full torque
// squared, a steady state toy rather than a thermal model.
#include <array>
#include <cstdint>

#include "stiffrt/drivers/joint_map/joint_map_config.hpp"
#include "stiffrt/drivers/protocols/damiao/damiao_codec.hpp"
#include "stiffrt/sim_bus/sim_config.hpp"
#include "stiffrt/sim_bus/sim_drive.hpp"

namespace stiffrt::sim_bus {

class DamiaoDrive final : public SimDrive {
 public:
  // Start-up: throws std::invalid_argument for an unknown motor type in the set-up.
  DamiaoDrive(const drivers::JointConfig& joint, const DamiaoSetup& setup, std::uint32_t watchdog_ticks);

  std::uint16_t address() const noexcept override { return esc_id_; }
  // A data frame to its ESC id, or a register frame on 0x7FF naming it.
  bool addressed(const drivers::CanFrame& frame) const noexcept override;
  bool handle(const drivers::CanFrame& frame, const JointMeasurement& meas, drivers::CanFrame& reply) noexcept override;
  void end_tick() noexcept override;
  double joint_torque_Nm(double q_rad, double qd_rad_s) const noexcept override;
  bool motor_mode() const noexcept override { return enabled_; }
  const DriveCounters& counters() const noexcept override { return counters_; }
  void reset() noexcept override;

  double motor_torque_Nm(double p_motor_rad, double v_motor_rad_s) const noexcept;
  std::uint32_t register_raw(std::uint8_t rid) const noexcept { return registers_[rid]; }

 private:
  bool handle_register(const drivers::CanFrame& frame, const JointMeasurement& meas, drivers::CanFrame& reply) noexcept;
  void state_reply(const JointMeasurement& meas, bool fd, drivers::CanFrame& reply) const noexcept;
  void reset_registers() noexcept;

  drivers::JointConfig joint_;
  DamiaoSetup setup_;
  drivers::damiao::MotorType motor_;   // what the motor really is
  drivers::MitRanges ranges_;          // its own packing ranges
  std::uint16_t esc_id_;
  std::uint32_t mst_id_;
  std::uint32_t watchdog_ticks_;
  bool enabled_ = false;
  bool got_command_ = false;
  std::uint32_t missed_ = 0;
  double zero_shift_rad_ = 0.0;
  drivers::MitCommand command_{};
  std::array<std::uint32_t, 256> registers_{};
  DriveCounters counters_;
};

}  // namespace stiffrt::sim_bus
