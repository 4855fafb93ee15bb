// One emulated Damiao DM-J motor (damiao_drive.hpp).
#include "stiffrt/sim_bus/damiao_drive.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace stiffrt::sim_bus {

using drivers::CanFrame;
using drivers::MitSpecial;
using drivers::damiao::DamiaoCodec;
using drivers::damiao::RegisterOp;

namespace {

drivers::damiao::MotorType motor_of(const drivers::JointConfig& joint, const DamiaoSetup& setup) {
  const std::string& name = setup.motor.empty() ? joint.motor : setup.motor;
  const auto t = drivers::damiao::find_motor_type(name);
  if (!t) {
    throw std::invalid_argument("drive.damiao: joint " + std::to_string(setup.joint + 1) + " motor: value '" + name +
                                "': expected one of " + std::string(drivers::damiao::motor_type_list()));
  }
  return *t;
}

// A classical copy of an FD frame, for the MIT codec's command decoder.
CanFrame as_classical(const CanFrame& f) noexcept {
  CanFrame c = f;
  c.fd = false;
  c.fd_flags = 0;
  return c;
}

}  // namespace

DamiaoDrive::DamiaoDrive(const drivers::JointConfig& joint, const DamiaoSetup& setup, std::uint32_t watchdog_ticks)
    : joint_(joint),
      setup_(setup),
      motor_(motor_of(joint, setup)),
      ranges_(drivers::damiao::ranges_of(motor_)),
      esc_id_(static_cast<std::uint16_t>(setup.esc_id >= 0 ? setup.esc_id : joint.drive_id)),
      mst_id_(static_cast<std::uint32_t>(setup.mst_id >= 0 ? setup.mst_id : static_cast<int>(joint.reply_id))),
      watchdog_ticks_(watchdog_ticks) {
  reset();
}

void DamiaoDrive::reset_registers() noexcept {
  registers_.fill(0);
  const auto f = [](double v) { return DamiaoCodec::register_bits(21, v); };  // a float register's bits
  registers_[7] = mst_id_;
  registers_[8] = esc_id_;
  registers_[9] = 0;  // TIMEOUT: off
  registers_[10] = setup_.ctrl_mode;
  registers_[13] = 1;  // hw_ver, sw_ver, sub_ver: the simulator's own numbers
  registers_[14] = 1;
  registers_[36] = 0;
  registers_[35] = 4;  // can_br: 1 Mbit/s in the vendor's table
  registers_[21] = f(motor_.pmax_rad);
  registers_[22] = f(motor_.vmax_rad_s);
  registers_[23] = f(motor_.tmax_Nm);
}

void DamiaoDrive::reset() noexcept {
  enabled_ = false;
  got_command_ = false;
  missed_ = 0;
  zero_shift_rad_ = 0.0;
  command_ = {};
  counters_ = {};
  reset_registers();
}

bool DamiaoDrive::addressed(const CanFrame& f) const noexcept {
  if (f.extended || f.rtr || f.error) return false;
  if (f.id == drivers::damiao::kRegisterCanId) {
    return f.len == 8 && (f.data[0] | (f.data[1] << 8)) == esc_id_;
  }
  return f.id == esc_id_;
}

double DamiaoDrive::motor_torque_Nm(double p, double v) const noexcept {
  if (!enabled_) return 0.0;
  const double tau = command_.kp_Nm_per_rad * (command_.position_rad - p) +
                     command_.kd_Nm_s_per_rad * (command_.velocity_rad_s - v) + command_.torque_Nm;
  return std::clamp(tau, -motor_.tmax_Nm, motor_.tmax_Nm);
}

double DamiaoDrive::joint_torque_Nm(double q, double qd) const noexcept {
  const double p = joint_.direction * joint_.gear_ratio * q + joint_.zero_offset_rad - zero_shift_rad_;
  const double v = joint_.direction * joint_.gear_ratio * qd;
  return joint_.direction * joint_.gear_ratio * motor_torque_Nm(p, v);
}

void DamiaoDrive::state_reply(const JointMeasurement& m, bool fd, CanFrame& reply) const noexcept {
  drivers::damiao::Reply r;
  r.status = enabled_ ? 1 : 0;
  r.position_rad = joint_.direction * joint_.gear_ratio * m.position_rad + joint_.zero_offset_rad - zero_shift_rad_;
  r.velocity_rad_s = joint_.direction * joint_.gear_ratio * m.velocity_rad_s;
  r.torque_Nm = joint_.direction * m.torque_Nm / joint_.gear_ratio;
  const double load = r.torque_Nm / motor_.tmax_Nm;
  r.mos_temperature_C = 32.0 + 10.0 * load * load;
  r.rotor_temperature_C = 30.0 + 20.0 * load * load;
  const bool reply_fd = fd && !setup_.classical_replies;
  DamiaoCodec::encode_reply(mst_id_, esc_id_, r, ranges_, {reply_fd, reply_fd}, reply);
}

bool DamiaoDrive::handle_register(const CanFrame& f, const JointMeasurement& meas, CanFrame& reply) noexcept {
  drivers::damiao::RegisterFrame req;
  if (!DamiaoCodec::decode_register(f, req)) {
    ++counters_.malformed;
    return false;
  }
  const bool fd = f.fd && !setup_.classical_replies;
  switch (req.op) {
    case RegisterOp::kRead:
      req.raw = registers_[req.rid];
      ++counters_.register_reads;
      break;
    case RegisterOp::kWrite:
      registers_[req.rid] = req.raw;
      ++counters_.register_writes;
      break;
    case RegisterOp::kSave:
      ++counters_.register_saves;
      return false;
    case RegisterOp::kRefresh:
      state_reply(meas, f.fd, reply);
      ++counters_.replies;
      return true;
  }
  DamiaoCodec::encode_register_reply(mst_id_, req, {fd, fd}, reply);
  ++counters_.replies;
  return true;
}

bool DamiaoDrive::handle(const CanFrame& frame, const JointMeasurement& meas, CanFrame& reply) noexcept {
  if (setup_.silent) return false;
  if (frame.id == drivers::damiao::kRegisterCanId) return handle_register(frame, meas, reply);
  const CanFrame c = as_classical(frame);
  if (const auto special = drivers::MitCodec::special_kind(c)) {
    ++counters_.specials;
    if (*special == MitSpecial::kEnterMotorMode) enabled_ = setup_.ctrl_mode == drivers::damiao::kCtrlModeMit;
    if (*special == MitSpecial::kExitMotorMode) enabled_ = false;
    if (*special != MitSpecial::kSetZero) command_ = {};
    if (*special == MitSpecial::kSetZero) {
      zero_shift_rad_ += joint_.direction * joint_.gear_ratio * meas.position_rad + joint_.zero_offset_rad - zero_shift_rad_;
    }
  } else {
    drivers::MitCommand cmd;
    if (drivers::MitCodec::decode_command(c, ranges_, cmd) == drivers::DecodeStatus::kOk) {
      if (enabled_) {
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
  state_reply(meas, frame.fd, reply);
  ++counters_.replies;
  return true;
}

void DamiaoDrive::end_tick() noexcept {
  if (got_command_) {
    missed_ = 0;
  } else if (missed_ < 0xFFFFFFFFu) {
    ++missed_;
    if (watchdog_ticks_ > 0 && missed_ == watchdog_ticks_ && enabled_) {
      command_ = {};
      ++counters_.watchdog_trips;
    }
  }
  got_command_ = false;
}

}  // namespace stiffrt::sim_bus
