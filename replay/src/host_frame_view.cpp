// How `stiffrt replay` reads a host→drive frame back as a person would
// (replay_log.hpp): which joint, what kind, the fields joint-side in SI units
// through the joint map's own drive → joint conversion.
#include <cstdint>
#include <optional>

#include "stiffrt/drivers/protocols/cia402/cia402_codec.hpp"
#include "stiffrt/drivers/protocols/mit/mit_protocol.hpp"
#include "stiffrt/replay/replay_log.hpp"

namespace stiffrt::firmware_rt {

using drivers::CanFrame;
using drivers::JointBusMap;
using drivers::JointMapConfig;

namespace {

std::optional<std::size_t> joint_on_bus(const JointMapConfig& c, std::size_t bus, std::uint32_t drive_id,
                                        const char* protocol) {
  for (std::size_t j = 0; j < c.joints.size(); ++j) {
    const auto& jc = c.joints[j];
    if (jc.bus_index == bus && jc.drive_id == drive_id && jc.protocol == protocol) return j;
  }
  return std::nullopt;
}

}  // namespace

bool is_disable_frame(const HostFrameView& v) {
  if (v.kind == "exit_motor_mode") return true;
  // CiA 402: a controlword that leaves operation enabled (disable voltage, shutdown, quick stop).
  if (v.kind == "rpdo1") {
    for (const auto& f : v.fields) {
      if (f.name == "controlword") return f.value == 0x0000 || f.value == 0x0006 || f.value == 0x0002;
    }
  }
  return false;
}

HostFrameView describe_host_frame(const CanFrame& f, const JointBusMap& map) {
  using namespace drivers;
  HostFrameView v;
  v.kind = "unknown";
  if (f.error || f.rtr) return v;
  const JointMapConfig& c = map.config();
  if (!f.extended && f.id >= 1 && f.id <= 0x7F) {
    // A Damiao motor takes the MIT layout (and the same enable, disable and
    // set-zero frames) with its motor type's ranges, as a classical or a CAN
    // FD frame; an MIT drive only as a classical one.
    std::optional<std::size_t> j = f.fd ? std::nullopt : joint_on_bus(c, f.bus, f.id, "mit");
    if (!j) j = joint_on_bus(c, f.bus, f.id, "damiao");
    if (j) {
      v.joint = j;
      CanFrame layout = f;  // the MIT codec reads classical frames; the bytes are the same
      layout.fd = false;
      layout.fd_flags = 0;
      if (const auto special = MitCodec::special_kind(layout)) {
        v.kind = *special == MitSpecial::kEnterMotorMode ? "enter_motor_mode"
                 : *special == MitSpecial::kExitMotorMode ? "exit_motor_mode"
                                                           : "set_zero";
        return v;
      }
      MitCommand cmd;
      const JointConfig& jc = c.joints[*j];
      if (MitCodec::decode_command(layout, jc.ranges, cmd) != DecodeStatus::kOk) return v;
      // The map's own drive -> joint conversion (direction, offset, gear).
      DriveFeedback as_drive;
      as_drive.position_rad = cmd.position_rad;
      as_drive.velocity_rad_s = cmd.velocity_rad_s;
      as_drive.torque_Nm = cmd.torque_Nm;
      const drivers::JointFeedback joint = map.to_joint(*j, as_drive);
      const double g2 = jc.gear_ratio * jc.gear_ratio;
      v.kind = "torque";
      v.fields = {{"torque_Nm", joint.torque_Nm},
                  {"position_rad", joint.position_rad},
                  {"velocity_rad_s", joint.velocity_rad_s},
                  {"kp_Nm_per_rad", cmd.kp_Nm_per_rad * g2},
                  {"kd_Nm_s_per_rad", cmd.kd_Nm_s_per_rad * g2}};
      v.torque_Nm = joint.torque_Nm;
      v.torque_resolution_Nm = (jc.ranges.torque_max_Nm - jc.ranges.torque_min_Nm) / 4095.0 * jc.gear_ratio;
      return v;
    }
  }
  if (f.fd) return v;  // CANopen is classical CAN
  if (!f.extended && f.id == kCanopenSyncId) {
    v.kind = "sync";
    return v;
  }
  if (!f.extended && f.id == kCanopenNmtId && f.len == 2) {
    v.kind = "nmt";
    if (const auto j = joint_on_bus(c, f.bus, f.data[1], "cia402")) v.joint = j;
    v.fields = {{"nmt_command", static_cast<double>(f.data[0])}};
    return v;
  }
  if (!f.extended && f.id > kCanopenRpdo1Base && f.id <= kCanopenRpdo1Base + 0x7F && f.len == 4) {
    if (const auto j = joint_on_bus(c, f.bus, f.id - kCanopenRpdo1Base, "cia402")) {
      const JointConfig& jc = c.joints[*j];
      const auto controlword = static_cast<std::uint16_t>(f.data[0] | (f.data[1] << 8));
      const auto permille = static_cast<std::int16_t>(f.data[2] | (f.data[3] << 8));
      DriveFeedback as_drive;
      as_drive.torque_Nm = permille * jc.cia402.rated_torque_Nm / 1000.0;
      v.joint = j;
      v.kind = "rpdo1";
      v.torque_Nm = map.to_joint(*j, as_drive).torque_Nm;
      v.torque_resolution_Nm = jc.cia402.rated_torque_Nm / 1000.0 * jc.gear_ratio;
      v.fields = {{"torque_Nm", *v.torque_Nm}, {"controlword", static_cast<double>(controlword)}};
    }
  }
  return v;
}

}  // namespace stiffrt::firmware_rt
