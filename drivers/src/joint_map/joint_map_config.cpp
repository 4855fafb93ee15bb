#include "stiffrt/error.hpp"
#include "stiffrt/drivers/joint_map/joint_map_config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <set>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "stiffrt/common/bounded_file.hpp"
#include "stiffrt/common/printable.hpp"
#include "stiffrt/drivers/protocols/damiao/damiao_motor_protocol.hpp"
#include "stiffrt/common/strict_yaml.hpp"

namespace stiffrt::drivers {
namespace {

// Joint numbers shown to people are 1-based: "joints[0].bus" also says "(joint 1)".
std::string with_joint_number(const std::string& key) {
  if (key.rfind("joints[", 0) != 0) return key;
  const auto close = key.find(']');
  if (close == std::string::npos) return key;
  try {
    return key + " (joint " + std::to_string(std::stoul(key.substr(7, close - 7)) + 1) + ")";
  } catch (const std::exception&) {
    return key;
  }
}

[[noreturn]] void fail(const std::string& source, const std::string& key, const std::string& value,
                       const std::string& expected) {
  throw Error(ErrorKind::kConfig, source + ": " + with_joint_number(key) + ": value '" + common::printable(value, 80) + "': expected " + expected,
              ErrorContext{source, with_joint_number(key), {}});
}

std::string show(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "<missing>";
  if (n.IsScalar()) return n.Scalar();
  return n.IsSequence() ? "<list>" : "<map>";
}

template <typename T>
T get(const YAML::Node& parent, const std::string& key, const std::string& path, const std::string& source,
      const std::string& expected) {
  const YAML::Node n = parent[key];
  if (!n.IsDefined() || !n.IsScalar()) fail(source, path + key, show(n), expected);
  if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
    // Numbers strictly: a quoted "1000" is a string, hexadecimal and .inf are refused.
    if (common::is_quoted(n)) fail(source, path + key, "\"" + n.Scalar() + "\" (quoted)", expected);
    if constexpr (std::is_floating_point_v<T>) {
      const auto v = common::yaml_number(n);
      if (!v) fail(source, path + key, show(n), expected);
      return static_cast<T>(*v);
    } else {
      const auto v = common::yaml_integer(n);
      if (!v) fail(source, path + key, show(n), expected);
      return static_cast<T>(*v);
    }
  }
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    fail(source, path + key, show(n), expected);
  }
}

template <typename T>
T get_or(const YAML::Node& parent, const std::string& key, T fallback, const std::string& path,
         const std::string& source, const std::string& expected) {
  if (!parent[key].IsDefined()) return fallback;
  return get<T>(parent, key, path, source, expected);
}

double get_double(const YAML::Node& parent, const std::string& key, double fallback, const std::string& path,
                  const std::string& source) {
  const double x = get_or<double>(parent, key, fallback, path, source, "a finite number");
  if (!std::isfinite(x)) fail(source, path + key, show(parent[key]), "a finite number");
  return x;
}

void check_keys(const YAML::Node& map, const std::set<std::string>& allowed, const std::string& path,
                const std::string& source) {
  for (const auto& kv : map) {
    const std::string k = kv.first.as<std::string>();
    if (!allowed.count(k)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(source, path + k, show(kv.second), "a known key (" + list + ")");
    }
  }
}

// The keys of `ranges:`, each with the field it sets, in the order they are read.
struct RangeKey {
  const char* key;
  double MitRanges::*field;
};
constexpr RangeKey kRangeKeys[] = {
    {"position_min_rad", &MitRanges::position_min_rad},
    {"position_max_rad", &MitRanges::position_max_rad},
    {"velocity_min_rad_s", &MitRanges::velocity_min_rad_s},
    {"velocity_max_rad_s", &MitRanges::velocity_max_rad_s},
    {"kp_min_Nm_per_rad", &MitRanges::kp_min_Nm_per_rad},
    {"kp_max_Nm_per_rad", &MitRanges::kp_max_Nm_per_rad},
    {"kd_min_Nm_s_per_rad", &MitRanges::kd_min_Nm_s_per_rad},
    {"kd_max_Nm_s_per_rad", &MitRanges::kd_max_Nm_s_per_rad},
    {"torque_min_Nm", &MitRanges::torque_min_Nm},
    {"torque_max_Nm", &MitRanges::torque_max_Nm},
    {"temperature_offset_C", &MitRanges::temperature_offset_C},
    {"bus_voltage_min_V", &MitRanges::bus_voltage_min_V},
    {"bus_voltage_max_V", &MitRanges::bus_voltage_max_V},
};

MitRanges parse_ranges(const YAML::Node& n, const std::string& path, const std::string& source,
                       const MitRanges& base = MitRanges{}) {
  MitRanges r = base;
  if (!n.IsDefined()) return r;
  if (!n.IsMap()) fail(source, path.substr(0, path.size() - 1), show(n), "a map of motor ranges");
  std::set<std::string> allowed;
  for (const RangeKey& k : kRangeKeys) allowed.insert(k.key);
  check_keys(n, allowed, path, source);
  for (const RangeKey& k : kRangeKeys) r.*k.field = get_double(n, k.key, r.*k.field, path, source);
  const auto pair = [&](const char* lo, const char* hi, double a, double b) {
    if (!(a < b)) {
      std::ostringstream v;
      v << a << " .. " << b;
      fail(source, path + lo + "/" + hi, v.str(), "min < max");
    }
  };
  pair("position_min_rad", "position_max_rad", r.position_min_rad, r.position_max_rad);
  pair("velocity_min_rad_s", "velocity_max_rad_s", r.velocity_min_rad_s, r.velocity_max_rad_s);
  pair("kp_min_Nm_per_rad", "kp_max_Nm_per_rad", r.kp_min_Nm_per_rad, r.kp_max_Nm_per_rad);
  pair("kd_min_Nm_s_per_rad", "kd_max_Nm_s_per_rad", r.kd_min_Nm_s_per_rad, r.kd_max_Nm_s_per_rad);
  pair("bus_voltage_min_V", "bus_voltage_max_V", r.bus_voltage_min_V, r.bus_voltage_max_V);
  pair("torque_min_Nm", "torque_max_Nm", r.torque_min_Nm, r.torque_max_Nm);
  return r;
}

// buses[i]: name, URI, bit rates and the host id.
BusConfig parse_bus(const YAML::Node& b, std::size_t i, const std::string& source) {
  const std::string path = "buses[" + std::to_string(i) + "].";
  if (!b.IsMap()) fail(source, path.substr(0, path.size() - 1), show(b), "a map with name, uri, bitrate_bps");
  check_keys(b, {"name", "uri", "bitrate_bps", "data_bitrate_bps", "host_id"}, path, source);
  BusConfig bus;
  bus.name = get<std::string>(b, "name", path, source, "a bus name");
  bus.uri = get<std::string>(b, "uri", path, source, "a bus URI such as socketcan:can0 or loopback:sim");
  const auto bitrate = get_or<long long>(b, "bitrate_bps", bus.bitrate_bps, path, source, "a bitrate in bit/s");
  if (bitrate < 10'000 || bitrate > 8'000'000) fail(source, path + "bitrate_bps", show(b["bitrate_bps"]),
                                                    "a bitrate in 10000..8000000 bit/s");
  bus.bitrate_bps = static_cast<std::uint32_t>(bitrate);
  const auto data_rate = get_or<long long>(b, "data_bitrate_bps", 0, path, source, "a CAN FD data bit rate in bit/s");
  if (data_rate != 0 && (data_rate < bitrate || data_rate > 10'000'000)) {
    fail(source, path + "data_bitrate_bps", show(b["data_bitrate_bps"]),
         "0 (classical CAN) or a CAN FD data-phase rate from bitrate_bps up to 10000000 bit/s");
  }
  bus.data_bitrate_bps = static_cast<std::uint32_t>(data_rate);
  const auto host = get_or<long long>(b, "host_id", bus.host_id, path, source, "an 11-bit CAN id");
  if (host < 0 || host > 0x7FF) fail(source, path + "host_id", show(b["host_id"]), "an 11-bit CAN id 0..2047");
  bus.host_id = static_cast<std::uint32_t>(host);
  return bus;
}

// A key that belongs to another protocol is refused by name, so a config
// written for one drive family does not silently run another.
void refuse_keys(const YAML::Node& j, std::initializer_list<const char*> keys, const std::string& path,
                 const std::string& source, const std::string& expected) {
  for (const char* key : keys) {
    if (j[key].IsDefined()) fail(source, path + key, show(j[key]), expected);
  }
}

// The keys only one protocol has: a Damiao motor type (which gives the base
// ranges) and its master id; a CiA 402 drive's encoder and torque scale.
// Returns the ranges the joint's `ranges:` start from.
MitRanges parse_protocol_keys(const YAML::Node& j, const std::string& path, const std::string& source, JointConfig& jc) {
  MitRanges base_ranges;
  if (jc.protocol == "damiao") {
    jc.motor = get<std::string>(j, "motor", path, source, std::string("a Damiao motor type (") +
                                                             std::string(damiao::motor_type_list()) + ")");
    const auto type = damiao::find_motor_type(jc.motor);
    if (!type) fail(source, path + "motor", jc.motor, "one of " + std::string(damiao::motor_type_list()));
    base_ranges = damiao::ranges_of(*type);
    const auto reply = get<long long>(j, "reply_id", path, source, "the motor's master id (11-bit CAN id)");
    if (reply < 0 || reply >= 0x7FF) fail(source, path + "reply_id", show(j["reply_id"]), "an 11-bit CAN id 0..2046 (0x7FF is the register id)");
    jc.reply_id = static_cast<std::uint32_t>(reply);
    refuse_keys(j, {"reply_len", "counts_per_rad", "rated_torque_Nm", "max_torque_permille"}, path, source,
                "no such key for protocol damiao (8-byte replies)");
  } else {
    refuse_keys(j, {"motor", "reply_id"}, path, source, "no such key for protocol " + jc.protocol + " (damiao only)");
  }
  if (jc.protocol == "cia402") {
    jc.cia402.counts_per_rad = get<double>(j, "counts_per_rad", path, source, "encoder counts per drive radian (> 0)");
    if (!(jc.cia402.counts_per_rad > 0.0) || !std::isfinite(jc.cia402.counts_per_rad)) {
      fail(source, path + "counts_per_rad", show(j["counts_per_rad"]), "encoder counts per drive radian (> 0)");
    }
    jc.cia402.rated_torque_Nm = get<double>(j, "rated_torque_Nm", path, source, "the rated torque 0x6076 in N m (> 0)");
    if (!(jc.cia402.rated_torque_Nm > 0.0) || !std::isfinite(jc.cia402.rated_torque_Nm)) {
      fail(source, path + "rated_torque_Nm", show(j["rated_torque_Nm"]), "the rated torque 0x6076 in N m (> 0)");
    }
    const auto pm = get_or<long long>(j, "max_torque_permille", 1000, path, source, "a limit in per mille 1..32767");
    if (pm < 1 || pm > 32767) fail(source, path + "max_torque_permille", show(j["max_torque_permille"]), "a limit in per mille 1..32767");
    jc.cia402.max_torque_permille = static_cast<std::int16_t>(pm);
    refuse_keys(j, {"ranges", "reply_len", "kd_Nm_s_per_rad"}, path, source, "no such key for protocol cia402 (mit only)");
  } else if (jc.protocol == "mit") {
    refuse_keys(j, {"counts_per_rad", "rated_torque_Nm", "max_torque_permille"}, path, source,
                "no such key for protocol mit (cia402 only)");
  }
  return base_ranges;
}

// The motor side every protocol shares: reply length, damping, the joint ↔
// drive relation (direction, offset, gear) and the temperature check.
void parse_drive_side(const YAML::Node& j, const std::string& path, const std::string& source, JointConfig& jc) {
  const auto reply = get_or<long long>(j, "reply_len", jc.reply_len, path, source, "6, 7 or 8");
  if (!is_mit_reply_length(static_cast<std::size_t>(reply < 0 ? 0 : reply))) {
    fail(source, path + "reply_len", show(j["reply_len"]),
         "6 (older bgkatz, SPIne), 7 (current bgkatz: + bus voltage) or 8 (CubeMars: + temperature, error)");
  }
  jc.reply_len = static_cast<std::uint8_t>(reply);
  jc.kd_Nm_s_per_rad = get_double(j, "kd_Nm_s_per_rad", jc.kd_Nm_s_per_rad, path, source);
  if (jc.kd_Nm_s_per_rad < jc.ranges.kd_min_Nm_s_per_rad || jc.kd_Nm_s_per_rad > jc.ranges.kd_max_Nm_s_per_rad) {
    fail(source, path + "kd_Nm_s_per_rad", show(j["kd_Nm_s_per_rad"]), "a damping inside ranges.kd_*");
  }
  const auto dir = get_or<long long>(j, "direction", jc.direction, path, source, "+1 or -1");
  if (dir != 1 && dir != -1) fail(source, path + "direction", show(j["direction"]), "+1 or -1");
  jc.direction = static_cast<int>(dir);
  jc.zero_offset_rad = get_double(j, "zero_offset_rad", jc.zero_offset_rad, path, source);
  jc.gear_ratio = get_double(j, "gear_ratio", jc.gear_ratio, path, source);
  if (!(jc.gear_ratio > 0.0)) fail(source, path + "gear_ratio", show(j["gear_ratio"]), "a ratio > 0");
  jc.max_temperature_C = get_double(j, "max_temperature_C", jc.max_temperature_C, path, source);
  if (jc.max_temperature_C < 0.0 || jc.max_temperature_C > 200.0) {
    fail(source, path + "max_temperature_C", show(j["max_temperature_C"]),
         "a temperature in [0, 200] °C (0: not checked)");
  }
  if (jc.protocol == "damiao") jc.reply_len = 8;
  if (jc.max_temperature_C > 0.0 && jc.reply_len != 8) {
    fail(source, path + "max_temperature_C", show(j["max_temperature_C"]),
         "reply_len: 8 (only 8-byte MIT replies carry a temperature)");
  }
}

// joints[i]: which drive on which bus, its protocol's keys, then the drive side.
JointConfig parse_joint(const YAML::Node& j, std::size_t i, const std::string& source) {
  const std::string path = "joints[" + std::to_string(i) + "].";
  if (!j.IsMap()) fail(source, path.substr(0, path.size() - 1), show(j), "a map with name, bus, drive_id");
  check_keys(j, {"name", "bus", "drive_id", "protocol", "ranges", "reply_len", "kd_Nm_s_per_rad", "direction",
                 "zero_offset_rad", "gear_ratio", "counts_per_rad", "rated_torque_Nm", "max_torque_permille",
                 "max_temperature_C", "fault_on_drive_error", "motor", "reply_id"},
             path, source);
  JointConfig jc;
  jc.name = get_or<std::string>(j, "name", "joint" + std::to_string(i + 1), path, source, "a joint name");
  jc.bus = get<std::string>(j, "bus", path, source, "the name of a bus in buses");
  const auto id = get<long long>(j, "drive_id", path, source, "a drive id 1..127");
  if (id < 1 || id > 127) fail(source, path + "drive_id", show(j["drive_id"]), "a drive id 1..127");
  jc.drive_id = static_cast<std::uint8_t>(id);
  jc.protocol = get_or<std::string>(j, "protocol", jc.protocol, path, source, "a protocol name");
  if (jc.protocol != "mit" && jc.protocol != "cia402" && jc.protocol != "damiao") {
    fail(source, path + "protocol", jc.protocol, "one of: mit, cia402, damiao");
  }
  const MitRanges base_ranges = parse_protocol_keys(j, path, source, jc);
  jc.ranges = parse_ranges(j["ranges"], path + "ranges.", source, base_ranges);
  parse_drive_side(j, path, source, jc);
  jc.fault_on_drive_error = get_or<bool>(j, "fault_on_drive_error", jc.fault_on_drive_error, path, source, "true or false");
  return jc;
}

}  // namespace

JointMapConfig parse_joint_map(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = common::load_strict_yaml(text, source);
  } catch (const YAML::ParserException& e) {
    throw Error(ErrorKind::kConfig, source + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
  if (!root.IsMap()) fail(source, "<top level>", show(root), "a map with keys buses and joints");
  check_keys(root, {"tick_rate_hz", "stale_after_ticks", "buses", "joints"}, "", source);

  JointMapConfig c;
  c.source = source;
  c.tick_rate_hz = get_double(root, "tick_rate_hz", c.tick_rate_hz, "", source);
  if (!(c.tick_rate_hz > 0.0)) fail(source, "tick_rate_hz", show(root["tick_rate_hz"]), "a rate > 0 Hz");
  const auto stale = get_or<long long>(root, "stale_after_ticks", c.stale_after_ticks, "", source,
                                       "a whole number of ticks >= 1");
  if (stale < 1 || stale > 1'000'000) fail(source, "stale_after_ticks", show(root["stale_after_ticks"]),
                                           "a whole number of ticks in 1..1000000");
  c.stale_after_ticks = static_cast<std::uint32_t>(stale);

  const YAML::Node buses = root["buses"];
  if (!buses.IsSequence() || buses.size() == 0) fail(source, "buses", show(buses), "a non-empty list of buses");
  for (std::size_t i = 0; i < buses.size(); ++i) c.buses.push_back(parse_bus(buses[i], i, source));

  const YAML::Node joints = root["joints"];
  if (!joints.IsSequence() || joints.size() == 0) fail(source, "joints", show(joints), "a non-empty list of joints");
  for (std::size_t i = 0; i < joints.size(); ++i) c.joints.push_back(parse_joint(joints[i], i, source));
  validate(c);
  return c;
}

JointMapConfig load_joint_map(const std::string& path) {
  return parse_joint_map(common::read_bounded_file(path, common::kMaxConfigBytes, "joint map config file"), path);
}

namespace {

// A Damiao master id shares the bus with every ESC id, every other master id
// and the MIT host id: equal to any of them, replies and commands mix.
void validate_reply_id(const JointMapConfig& c, std::size_t j) {
  const JointConfig& jc = c.joints[j];
  const std::string key = "joints[" + std::to_string(j) + "].reply_id";
  const std::string value = std::to_string(jc.reply_id);
  if (jc.reply_id >= 0x7FF) fail(c.source, key, value, "an 11-bit CAN id 0..2046 (0x7FF is the register id)");
  const BusConfig& bus = c.buses[jc.bus_index];
  for (std::size_t k = 0; k < c.joints.size(); ++k) {
    const JointConfig& other = c.joints[k];
    if (other.bus != jc.bus) continue;
    if (other.drive_id == jc.reply_id) {
      fail(c.source, key, value, "an id that is no drive_id on bus " + jc.bus + " (joint " + std::to_string(k + 1) +
                                     " " + other.name + " has it)");
    }
    if (k != j && other.protocol == "damiao" && other.reply_id == jc.reply_id) {
      fail(c.source, key, value, "a reply id not used by another joint on bus " + jc.bus + " (joint " +
                                     std::to_string(k + 1) + " " + other.name + " has it)");
    }
    if (other.protocol == "mit" && bus.host_id == jc.reply_id) {
      fail(c.source, key, value, "an id other than the bus host_id " + std::to_string(bus.host_id) +
                                     " (the mit joints on bus " + jc.bus + " reply there)");
    }
  }
}

}  // namespace

void validate(JointMapConfig& c) {
  if (c.buses.empty()) fail(c.source, "buses", "<empty>", "at least one bus");
  if (c.joints.empty()) fail(c.source, "joints", "<empty>", "at least one joint");
  if (c.buses.size() > 255) fail(c.source, "buses", std::to_string(c.buses.size()), "at most 255 buses");
  std::set<std::string> names;
  for (std::size_t b = 0; b < c.buses.size(); ++b) {
    if (!names.insert(c.buses[b].name).second) {
      fail(c.source, "buses[" + std::to_string(b) + "].name", c.buses[b].name, "a name not used by another bus");
    }
  }
  std::set<std::pair<std::size_t, int>> ids;
  std::set<std::string> joint_names;
  for (std::size_t j = 0; j < c.joints.size(); ++j) {
    JointConfig& jc = c.joints[j];
    const std::string path = "joints[" + std::to_string(j) + "].";
    std::size_t b = 0;
    while (b < c.buses.size() && c.buses[b].name != jc.bus) ++b;
    if (b == c.buses.size()) {
      std::string list;
      for (const auto& bus : c.buses) list += (list.empty() ? "" : ", ") + bus.name;
      fail(c.source, path + "bus", jc.bus, "one of the buses (" + list + ")");
    }
    jc.bus_index = b;
    if (!joint_names.insert(jc.name).second) fail(c.source, path + "name", jc.name, "a name not used by another joint");
    if (!ids.insert({b, jc.drive_id}).second) {
      fail(c.source, path + "drive_id", std::to_string(jc.drive_id), "a drive id not used by another joint on bus " + jc.bus);
    }
    if (jc.protocol == "mit" && jc.drive_id == c.buses[b].host_id) {
      fail(c.source, path + "drive_id", std::to_string(jc.drive_id),
           "a drive id different from the bus host_id " + std::to_string(c.buses[b].host_id));
    }
    if (const auto why = check_ranges(jc.ranges); !why.empty()) fail(c.source, path + "ranges", "", std::string(why));
    if (jc.protocol == "damiao") validate_reply_id(c, j);
    if (jc.protocol == "cia402" && c.buses[b].host_id == 0) {
      for (const JointConfig& other : c.joints) {
        if (other.bus == jc.bus && other.protocol == "mit") {
          fail(c.source, "buses[" + std::to_string(b) + "].host_id", "0",
               "a host_id other than 0 (the CANopen NMT id) when mit and cia402 joints share bus " + jc.bus);
        }
      }
    }
    if (jc.direction != 1 && jc.direction != -1) fail(c.source, path + "direction", std::to_string(jc.direction), "+1 or -1");
    if (!(jc.gear_ratio > 0.0) || !std::isfinite(jc.gear_ratio)) {
      fail(c.source, path + "gear_ratio", std::to_string(jc.gear_ratio), "a finite ratio > 0");
    }
  }
}

std::unique_ptr<MotorProtocol> make_motor_protocol(const JointConfig& joint, const BusConfig& bus) {
  if (joint.protocol == "mit") {
    return std::make_unique<MitMotorProtocol>(joint.drive_id, bus.host_id, joint.ranges, joint.reply_len,
                                              joint.kd_Nm_s_per_rad);
  }
  if (joint.protocol == "cia402") return std::make_unique<Cia402MotorProtocol>(joint.drive_id, joint.cia402);
  if (joint.protocol == "damiao") {
    // FD frames when the bus has a data phase, with BRS when it is faster.
    const damiao::FrameFormat format{bus.data_bitrate_bps > 0, bus.data_bitrate_bps > bus.bitrate_bps};
    return std::make_unique<DamiaoMotorProtocol>(joint.drive_id, joint.reply_id, joint.ranges, format,
                                                 joint.kd_Nm_s_per_rad);
  }
  throw Error(ErrorKind::kConfig,
              "joint " + joint.name + ": protocol '" + joint.protocol + "': expected one of: mit, cia402, damiao");
}

}  // namespace stiffrt::drivers
