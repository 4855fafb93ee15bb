#include "stiffrt/sim_bus/mit_drive.hpp"

#include <algorithm>

namespace stiffrt::sim_bus {

using drivers::CanFrame;
using drivers::DecodeStatus;
using drivers::MitCodec;
using drivers::MitSpecial;

MitDrive::MitDrive(const drivers::JointConfig& joint, std::uint32_t host_id, std::uint32_t watchdog_ticks)
    : joint_(joint), host_id_(host_id), watchdog_ticks_(watchdog_ticks) {
  reset();
}

void MitDrive::reset() noexcept {
  motor_mode_ = false;
  got_command_ = false;
  missed_ = 0;
  zero_shift_rad_ = 0.0;
  counters_ = {};
  zero_command();
}

void MitDrive::zero_command() noexcept {
  command_ = {};
  command_.drive_id = joint_.drive_id;
}

bool MitDrive::addressed(const CanFrame& f) const noexcept {
  return !f.extended && !f.rtr && !f.error && !f.fd && f.id == joint_.drive_id;
}

double MitDrive::to_motor_position(double q) const noexcept {
  return joint_.direction * joint_.gear_ratio * q + joint_.zero_offset_rad - zero_shift_rad_;
}
double MitDrive::to_motor_velocity(double qd) const noexcept { return joint_.direction * joint_.gear_ratio * qd; }
double MitDrive::to_motor_torque(double tau) const noexcept { return joint_.direction * tau / joint_.gear_ratio; }

double MitDrive::motor_torque_Nm(double p, double v) const noexcept {
  if (!motor_mode_) return 0.0;
  const double tau = command_.kp_Nm_per_rad * (command_.position_rad - p) +
                     command_.kd_Nm_s_per_rad * (command_.velocity_rad_s - v) + command_.torque_Nm;
  return std::clamp(tau, joint_.ranges.torque_min_Nm, joint_.ranges.torque_max_Nm);
}

double MitDrive::joint_torque_Nm(double q, double qd) const noexcept {
  const double tau_m = motor_torque_Nm(to_motor_position(q), to_motor_velocity(qd));
  return joint_.direction * joint_.gear_ratio * tau_m;
}

bool MitDrive::handle(const CanFrame& frame, const JointMeasurement& meas, CanFrame& reply) noexcept {
  if (const auto special = MitCodec::special_kind(frame)) {
    ++counters_.specials;
    switch (*special) {
      case MitSpecial::kEnterMotorMode:
        motor_mode_ = true;
        zero_command();
        break;
      case MitSpecial::kExitMotorMode:
        motor_mode_ = false;
        zero_command();
        break;
      case MitSpecial::kSetZero:
        // The current position becomes zero (real firmware does this only
        // outside motor mode; we accept it either way and say so in docs/simulation.md).
        zero_shift_rad_ += to_motor_position(meas.position_rad);
        break;
    }
  } else {
    drivers::MitCommand cmd;
    if (MitCodec::decode_command(frame, joint_.ranges, cmd) == DecodeStatus::kOk) {
      if (motor_mode_) {
        command_ = cmd;
        got_command_ = true;
        ++counters_.commands;
      } else {
        ++counters_.ignored_commands;
      }
    } else {
      ++counters_.malformed;
    }
  }
  drivers::MitReply r;
  r.drive_id = joint_.drive_id;
  r.position_rad = to_motor_position(meas.position_rad);
  r.velocity_rad_s = to_motor_velocity(meas.velocity_rad_s);
  r.torque_Nm = to_motor_torque(meas.torque_Nm);
  r.has_status = joint_.reply_len == 8;
  r.temperature_C = 30.0;
  r.bus_voltage_V = 24.0;
  MitCodec::encode_reply(r, joint_.ranges, host_id_, joint_.reply_len, reply);
  ++counters_.replies;
  return true;
}

void MitDrive::end_tick() noexcept {
  if (got_command_) {
    missed_ = 0;
  } else if (missed_ < 0xFFFFFFFFu) {
    ++missed_;
    if (watchdog_ticks_ > 0 && missed_ == watchdog_ticks_ && motor_mode_) {
      zero_command();
      ++counters_.watchdog_trips;
    }
  }
  got_command_ = false;
}

}  // namespace stiffrt::sim_bus
