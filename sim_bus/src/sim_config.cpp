#include "stiffrt/error.hpp"
#include "stiffrt/sim_bus/sim_config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

#include "stiffrt/common/bounded_file.hpp"
#include "stiffrt/common/printable.hpp"
#include "stiffrt/common/strict_yaml.hpp"

namespace stiffrt::sim_bus {
namespace {

// A strict reader over one YAML document: every key checked against the
// allowed list, every value against its type and range; errors name the file,
// the full key path, the value and what was expected.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& value, const std::string& expected) const {
    throw Error(ErrorKind::kConfig, source_ + ": " + key + ": value '" + common::printable(value, 80) + "': expected " + expected,
                ErrorContext{source_, key, {}});
  }

  static std::string show(const YAML::Node& n) {
    if (!n.IsDefined() || n.IsNull()) return "<missing>";
    if (n.IsScalar()) return n.Scalar();
    return n.IsSequence() ? "<list>" : "<map>";
  }

  void check_map(const YAML::Node& n, const std::string& path, const std::set<std::string>& allowed) const {
    if (!n.IsMap()) fail(path.empty() ? "<document>" : path, show(n), "a map");
    for (const auto& kv : n) {
      const std::string k = kv.first.as<std::string>();
      if (!allowed.count(k)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(path + (path.empty() ? "" : ".") + k, show(kv.second), "one of the known keys (" + list + ")");
      }
    }
  }

  double number(const YAML::Node& parent, const std::string& path, const std::string& key, double fallback,
                double min = -std::numeric_limits<double>::infinity(),
                double max = std::numeric_limits<double>::infinity(), const char* expected = nullptr) const {
    const YAML::Node n = parent[key];
    if (!n.IsDefined()) return fallback;
    const std::string full = join(path, key);
    std::string what = expected ? expected : range_text(min, max);
    if (!n.IsScalar()) fail(full, show(n), what);
    if (common::is_quoted(n)) fail(full, "\"" + n.Scalar() + "\" (quoted, a string)", what);
    const std::optional<double> x = common::yaml_number(n);
    if (!x || *x < min || *x > max) fail(full, show(n), what);
    return *x;
  }

  std::uint64_t integer(const YAML::Node& parent, const std::string& path, const std::string& key,
                        std::uint64_t fallback, std::uint64_t min, std::uint64_t max) const {
    const YAML::Node n = parent[key];
    if (!n.IsDefined()) return fallback;
    const std::string full = join(path, key);
    const std::string what = "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
    if (!n.IsScalar() || n.Scalar().empty() || n.Scalar()[0] == '-') fail(full, show(n), what);
    if (common::is_quoted(n)) fail(full, "\"" + n.Scalar() + "\" (quoted, a string)", what);
    std::uint64_t x = 0;
    if (const auto v = common::yaml_integer(n)) {
      x = static_cast<std::uint64_t>(*v);
    } else {
      // Beyond INT64_MAX (a seed may use all 64 bits): decimal digits only.
      try {
        if (n.Scalar().find_first_not_of("0123456789") != std::string::npos) throw YAML::Exception({}, "");
        x = n.as<std::uint64_t>();
      } catch (const YAML::Exception&) {
        fail(full, show(n), what);
      }
    }
    if (x < min || x > max) fail(full, show(n), what);
    return x;
  }

  bool boolean(const YAML::Node& parent, const std::string& path, const std::string& key, bool fallback) const {
    const YAML::Node n = parent[key];
    if (!n.IsDefined()) return fallback;
    try {
      if (n.IsScalar() && !common::is_quoted(n)) return n.as<bool>();
    } catch (const YAML::Exception&) {
    }
    fail(join(path, key), show(n), "true or false");
  }

  std::string text(const YAML::Node& parent, const std::string& path, const std::string& key,
                   const std::set<std::string>& choices) const {
    const YAML::Node n = parent[key];
    std::string list;
    for (const auto& a : choices) list += (list.empty() ? "" : ", ") + a;
    if (!n.IsDefined() || !n.IsScalar() || !choices.count(n.Scalar())) {
      fail(join(path, key), show(n), "one of " + list);
    }
    return n.Scalar();
  }

  std::string path_value(const YAML::Node& parent, const std::string& key) const {
    const YAML::Node n = parent[key];
    if (!n.IsDefined() || !n.IsScalar() || n.Scalar().empty()) fail(key, show(n), "a file path");
    return n.Scalar();
  }

  std::vector<double> list(const YAML::Node& parent, const std::string& path, const std::string& name,
                           std::size_t exact = 0) const {
    const YAML::Node n = parent[name];
    const std::string key = join(path, name);
    if (!n.IsDefined()) return {};
    const std::string what = exact ? "a list of " + std::to_string(exact) + " finite numbers" : "a list of finite numbers";
    if (!n.IsSequence() || (exact && n.size() != exact)) fail(key, show(n), what);
    std::vector<double> out;
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string item = key + "[" + std::to_string(i) + "]";
      const std::optional<double> x = common::yaml_number(n[i]);
      if (!x) fail(item, show(n[i]) + (common::is_quoted(n[i]) ? " (quoted, a string)" : ""), "a finite number");
      out.push_back(*x);
    }
    return out;
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

 private:
  static std::string range_text(double min, double max) {
    std::ostringstream s;
    s << "a finite number";
    if (std::isfinite(min) && std::isfinite(max)) {
      s << " in [" << min << ", " << max << "]";
    } else if (std::isfinite(min)) {
      s << " ≥ " << min;
    } else if (std::isfinite(max)) {
      s << " ≤ " << max;
    }
    return s.str();
  }

  std::string source_;
};

constexpr double kInf = std::numeric_limits<double>::infinity();

void read_window(const Reader& r, const YAML::Node& n, const std::string& path, FaultWindow& w) {
  w.enabled = r.boolean(n, path, "enabled", true);
  w.start_tick = r.integer(n, path, "start_tick", 0, 0, std::numeric_limits<std::uint64_t>::max());
  w.duration_ticks = r.integer(n, path, "duration_ticks", 0, 0, std::numeric_limits<std::uint64_t>::max());
}

void read_joint_fault(const Reader& r, const YAML::Node& faults, const std::string& key, bool has_value,
                      const char* value_key, JointFault& out) {
  const YAML::Node n = faults[key];
  if (!n.IsDefined()) return;
  const std::string path = "faults." + key;
  std::set<std::string> allowed = {"enabled", "start_tick", "duration_ticks", "joint"};
  if (has_value) allowed.insert(value_key);
  r.check_map(n, path, allowed);
  read_window(r, n, path, out.window);
  if (!n["joint"].IsDefined()) r.fail(path + ".joint", "<missing>", "a joint number (1-based)");
  out.joint = static_cast<int>(r.integer(n, path, "joint", 1, 1, 64)) - 1;
  if (has_value) out.value = r.number(n, path, value_key, 0.0);
}

void read_profile(const Reader& r, const YAML::Node& env, Profile& p) {
  const std::string path = "environment";
  const std::string shape = r.text(env, path, "profile", {"constant", "ramp", "sine"});
  p.shape = shape == "ramp" ? ProfileShape::kRamp : shape == "sine" ? ProfileShape::kSine : ProfileShape::kConstant;
  p.amplitude = r.number(env, path, "amplitude", 0.0);
  p.start_s = r.number(env, path, "start_s", 0.0, 0.0);
  if (p.shape == ProfileShape::kRamp) {
    if (!env["rate"].IsDefined()) r.fail("environment.rate", "<missing>", "a ramp rate > 0 (m/s or N/s)");
    p.rate_per_s = r.number(env, path, "rate", 0.0, 0.0, kInf, "a finite number > 0 (m/s or N/s)");
    if (!(p.rate_per_s > 0.0)) r.fail("environment.rate", Reader::show(env["rate"]), "a finite number > 0");
  }
  if (p.shape == ProfileShape::kSine) {
    if (!env["frequency_hz"].IsDefined()) r.fail("environment.frequency_hz", "<missing>", "a frequency > 0 (Hz)");
    p.frequency_hz = r.number(env, path, "frequency_hz", 0.0, 0.0);
  }
}

void read_environment(const Reader& r, const YAML::Node& env, EnvironmentConfig& e) {
  const std::string path = "environment";
  r.check_map(env, path, {"type", "direction", "profile", "amplitude", "rate", "frequency_hz", "start_s",
                          "stiffness_N_per_m", "damping_N_s_per_m", "anchor_m"});
  const std::string type = r.text(env, path, "type", {"none", "displacement", "force"});
  e.kind = type == "displacement" ? EnvironmentKind::kDisplacement
           : type == "force"      ? EnvironmentKind::kForce
                                  : EnvironmentKind::kNone;
  if (e.kind == EnvironmentKind::kNone) return;
  std::vector<double> d = r.list(env, path, "direction", 3);
  if (d.empty()) r.fail("environment.direction", "<missing>", "a list of 3 numbers (a direction, world frame)");
  e.direction_W = Eigen::Vector3d(d[0], d[1], d[2]);
  if (!(e.direction_W.norm() > 1e-12)) {
    r.fail("environment.direction", "[0, 0, 0]", "a non-zero direction");
  }
  e.direction_W.normalize();
  read_profile(r, env, e.profile);
  e.stiffness_N_per_m = r.number(env, path, "stiffness_N_per_m", e.stiffness_N_per_m, 0.0);
  e.damping_N_s_per_m = r.number(env, path, "damping_N_s_per_m", e.damping_N_s_per_m, 0.0);
  std::vector<double> a = r.list(env, path, "anchor_m", 3);
  if (!a.empty()) {
    e.anchor_from_pose = false;
    e.anchor_W = Eigen::Vector3d(a[0], a[1], a[2]);
  }
}

void read_faults(const Reader& r, const YAML::Node& n, FaultConfig& f) {
  r.check_map(n, "faults",
              {"drop", "late", "corrupt", "duplicate", "silent", "stuck", "encoder_jump", "torque_spike", "bus_down"});
  if (const YAML::Node d = n["drop"]; d.IsDefined()) {
    r.check_map(d, "faults.drop", {"rate", "burst"});
    f.drop_rate = r.number(d, "faults.drop", "rate", 0.0, 0.0, 1.0);
    f.drop_burst = static_cast<std::uint32_t>(r.integer(d, "faults.drop", "burst", 1, 1, 100000));
  }
  if (const YAML::Node d = n["late"]; d.IsDefined()) {
    r.check_map(d, "faults.late", {"rate", "ticks"});
    f.late_rate = r.number(d, "faults.late", "rate", 0.0, 0.0, 1.0);
    f.late_ticks = static_cast<std::uint32_t>(r.integer(d, "faults.late", "ticks", 1, 1, 1000));
  }
  if (const YAML::Node d = n["corrupt"]; d.IsDefined()) {
    r.check_map(d, "faults.corrupt", {"rate"});
    f.corrupt_rate = r.number(d, "faults.corrupt", "rate", 0.0, 0.0, 1.0);
  }
  if (const YAML::Node d = n["duplicate"]; d.IsDefined()) {
    r.check_map(d, "faults.duplicate", {"rate"});
    f.duplicate_rate = r.number(d, "faults.duplicate", "rate", 0.0, 0.0, 1.0);
  }
  read_joint_fault(r, n, "silent", false, "", f.silent);
  read_joint_fault(r, n, "stuck", false, "", f.stuck);
  read_joint_fault(r, n, "encoder_jump", true, "jump_rad", f.encoder_jump);
  read_joint_fault(r, n, "torque_spike", true, "spike_Nm", f.torque_spike);
  if (const YAML::Node d = n["bus_down"]; d.IsDefined()) {
    r.check_map(d, "faults.bus_down", {"enabled", "start_tick", "duration_ticks"});
    read_window(r, d, "faults.bus_down", f.bus_down);
  }
}

std::string resolve(const std::string& base_dir, const std::string& p) {
  if (p.starts_with("builtin:")) return p;
  const std::filesystem::path path(p);
  if (path.is_absolute()) return p;
  return (std::filesystem::path(base_dir) / path).lexically_normal().string();
}

}  // namespace

SimConfig parse_sim_config(const std::string& yaml_text, const std::string& source_name, const std::string& base_dir) {
  const Reader r(source_name);
  YAML::Node root;
  try {
    root = common::load_strict_yaml(yaml_text, source_name);
  } catch (const common::StrictYamlError& e) {
    throw std::runtime_error(e.what());
  }
  r.check_map(root, "", {"model", "joint_map", "rate_hz", "substeps", "seed", "initial_q", "initial_qd", "supported_until_enabled", "actuator",
                         "sensors", "end_stops", "friction", "drive", "environment", "faults"});
  SimConfig c;
  c.source = source_name;
  c.model_path = resolve(base_dir, r.path_value(root, "model"));
  c.joint_map_path = resolve(base_dir, r.path_value(root, "joint_map"));
  c.rate_hz = r.number(root, "", "rate_hz", c.rate_hz, 1.0, 100000.0);
  c.substeps = static_cast<int>(r.integer(root, "", "substeps", 10, 1, 1000));
  c.seed = r.integer(root, "", "seed", 1, 0, std::numeric_limits<std::uint64_t>::max());
  c.initial_q = r.list(root, "", "initial_q");
  c.initial_qd = r.list(root, "", "initial_qd");
  c.supported_until_enabled = r.boolean(root, "", "supported_until_enabled", false);
  if (const YAML::Node n = root["actuator"]; n.IsDefined()) {
    r.check_map(n, "actuator", {"time_constant_s", "armature_kgm2"});
    c.actuator.time_constant_s = r.number(n, "actuator", "time_constant_s", 0.0, 0.0, 10.0);
    c.actuator.armature_kgm2 = r.list(n, "actuator", "armature_kgm2");
    for (std::size_t i = 0; i < c.actuator.armature_kgm2.size(); ++i) {
      const double a = c.actuator.armature_kgm2[i];
      if (!(a >= 0.0)) r.fail("actuator.armature_kgm2[" + std::to_string(i) + "]", std::to_string(a), "a number ≥ 0 (kg·m²)");
    }
  }
  if (const YAML::Node n = root["sensors"]; n.IsDefined()) {
    r.check_map(n, "sensors", {"torque_noise_Nm", "velocity_noise_rad_s", "encoder_counts_per_rev"});
    c.sensors.torque_noise_Nm = r.number(n, "sensors", "torque_noise_Nm", 0.0, 0.0);
    c.sensors.velocity_noise_rad_s = r.number(n, "sensors", "velocity_noise_rad_s", 0.0, 0.0);
    c.sensors.encoder_counts_per_rev =
        static_cast<std::uint32_t>(r.integer(n, "sensors", "encoder_counts_per_rev", 0, 0, 1u << 30));
  }
  if (const YAML::Node n = root["end_stops"]; n.IsDefined()) {
    r.check_map(n, "end_stops", {"stiffness_Nm_per_rad", "damping_Nm_s_per_rad"});
    c.end_stops.stiffness_Nm_per_rad = r.number(n, "end_stops", "stiffness_Nm_per_rad", c.end_stops.stiffness_Nm_per_rad, 0.0);
    c.end_stops.damping_Nm_s_per_rad = r.number(n, "end_stops", "damping_Nm_s_per_rad", c.end_stops.damping_Nm_s_per_rad, 0.0);
  }
  if (const YAML::Node n = root["friction"]; n.IsDefined()) {
    r.check_map(n, "friction", {"enabled", "coulomb_smoothing_rad_s"});
    c.friction.enabled = r.boolean(n, "friction", "enabled", true);
    c.friction.coulomb_smoothing_rad_s = r.number(n, "friction", "coulomb_smoothing_rad_s",
                                                  c.friction.coulomb_smoothing_rad_s, 1e-9, 10.0);
  }
  if (const YAML::Node n = root["drive"]; n.IsDefined()) {
    r.check_map(n, "drive", {"watchdog_ticks", "damiao"});
    c.drive.watchdog_ticks = static_cast<std::uint32_t>(r.integer(n, "drive", "watchdog_ticks", 20, 0, 1000000));
    if (const YAML::Node d = n["damiao"]; d.IsDefined()) {
      if (!d.IsSequence()) r.fail("drive.damiao", Reader::show(d), "a list of {joint, motor, esc_id, mst_id, ...}");
      for (std::size_t i = 0; i < d.size(); ++i) {
        const std::string path = "drive.damiao[" + std::to_string(i) + "]";
        r.check_map(d[i], path, {"joint", "motor", "esc_id", "mst_id", "ctrl_mode", "silent", "classical_replies"});
        DamiaoSetup s;
        s.joint = static_cast<int>(r.integer(d[i], path, "joint", 0, 1, 64)) - 1;
        if (s.joint < 0) r.fail(path + ".joint", "<missing>", "a joint number 1..64");
        if (d[i]["motor"].IsDefined()) s.motor = d[i]["motor"].as<std::string>("");
        s.esc_id = static_cast<int>(r.integer(d[i], path, "esc_id", 0, 1, 127));
        if (!d[i]["esc_id"].IsDefined()) s.esc_id = -1;
        s.mst_id = static_cast<int>(r.integer(d[i], path, "mst_id", 0, 0, 0x7FE));
        if (!d[i]["mst_id"].IsDefined()) s.mst_id = -1;
        s.ctrl_mode = static_cast<std::uint32_t>(r.integer(d[i], path, "ctrl_mode", 1, 0, 4));
        s.silent = r.boolean(d[i], path, "silent", false);
        s.classical_replies = r.boolean(d[i], path, "classical_replies", false);
        c.drive.damiao.push_back(s);
      }
    }
  }
  if (const YAML::Node n = root["environment"]; n.IsDefined()) read_environment(r, n, c.environment);
  if (const YAML::Node n = root["faults"]; n.IsDefined()) read_faults(r, n, c.faults);
  return c;
}

SimConfig load_sim_config(const std::string& path) {
  const std::string text = common::read_bounded_file(path, common::kMaxConfigBytes, "simulator config file");
  const std::filesystem::path p(path);
  return parse_sim_config(text, path, p.has_parent_path() ? p.parent_path().string() : ".");
}

}  // namespace stiffrt::sim_bus
