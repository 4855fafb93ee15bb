#include "bus_log.hpp"

#include <cmath>
#include <stdexcept>

#include "stiffrt/drivers/logs/candump_log.hpp"
#include "stiffrt/drivers/protocols/mit/mit_protocol.hpp"

namespace stiffrt::firmware_rt::test {

double torque_lsb_Nm(const drivers::JointConfig& joint) {
  return (joint.ranges.torque_max_Nm - joint.ranges.torque_min_Nm) / 4095.0 * joint.gear_ratio;
}

BusLog decode_bus_log(const std::string& path, const drivers::JointMapConfig& map, std::int64_t t0_ns,
                      std::int64_t tick0, std::int64_t period_ns) {
  BusLog log;
  log.joints.resize(map.joints.size());
  for (const auto& record : drivers::read_candump_file(path)) {
    ++log.frames;
    const auto& f = record.frame;
    const std::int64_t tick =
        tick0 + std::llround(static_cast<double>(f.timestamp_ns - t0_ns) / static_cast<double>(period_ns));
    bool matched = false;
    for (std::size_t j = 0; j < map.joints.size(); ++j) {
      const auto& joint = map.joints[j];
      const auto& bus = map.buses[joint.bus_index];
      if (record.interface != bus.name || joint.protocol != "mit") continue;
      const double dir = joint.direction;
      const double gear = joint.gear_ratio;
      if (record.direction == drivers::Direction::kTx && f.id == joint.drive_id) {
        matched = true;
        if (const auto special = drivers::MitCodec::special_kind(f)) {
          if (*special == drivers::MitSpecial::kExitMotorMode) log.joints[j].exit_motor_mode.push_back(tick);
          if (*special == drivers::MitSpecial::kEnterMotorMode) log.joints[j].enter_motor_mode.push_back(tick);
          break;
        }
        drivers::MitCommand c;
        if (drivers::MitCodec::decode_command(f, joint.ranges, c) != drivers::DecodeStatus::kOk) {
          throw std::runtime_error(path + ": an undecodable command frame to joint " + std::to_string(j + 1));
        }
        log.joints[j].commands.push_back({tick, dir * gear * c.torque_Nm, c.kp_Nm_per_rad, c.kd_Nm_s_per_rad});
        break;
      }
      if (record.direction == drivers::Direction::kRx && f.id == bus.host_id && f.len >= 1 &&
          f.data[0] == joint.drive_id) {
        matched = true;
        drivers::MitReply r;
        if (drivers::MitCodec::decode_reply(f, joint.ranges, r) == drivers::DecodeStatus::kOk) {
          log.joints[j].replies.push_back({tick, dir * (r.position_rad - joint.zero_offset_rad) / gear,
                                           dir * r.velocity_rad_s / gear, dir * gear * r.torque_Nm});
        }
        break;
      }
    }
    if (!matched) ++log.unmatched;
  }
  return log;
}

}  // namespace stiffrt::firmware_rt::test
