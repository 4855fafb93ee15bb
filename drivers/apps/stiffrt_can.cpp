// stiffrt-can: look at CAN traffic as joint values.
//   stiffrt-can decode LOG --config FILE    candump log -> CSV of joint values over time
//   stiffrt-can budget --config FILE        bus load per bus at the configured tick rate
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <optional>
#include <string>

#include "stiffrt/common/checked_stdout.hpp"
#include "stiffrt/drivers/joint_map/bus_budget.hpp"
#include "stiffrt/drivers/buses/bus_uri.hpp"
#include "stiffrt/drivers/logs/candump_log.hpp"
#include "stiffrt/drivers/joint_map/joint_bus_map.hpp"

using namespace stiffrt::drivers;

namespace {

int usage(const char* why) {
  if (why) std::fprintf(stderr, "stiffrt-can: %s\n", why);
  std::fprintf(stderr,
               "usage:\n"
               "  stiffrt-can decode LOG --config FILE   print a candump log as joint values (CSV)\n"
               "  stiffrt-can budget --config FILE       print the bus budget of a joint map\n"
               "exit codes: 0 done, 1 budget refused, 2 bad flag, config or log, 3 output lost\n"
               "(stdout closed, full or stalled)\n");
  return 2;
}

// The bus a log line belongs to: the bus named like the interface, or the bus
// whose URI names that interface (socketcan:can0 -> can0).
std::optional<std::size_t> bus_of(const JointMapConfig& c, const std::string& interface) {
  for (std::size_t b = 0; b < c.buses.size(); ++b) {
    if (c.buses[b].name == interface) return b;
  }
  for (std::size_t b = 0; b < c.buses.size(); ++b) {
    try {
      const BusUri u = parse_bus_uri(c.buses[b].uri);
      if (u.target == interface) return b;
    } catch (const BusOpenError&) {
    }
  }
  return std::nullopt;
}

std::optional<std::size_t> joint_of(const JointMapConfig& c, std::size_t bus, std::uint8_t drive_id) {
  for (std::size_t j = 0; j < c.joints.size(); ++j) {
    if (c.joints[j].bus_index == bus && c.joints[j].drive_id == drive_id) return j;
  }
  return std::nullopt;
}

int decode(const std::string& log_path, const std::string& config_path) {
  const JointBusMap map(load_joint_map(config_path), BudgetPolicy::kWarnOnly);
  const JointMapConfig& c = map.config();
  const auto records = read_candump_file(log_path);
  // An empty, binary or all-comment file holds no frame: that is bad input,
  // not an empty result.
  if (records.empty()) {
    throw std::runtime_error(log_path + ": no candump frame lines (\"(seconds.micros) iface id#data\"); "
                             "expected a candump -l log");
  }
  stiffrt::common::print("time_s,interface,joint,name,kind,position_rad,velocity_rad_s,torque_Nm,kp_Nm_per_rad,"
              "kd_Nm_s_per_rad,temperature_C,error_code,bus_voltage_V\n");
  std::size_t unmapped_interface = 0, unknown = 0, malformed = 0, error_frames = 0;
  for (const LogRecord& r : records) {
    const CanFrame& f = r.frame;
    const double t = static_cast<double>(f.timestamp_ns) * 1e-9;
    const auto bus = bus_of(c, r.interface);
    if (!bus) {
      ++unmapped_interface;
      continue;
    }
    if (f.error) {
      ++error_frames;
      continue;
    }
    // Feedback: whichever protocol on this bus recognises the frame names the drive.
    FeedbackClaim claim;
    bool bus_has_joints = false;
    for (std::size_t j = 0; j < c.joints.size() && !claim.is_feedback; ++j) {
      if (c.joints[j].bus_index != *bus) continue;
      bus_has_joints = true;
      claim = map.protocol(j).claim(f);
    }
    if (!bus_has_joints) {
      ++unknown;
      continue;
    }
    if (claim.is_feedback && r.direction != Direction::kTx) {
      const auto j = claim.drive_id ? joint_of(c, *bus, *claim.drive_id) : std::nullopt;
      DriveFeedback d;
      if (!j || map.protocol(*j).decode_feedback(f, d) != FeedbackStatus::kOk) {
        ++malformed;
        continue;
      }
      const JointFeedback q = map.to_joint(*j, d);
      stiffrt::common::print("%.6f,%s,%zu,%s,feedback,%.6g,", t, r.interface.c_str(), *j + 1, c.joints[*j].name.c_str(),
                  q.position_rad);
      if (q.has_velocity) stiffrt::common::print("%.6g", q.velocity_rad_s);
      stiffrt::common::print(",%.6g,,,", q.torque_Nm);
      if (q.has_status) {
        stiffrt::common::print("%.1f,%u,", q.temperature_C, q.error_code);
      } else {
        stiffrt::common::print(",%u,", q.error_code);
      }
      if (q.has_bus_voltage) {
        stiffrt::common::print("%.4f\n", q.bus_voltage_V);
      } else {
        stiffrt::common::print("\n");
      }
      continue;
    }
    // Command: standard id = drive id.
    // (MIT commands only; CiA 402 RPDOs are counted as not decoded.)
    const auto j = f.extended ? std::nullopt : joint_of(c, *bus, static_cast<std::uint8_t>(f.id & 0x7F));
    if (!j || f.id > 0x7F || c.joints[*j].protocol != "mit") {
      ++unknown;
      continue;
    }
    if (const auto special = MitCodec::special_kind(f)) {
      const char* kind = *special == MitSpecial::kEnterMotorMode ? "enter_motor_mode"
                         : *special == MitSpecial::kExitMotorMode ? "exit_motor_mode"
                                                                   : "set_zero";
      stiffrt::common::print("%.6f,%s,%zu,%s,%s,,,,,,,,\n", t, r.interface.c_str(), *j + 1, c.joints[*j].name.c_str(), kind);
      continue;
    }
    MitCommand cmd;
    if (MitCodec::decode_command(f, c.joints[*j].ranges, cmd) != DecodeStatus::kOk) {
      ++malformed;
      continue;
    }
    const JointConfig& jc = c.joints[*j];
    const double sign = jc.direction;
    // Same joint <-> drive relation as JointBusMap (position, velocity, torque, gains).
    stiffrt::common::print("%.6f,%s,%zu,%s,command,%.6g,%.6g,%.6g,%.6g,%.6g,,,\n", t, r.interface.c_str(), *j + 1,
                jc.name.c_str(), sign * (cmd.position_rad - jc.zero_offset_rad) / jc.gear_ratio,
                sign * cmd.velocity_rad_s / jc.gear_ratio, sign * cmd.torque_Nm * jc.gear_ratio,
                cmd.kp_Nm_per_rad * jc.gear_ratio * jc.gear_ratio, cmd.kd_Nm_s_per_rad * jc.gear_ratio * jc.gear_ratio);
  }
  std::fprintf(stderr, "stiffrt-can: %zu frames; %zu on interfaces not in %s, %zu not for any joint, %zu malformed, %zu error frames\n",
               records.size(), unmapped_interface, config_path.c_str(), unknown, malformed, error_frames);
  return 0;
}

int budget(const std::string& config_path) {
  const BudgetReport r = check_bus_budget(load_joint_map(config_path));
  std::cout << r.summary();
  return r.refused() ? 1 : 0;
}

}  // namespace

int run(int argc, char** argv) {
  if (argc < 2) return usage("missing command");
  const std::string cmd = argv[1];
  std::string config, log;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--config") {
      if (i + 1 >= argc) return usage("--config needs a FILE");
      if (!config.empty()) return usage("--config given twice");
      config = argv[++i];
    } else if (a == "--help" || a == "-h") {
      return usage(nullptr);
    } else if (a.starts_with("--")) {
      return usage(("unknown option " + a).c_str());
    } else if (log.empty()) {
      log = a;
    } else {
      return usage(("unexpected argument " + a).c_str());
    }
  }
  try {
    if (cmd == "decode") {
      if (log.empty()) return usage("decode needs a LOG file");
      if (config.empty()) return usage("decode needs --config FILE");
      return decode(log, config);
    }
    if (cmd == "budget") {
      if (config.empty()) return usage("budget needs --config FILE");
      return budget(config);
    }
    return usage(("unknown command " + cmd).c_str());
  } catch (const std::exception& e) {
    // Bad input (a config, a log, a file that is not one): exit 2 like the other tools.
    std::fprintf(stderr, "stiffrt-can: error: %s\n", e.what());
    return 2;
  }
}

// Every line of a decode must reach stdout: a closed pipe, /dev/full or a
// full disk is exit 3 naming stdout (checked_stdout.hpp), never exit 0.
int main(int argc, char** argv) {
  stiffrt::common::install_checked_stdout();
  return stiffrt::common::finish_stdout("stiffrt-can", run(argc, argv));
}
