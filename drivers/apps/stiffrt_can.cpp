// stiffrt-can: look at CAN traffic as joint values.
//   stiffrt-can decode LOG --config FILE    candump log -> CSV of joint values over time
//   stiffrt-can budget --config FILE        bus load per bus at the configured tick rate
// FILE is a joint map, or a runtime config (a `robot:` key) whose joint map
// is inline or referenced; a runtime config's map is checked at its loop rate.
#include <cstdio>
#include <cmath>
#include <cstring>
#include <exception>
#include <iostream>
#include <optional>
#include <string>

#include <filesystem>

#include <yaml-cpp/yaml.h>

#include "stiffrt/common/bounded_file.hpp"
#include "stiffrt/common/strict_yaml.hpp"
#include "stiffrt/drivers/joint_map/bus_budget.hpp"
#include "stiffrt/drivers/buses/bus_uri.hpp"
#include "stiffrt/drivers/logs/candump_log.hpp"
#include "stiffrt/drivers/joint_map/joint_bus_map.hpp"
#include "stiffrt/drivers/logs/command_senders.hpp"

using namespace stiffrt::drivers;

namespace {

constexpr const char* kUsage =
    "usage:\n"
    "  stiffrt-can decode LOG --config FILE   print a candump log as joint values (CSV)\n"
    "  stiffrt-can budget --config FILE       print the bus budget of a joint map\n"
    "  stiffrt-can --help                     this text\n"
    "FILE: a joint map, or a runtime config (with a robot: key) whose joint_bus_map\n"
    "is inline or a path; a runtime config's map is checked at its loop.rate_hz.\n"
    "exit codes: 0 done, 1 budget refused, 2 bad flag, config or log\n";

// A usage error: the reason and the usage on stderr, exit 2.
int usage(const char* why) {
  std::fprintf(stderr, "stiffrt-can: %s\n%s", why, kUsage);
  return 2;
}

// --help: the usage on stdout, exit 0.
int help() {
  std::fputs(kUsage, stdout);
  return 0;
}

// The joint map of FILE: FILE itself, or the joint_bus_map of a runtime
// config (inline, or a path relative to the config), which must run at the
// config's loop rate (the runtime refuses any other, see runtime_config).
JointMapConfig joint_map_of(const std::string& path) {
  const std::string text = stiffrt::common::read_bounded_file(path, stiffrt::common::kMaxConfigBytes, "config file");
  const YAML::Node root = stiffrt::common::load_strict_yaml(text, path);
  if (!root.IsMap() || !root["robot"].IsDefined()) return parse_joint_map(text, path);
  const YAML::Node map = root["joint_bus_map"];
  JointMapConfig m;
  if (map.IsScalar()) {
    m = load_joint_map((std::filesystem::path(path).parent_path() / map.Scalar()).string());
  } else if (map.IsMap()) {
    m = parse_joint_map(stiffrt::common::emit_yaml(map), path + " (joint_bus_map)");
  } else {
    throw std::runtime_error(path + ": joint_bus_map: expected a path to a joint map or an inline mapping");
  }
  double rate_hz = 1000.0;  // the runtime's default loop.rate_hz
  if (const YAML::Node loop = root["loop"]; loop.IsMap() && loop["rate_hz"].IsDefined()) {
    rate_hz = loop["rate_hz"].as<double>();
  }
  if (std::abs(m.tick_rate_hz - rate_hz) > 1e-9 * rate_hz) {
    throw std::runtime_error(m.source + ": tick_rate_hz: " + std::to_string(m.tick_rate_hz) +
                             " Hz differs from loop.rate_hz " + std::to_string(rate_hz) + " Hz in " + path +
                             "; expected the loop's rate (the runtime refuses this config)");
  }
  return m;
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
  const JointBusMap map(joint_map_of(config_path), BudgetPolicy::kWarnOnly);
  const JointMapConfig& c = map.config();
  const auto records = read_candump_file(log_path);
  // An empty, binary or all-comment file holds no frame: that is bad input,
  // not an empty result.
  if (records.empty()) {
    throw std::runtime_error(log_path + ": no candump frame lines (\"(seconds.micros) iface id#data\"); "
                             "expected a candump -l log");
  }
  std::printf("time_s,interface,joint,name,kind,position_rad,velocity_rad_s,torque_Nm,kp_Nm_per_rad,"
              "kd_Nm_s_per_rad,temperature_C,error_code,bus_voltage_V\n");
  std::size_t unmapped_interface = 0, unknown = 0, malformed = 0, error_frames = 0;
  // Commands marked R among commands marked T: a second sender on the
  // drives' ids (command_senders.hpp). They are decoded like the others and
  // reported below.
  std::vector<std::optional<std::size_t>> record_bus;
  record_bus.reserve(records.size());
  for (const LogRecord& r : records) record_bus.push_back(bus_of(c, r.interface));
  const auto second = second_sender_commands(records, record_bus, map, CommandIds(map));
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
      std::printf("%.6f,%s,%zu,%s,feedback,%.6g,", t, r.interface.c_str(), *j + 1, c.joints[*j].name.c_str(),
                  q.position_rad);
      if (q.has_velocity) std::printf("%.6g", q.velocity_rad_s);
      std::printf(",%.6g,,,", q.torque_Nm);
      if (q.has_status) {
        std::printf("%.1f,%u,", q.temperature_C, q.error_code);
      } else {
        std::printf(",%u,", q.error_code);
      }
      if (q.has_bus_voltage) {
        std::printf("%.4f\n", q.bus_voltage_V);
      } else {
        std::printf("\n");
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
      std::printf("%.6f,%s,%zu,%s,%s,,,,,,,,\n", t, r.interface.c_str(), *j + 1, c.joints[*j].name.c_str(), kind);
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
    std::printf("%.6f,%s,%zu,%s,command,%.6g,%.6g,%.6g,%.6g,%.6g,,,\n", t, r.interface.c_str(), *j + 1,
                jc.name.c_str(), sign * (cmd.position_rad - jc.zero_offset_rad) / jc.gear_ratio,
                sign * cmd.velocity_rad_s / jc.gear_ratio, sign * cmd.torque_Nm * jc.gear_ratio,
                cmd.kp_Nm_per_rad * jc.gear_ratio * jc.gear_ratio, cmd.kd_Nm_s_per_rad * jc.gear_ratio * jc.gear_ratio);
  }
  std::fprintf(stderr, "stiffrt-can: %zu frames; %zu on interfaces not in %s, %zu not for any joint, %zu malformed, %zu error frames\n",
               records.size(), unmapped_interface, config_path.c_str(), unknown, malformed, error_frames);
  if (!second.empty()) {
    const LogRecord& first = records[second.front().record];
    std::fprintf(stderr,
                 "stiffrt-can: warning: second sender: %zu command frames on the drives' command ids are marked R "
                 "(received from another node; this log marks its own commands T), first at %s:%zu (joint %zu)\n",
                 second.size(), log_path.c_str(), first.line, second.front().joint + 1);
  }
  return 0;
}

int budget(const std::string& config_path) {
  const BudgetReport r = check_bus_budget(joint_map_of(config_path));
  std::fputs(r.summary().c_str(), stdout);
  return r.refused() ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage("missing command");
  const std::string cmd = argv[1];
  if (cmd == "--help" || cmd == "-h") return help();
  std::string config, log;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--config") {
      if (i + 1 >= argc) return usage("--config needs a FILE");
      if (!config.empty()) return usage("--config given twice");
      config = argv[++i];
    } else if (a == "--help" || a == "-h") {
      return help();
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
