// stiffrt-can: look at CAN traffic as joint values.
//   stiffrt-can decode LOG --config FILE    candump log -> CSV of joint values over time
//   stiffrt-can budget --config FILE        bus load per bus at the configured tick rate
// FILE is a joint map, or a runtime config (a `robot:` key) whose joint map
// is inline or referenced; a runtime config's map is checked at its loop rate.
//   stiffrt-can probe --config FILE         ask every Damiao motor what it is (read-only)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>
#include <cstring>
#include <exception>
#include <iostream>
#include <optional>
#include <string>

#include <filesystem>

#include <yaml-cpp/yaml.h>

#include "stiffrt/common/bounded_file.hpp"
#include "stiffrt/common/strict_yaml.hpp"
#include "stiffrt/drivers/buses/bus_set.hpp"
#include "stiffrt/common/checked_stdout.hpp"
#include "stiffrt/drivers/joint_map/bus_budget.hpp"
#include "stiffrt/drivers/buses/bus_uri.hpp"
#include "stiffrt/drivers/logs/candump_log.hpp"
#include "stiffrt/drivers/joint_map/joint_bus_map.hpp"
#include "stiffrt/drivers/logs/command_senders.hpp"
#include "stiffrt/drivers/protocols/damiao/damiao_codec.hpp"
#include "stiffrt/drivers/protocols/damiao/damiao_probe.hpp"

using namespace stiffrt::drivers;

namespace {

constexpr const char* kUsage =
    "usage:\n"
    "  stiffrt-can decode LOG --config FILE   print a candump log as joint values (CSV)\n"
    "  stiffrt-can budget --config FILE       print the bus budget of a joint map\n"
    "  stiffrt-can probe --config FILE        read-only check of the Damiao motors against the map\n"
    "  stiffrt-can --help                     this text\n"
    "FILE: a joint map, or a runtime config (with a robot: key) whose joint_bus_map\n"
    "is inline or a path; a runtime config's map is checked at its loop.rate_hz.\n"
    "exit codes: 0 done, 1 budget refused or probe found a problem, 2 bad flag, config, log or bus, 3 output lost\n"
    "(3: stdout closed, full or stalled)\n";

// A usage error: the reason and the usage on stderr, exit 2.
int usage(const char* why) {
  std::fprintf(stderr, "stiffrt-can: %s\n%s", why, kUsage);
  return 2;
}

// --help: the usage on stdout, exit 0.
int help() {
  stiffrt::common::print("%s", kUsage);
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

// A Damiao register frame: a request on 0x7FF or a reply from a master id,
// naming the ESC id of a damiao joint on this bus.
struct RegisterLine {
  std::size_t joint = 0;
  const char* kind = "";
  damiao::RegisterFrame frame;
};
std::optional<RegisterLine> damiao_register(const JointMapConfig& c, std::size_t bus, const CanFrame& f) {
  RegisterLine line;
  if (f.extended || !damiao::DamiaoCodec::decode_register(f, line.frame)) return std::nullopt;
  const bool request = f.id == damiao::kRegisterCanId;
  for (std::size_t j = 0; j < c.joints.size(); ++j) {
    const JointConfig& jc = c.joints[j];
    if (jc.bus_index != bus || jc.protocol != "damiao" || jc.drive_id != line.frame.esc_id) continue;
    if (!request && f.id != jc.reply_id) continue;
    line.joint = j;
    switch (line.frame.op) {
      case damiao::RegisterOp::kRead: line.kind = request ? "register_read" : "register_value"; break;
      case damiao::RegisterOp::kWrite: line.kind = request ? "register_write" : "register_written"; break;
      case damiao::RegisterOp::kSave: line.kind = "register_save"; break;
      case damiao::RegisterOp::kRefresh: line.kind = "refresh"; break;
    }
    return line;
  }
  return std::nullopt;
}

// Lines a decode did not print as joint values, by reason (the stderr tally).
struct DecodeCounts {
  std::size_t unmapped_interface = 0, unknown = 0, malformed = 0, error_frames = 0;
};

const char* fd_text(const CanFrame& f) { return f.fd ? "fd" : "classical"; }

// A drive→host reply as one CSV row of joint values. False: the claimed
// drive is not in the map or the reply does not decode.
bool print_feedback_row(const JointBusMap& map, const LogRecord& r, const CanFrame& f, std::size_t bus,
                        const FeedbackClaim& claim, double t) {
  const JointMapConfig& c = map.config();
  const auto j = claim.drive_id ? joint_of(c, bus, *claim.drive_id) : std::nullopt;
  DriveFeedback d;
  if (!j || map.protocol(*j).decode_feedback(f, d) != FeedbackStatus::kOk) return false;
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
  if (q.has_bus_voltage) stiffrt::common::print("%.4f", q.bus_voltage_V);
  if (q.has_rotor_temperature) {
    stiffrt::common::print(",%.1f,%s,%s,,\n", q.rotor_temperature_C,
                std::string(map.protocol(*j).status_name(q.error_code, q.status_word)).c_str(), fd_text(f));
  } else {
    stiffrt::common::print(",,,%s,,\n", fd_text(f));
  }
  return true;
}

// A host→drive MIT (or Damiao, same layout) command to joint j as one CSV
// row. False: the command does not decode.
bool print_command_row(const JointMapConfig& c, const LogRecord& r, std::size_t j, double t) {
  // Damiao commands may come as FD frames; the MIT layout is the same.
  CanFrame f = r.frame;
  if (c.joints[j].protocol == "damiao") {
    f.fd = false;
    f.fd_flags = 0;
  }
  if (const auto special = MitCodec::special_kind(f)) {
    const char* kind = *special == MitSpecial::kEnterMotorMode ? "enter_motor_mode"
                       : *special == MitSpecial::kExitMotorMode ? "exit_motor_mode"
                                                                 : "set_zero";
    stiffrt::common::print("%.6f,%s,%zu,%s,%s,,,,,,,,,,,%s,,\n", t, r.interface.c_str(), j + 1, c.joints[j].name.c_str(), kind,
                fd_text(r.frame));
    return true;
  }
  MitCommand cmd;
  if (MitCodec::decode_command(f, c.joints[j].ranges, cmd) != DecodeStatus::kOk) return false;
  const JointConfig& jc = c.joints[j];
  const double sign = jc.direction;
  // Same joint <-> drive relation as JointBusMap (position, velocity, torque, gains).
  stiffrt::common::print("%.6f,%s,%zu,%s,command,%.6g,%.6g,%.6g,%.6g,%.6g,,,,,,%s,,\n", t, r.interface.c_str(), j + 1,
              jc.name.c_str(), sign * (cmd.position_rad - jc.zero_offset_rad) / jc.gear_ratio,
              sign * cmd.velocity_rad_s / jc.gear_ratio, sign * cmd.torque_Nm * jc.gear_ratio,
              cmd.kp_Nm_per_rad * jc.gear_ratio * jc.gear_ratio, cmd.kd_Nm_s_per_rad * jc.gear_ratio * jc.gear_ratio,
              fd_text(r.frame));
  return true;
}

// One log record: feedback, a Damiao register frame or a command as a CSV
// row, else counted by why it is not one.
void decode_record(const JointBusMap& map, const LogRecord& r, DecodeCounts& n) {
  const JointMapConfig& c = map.config();
  const CanFrame& f = r.frame;
  const double t = static_cast<double>(f.timestamp_ns) * 1e-9;
  const auto bus = bus_of(c, r.interface);
  if (!bus) {
    ++n.unmapped_interface;
    return;
  }
  if (f.error) {
    ++n.error_frames;
    return;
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
    ++n.unknown;
    return;
  }
  if (claim.is_feedback && r.direction != Direction::kTx) {
    if (!print_feedback_row(map, r, f, *bus, claim, t)) ++n.malformed;
    return;
  }
  if (const auto reg = damiao_register(c, *bus, f)) {
    stiffrt::common::print("%.6f,%s,%zu,%s,%s,,,,,,,,,,,%s,%s,%.9g\n", t, r.interface.c_str(), reg->joint + 1,
                c.joints[reg->joint].name.c_str(), reg->kind, fd_text(f),
                std::string(damiao::rid_name(reg->frame.rid)).c_str(), reg->frame.value());
    return;
  }
  // Command: standard id = drive id.
  // (MIT commands only; CiA 402 RPDOs are counted as not decoded.)
  const auto j = f.extended ? std::nullopt : joint_of(c, *bus, static_cast<std::uint8_t>(f.id & 0x7F));
  if (!j || f.id > 0x7F || (c.joints[*j].protocol != "mit" && c.joints[*j].protocol != "damiao")) {
    ++n.unknown;
    return;
  }
  if (!print_command_row(c, r, *j, t)) ++n.malformed;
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
  stiffrt::common::print("time_s,interface,joint,name,kind,position_rad,velocity_rad_s,torque_Nm,kp_Nm_per_rad,"
              "kd_Nm_s_per_rad,temperature_C,error_code,bus_voltage_V,rotor_temperature_C,status,frame,"
              "register,register_value\n");
  // Commands marked R among commands marked T: a second sender on the
  // drives' ids (command_senders.hpp). They are decoded like the others and
  // reported below.
  std::vector<std::optional<std::size_t>> record_bus;
  record_bus.reserve(records.size());
  for (const LogRecord& r : records) record_bus.push_back(bus_of(c, r.interface));
  const auto second = second_sender_commands(records, record_bus, map, CommandIds(map));
  DecodeCounts n;
  for (const LogRecord& r : records) decode_record(map, r, n);
  std::fprintf(stderr, "stiffrt-can: %zu frames; %zu on interfaces not in %s, %zu not for any joint, %zu malformed, %zu error frames\n",
               records.size(), n.unmapped_interface, config_path.c_str(), n.unknown, n.malformed, n.error_frames);
  if (!second.empty()) {
    const LogRecord& first = records[second.front().record];
    std::fprintf(stderr,
                 "stiffrt-can: warning: second sender: %zu command frames on the drives' command ids are marked R "
                 "(received from another node; this log marks its own commands T), first at %s:%zu (joint %zu)\n",
                 second.size(), log_path.c_str(), first.line, second.front().joint + 1);
  }
  return 0;
}

// Read-only: register reads and one state refresh per Damiao motor, never an
// enable or a write. About 1 ms per round, 20 rounds a try, 3 tries a motor.
int probe(const std::string& config_path) {
  const JointMapConfig config = joint_map_of(config_path);
  BusSet buses = BusSet::open(config);
  const auto pump = [] { std::this_thread::sleep_for(std::chrono::milliseconds(1)); };
  const damiao::ProbeReport r = damiao::probe_damiao_motors(config, buses, pump);
  if (r.survey.empty()) throw std::runtime_error(config_path + ": joints: no joint with protocol: damiao to probe");
  stiffrt::common::print("%s", r.table.c_str());
  stiffrt::common::print("%s", r.findings.c_str());
  return r.exit_code;
}

int budget(const std::string& config_path) {
  const JointMapConfig config = joint_map_of(config_path);
  const BudgetReport r = check_bus_budget(config);
  stiffrt::common::print("%s", r.summary().c_str());
  // An FD bus, and what the same joints would need on classical CAN.
  JointMapConfig classical = config;
  bool any_fd = false;
  for (BusConfig& b : classical.buses) {
    any_fd = any_fd || b.data_bitrate_bps > 0;
    b.data_bitrate_bps = 0;
  }
  if (any_fd) {
    const BudgetReport without = check_bus_budget(classical);
    for (std::size_t b = 0; b < config.buses.size(); ++b) {
      if (config.buses[b].data_bitrate_bps == 0) continue;
      stiffrt::common::print("bus %s without CAN FD (classical frames at %u bit/s): %zu joints fit, %zu with 25 %% headroom "
                  "(%.1f %% for these %zu joints)\n",
                  config.buses[b].name.c_str(), config.buses[b].bitrate_bps, without.buses[b].joints_fit,
                  without.buses[b].joints_fit_headroom, 100.0 * without.buses[b].load, without.buses[b].joints);
    }
  }
  return r.refused() ? 1 : 0;
}

}  // namespace

int run(int argc, char** argv) {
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
    if (cmd == "probe") {
      if (config.empty()) return usage("probe needs --config FILE");
      if (!log.empty()) return usage(("unexpected argument " + log).c_str());
      return probe(config);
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
