#include "stiffrt/firmware_rt/configuration/runtime_config.hpp"

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "configuration/config_reader.hpp"
#include "stiffrt/core/control/loop_stability.hpp"
#include "stiffrt/common/bounded_file.hpp"
#include "stiffrt/common/strict_yaml.hpp"

namespace stiffrt::firmware_rt {

namespace {

using detail::ConfigReader;
using detail::Range;
namespace fs = std::filesystem;

std::string resolve(const std::string& base_dir, const std::string& p) {
  const fs::path path(p);
  return (path.is_absolute() || base_dir.empty()) ? path.lexically_normal().string()
                                                  : (fs::path(base_dir) / path).lexically_normal().string();
}

std::string existing_file(const ConfigReader& r, const std::string& base_dir, const std::string& key_path,
                          const std::string& value) {
  if (value.empty()) r.fail(key_path, "empty path", "a path to an existing file");
  const std::string full = resolve(base_dir, value);
  // The real problem, not "not found", for a directory, FIFO or device.
  if (const std::string problem = common::regular_file_problem(full); !problem.empty()) {
    r.fail(key_path, problem + ": '" + value + "' (resolved to " + full + ")",
           "a path to an existing file (relative paths are relative to the config file)");
  }
  return full;
}

StiffnessMatrix read_stiffness(const ConfigReader& r, const YAML::Node& node, const std::string& path,
                               const StiffnessBounds& bounds) {
  const std::string expected =
      "an m x m list of lists (m = 1..6) or a list of m diagonal entries, in N/m (rows 1-3) and N·m/rad (rows 4-6), "
      "symmetric positive definite";
  if (!node.IsDefined() || node.IsNull()) r.fail(path, "missing required key", expected);
  if (!node.IsSequence() || node.size() < 1 || node.size() > kMaxTaskDim) {
    r.fail(path, "wrong shape: got " + ConfigReader::show(node), expected);
  }
  const auto m = static_cast<Eigen::Index>(node.size());
  StiffnessMatrix k = StiffnessMatrix::Zero(m, m);
  const Range any{-1e12, 1e12};
  if (node[0].IsScalar()) {  // diagonal shorthand
    const auto diagonal = r.number_list(node, path, any, false);
    for (Eigen::Index i = 0; i < m; ++i) k(i, i) = diagonal[static_cast<std::size_t>(i)];
  } else {
    for (Eigen::Index i = 0; i < m; ++i) {
      const std::string row_path = path + "[" + std::to_string(i) + "]";
      const YAML::Node row = node[static_cast<std::size_t>(i)];
      if (!row.IsSequence() || static_cast<Eigen::Index>(row.size()) != m) {
        r.fail(row_path, "row has wrong length: got " + ConfigReader::show(row),
               "a row of " + std::to_string(m) + " numbers (the matrix is " + std::to_string(m) + " x " +
                   std::to_string(m) + ")");
      }
      const auto values = r.number_list(row, row_path, any, false);
      for (Eigen::Index j = 0; j < m; ++j) k(i, j) = values[static_cast<std::size_t>(j)];
    }
  }
  if (auto problem = stiffness_problem(k, bounds)) {
    r.fail(path, *problem, "a symmetric positive definite matrix within the limits.* stiffness bounds");
  }
  return k;
}

void read_controller(const ConfigReader& r, const YAML::Node& root, RuntimeConfig& c) {
  const std::string p = "controller";
  const YAML::Node node = root[p];
  if (!node.IsDefined()) r.fail(p, "missing required section", "a mapping with at least `stiffness`");
  r.require_map(node, p);
  r.only_keys(node, p, {"stiffness", "damping_ratio", "stiffness_ramp_s", "nullspace", "torque_loop", "disturbance_direction",
                        "gravity_compensation"});
  auto& ctl = c.controller;
  ctl.stiffness = read_stiffness(r, node["stiffness"], "controller.stiffness", c.limits.stiffness);
  ctl.damping_ratio = r.number(node, p, "damping_ratio", 0.7, {0.0, 2.0});
  ctl.stiffness_ramp_s = r.number(node, p, "stiffness_ramp_s", 0.2, {0.0, 10.0});

  const int m = ctl.task_dim();
  ctl.gravity_compensation = r.boolean(node, p, "gravity_compensation", true);
  if (const YAML::Node d = node["disturbance_direction"]; d.IsDefined()) {
    const std::string dp = "controller.disturbance_direction";
    const auto values = r.number_list(d, dp, {-1e6, 1e6}, false);
    double norm2 = 0.0;
    for (double v : values) norm2 += v * v;
    if (static_cast<int>(values.size()) != m || !(norm2 > 0.0)) {
      r.fail(dp, "got " + ConfigReader::show(d),
             "a non-zero list of " + std::to_string(m) + " numbers (the task dimension of controller.stiffness)");
    }
    ctl.disturbance_direction = values;
  }
  // Only the disturbance term by default: V = σ² along the push (eq. 9 with one term).
  ctl.nullspace.axis_weights.assign(1, 1.0);
  if (const YAML::Node ns = node["nullspace"]; ns.IsDefined()) {
    const std::string np = "controller.nullspace";
    r.require_map(ns, np);
    r.only_keys(ns, np, {"gain", "damping_Nms_rad", "axis_weights", "joint_limit_zone_rad", "joint_limit_frequency_Hz"});
    ctl.nullspace.gain = r.number(ns, np, "gain", 1.0, {0.0, 1e3});
    ctl.nullspace.joint_limit_zone_rad = r.number(ns, np, "joint_limit_zone_rad", 0.2, {0.0, 1.0});
    ctl.nullspace.joint_limit_frequency_Hz = r.number(ns, np, "joint_limit_frequency_Hz", 3.0, {0.1, 50.0});
    ctl.nullspace.damping_Nms_rad = r.number(ns, np, "damping_Nms_rad", 0.5, {0.0, 100.0});
    if (const YAML::Node w = ns["axis_weights"]; w.IsDefined()) {
      ctl.nullspace.axis_weights = r.number_list(w, np + ".axis_weights", {0.0, 1e6, false, true}, false);
      if (static_cast<int>(ctl.nullspace.axis_weights.size()) > m) {
        r.fail(np + ".axis_weights", "too many weights: got " + std::to_string(ctl.nullspace.axis_weights.size()),
               "at most one weight per SFE axis (" + std::to_string(m) + " = task dimension)");
      }
    }
  }

  if (const YAML::Node tl = node["torque_loop"]; tl.IsDefined()) {
    const std::string tp = "controller.torque_loop";
    r.require_map(tl, tp);
    r.only_keys(tl, tp, {"k_tau", "k_tau_dot_s", "derivative_filter_hz"});
    if (tl["k_tau"].IsDefined()) ctl.torque_loop.k_tau = r.number_list(tl["k_tau"], tp + ".k_tau", {0.0, 100.0}, true);
    if (tl["k_tau_dot_s"].IsDefined()) {
      ctl.torque_loop.k_tau_dot_s = r.number_list(tl["k_tau_dot_s"], tp + ".k_tau_dot_s", {0.0, 10.0}, true);
    }
    // The filter must sit below the loop's Nyquist frequency.
    ctl.torque_loop.derivative_filter_hz =
        r.number(tl, tp, "derivative_filter_hz", std::min(100.0, c.loop.rate_hz / 2.0),
                 {0.0, c.loop.rate_hz / 2.0, false, true});
  } else {
    ctl.torque_loop.derivative_filter_hz = std::min(100.0, c.loop.rate_hz / 2.0);
  }
}

void read_limits(const ConfigReader& r, const YAML::Node& root, RuntimeConfig& c) {
  const std::string p = "limits";
  const YAML::Node node = root[p];
  if (!node.IsDefined()) return;
  r.require_map(node, p);
  r.only_keys(node, p, {"torque_rate_Nm_s", "translational_stiffness_max_N_m", "rotational_stiffness_max_Nm_rad",
                        "translational_stiffness_min_N_m", "rotational_stiffness_min_Nm_rad",
                        "stiffness_stability_margin", "drive_torque_lag_s", "drive_armature_kgm2"});
  c.limits.torque_rate_Nm_s = r.number(node, p, "torque_rate_Nm_s", 500.0, {0.0, 1e6, false, true});
  c.limits.stiffness.translational_max_N_m =
      r.number(node, p, "translational_stiffness_max_N_m", 1e4, {0.0, 1e7, false, true});
  c.limits.stiffness.rotational_max_Nm_rad =
      r.number(node, p, "rotational_stiffness_max_Nm_rad", 1e3, {0.0, 1e6, false, true});
  c.limits.stiffness.translational_min_N_m = r.number(node, p, "translational_stiffness_min_N_m", 10.0,
                                                      {0.0, c.limits.stiffness.translational_max_N_m, false, true});
  c.limits.stiffness.rotational_min_Nm_rad = r.number(node, p, "rotational_stiffness_min_Nm_rad", 1.0,
                                                      {0.0, c.limits.stiffness.rotational_max_Nm_rad, false, true});
  c.limits.stiffness_stability_margin = r.number(node, p, "stiffness_stability_margin", 1.5, {1.0, 100.0});
  // At most kMaxDriveLagTicks ticks (read_loop ran first): the check's
  // one-tick step stays accurate up to there.
  c.limits.drive_torque_lag_s = r.number(node, p, "drive_torque_lag_s", 0.0005,
                                         {0.0, core::kMaxDriveLagTicks / c.loop.rate_hz});
  // The drives' reflected rotor inertia (N² J_rotor per joint; one number for
  // all): the stability check adds it to M(q). Its length is checked against
  // the model in drive_armature().
  if (node["drive_armature_kgm2"].IsDefined()) {
    c.limits.drive_armature_kgm2 = r.number_list(node["drive_armature_kgm2"], p + ".drive_armature_kgm2", {0.0, 100.0}, true);
  }
}

void read_safety(const ConfigReader& r, const YAML::Node& root, RuntimeConfig& c) {
  const std::string p = "safety";
  const YAML::Node node = root[p];
  if (!node.IsDefined()) return;
  r.require_map(node, p);
  r.only_keys(node, p, {"stale_feedback_ticks", "missed_deadline_burst", "fault_action", "fault_damping_Nms_rad",
                        "fault_torque_fraction", "fault_action_s", "connect_timeout_s", "hold_damping_per_s",
                        "shutdown_ramp_s", "plausibility_window_ticks", "plausibility_fault_ticks",
                        "position_jump_tolerance_rad", "position_limit_margin_rad"});
  c.safety.stale_feedback_ticks = static_cast<int>(r.integer(node, p, "stale_feedback_ticks", 5, 1, 1000));
  c.safety.missed_deadline_burst = static_cast<int>(r.integer(node, p, "missed_deadline_burst", 10, 1, 100000));
  c.safety.fault.action = r.choice(node, p, "fault_action", "damping_only", {"damping_only", "zero_torque"}) ==
                                  "zero_torque"
                              ? FaultAction::kZeroTorque
                              : FaultAction::kDampingOnly;
  c.safety.fault.damping_Nms_rad = r.number(node, p, "fault_damping_Nms_rad", 2.0, {0.0, 1000.0});
  c.safety.fault.torque_fraction = r.number(node, p, "fault_torque_fraction", 0.2, {0.0, 1.0, false, true});
  c.safety.fault_action_s = r.number(node, p, "fault_action_s", 0.5, {0.0, 60.0});
  c.safety.connect_timeout_s = r.number(node, p, "connect_timeout_s", 2.0, {0.0, 600.0, false, true});
  c.safety.hold_damping_per_s = r.number(node, p, "hold_damping_per_s", 20.0, {0.0, 200.0});
  c.safety.shutdown_ramp_s = r.number(node, p, "shutdown_ramp_s", 0.2, {0.0, kMaxShutdownRampS});
  c.safety.plausibility_window_ticks = static_cast<int>(r.integer(node, p, "plausibility_window_ticks", 20, 1, 64));
  c.safety.plausibility_fault_ticks = static_cast<int>(
      r.integer(node, p, "plausibility_fault_ticks", 5, 0, c.safety.plausibility_window_ticks));
  c.safety.position_jump_tolerance_rad = r.number(node, p, "position_jump_tolerance_rad", 0.005, {0.0, 1.0});
  c.safety.position_limit_margin_rad = r.number(node, p, "position_limit_margin_rad", 0.0, {0.0, 0.2});
}

void read_rt(const ConfigReader& r, const YAML::Node& root, RuntimeConfig& c) {
  const std::string p = "rt";
  const YAML::Node node = root[p];
  if (!node.IsDefined()) return;
  r.require_map(node, p);
  r.only_keys(node, p, {"policy", "priority", "cpu", "prefault_stack_bytes", "lock_memory"});
  c.rt.policy = r.choice(node, p, "policy", "best_effort", {"enforce", "best_effort"}) == "enforce"
                    ? RtPolicy::kEnforce
                    : RtPolicy::kBestEffort;
  c.rt.priority = static_cast<int>(r.integer(node, p, "priority", 80, 0, 99));  // 0: keep SCHED_OTHER
  c.rt.cpu = static_cast<int>(r.integer(node, p, "cpu", -1, -1, 1023));
  c.rt.prefault_stack_bytes =
      static_cast<std::size_t>(r.integer(node, p, "prefault_stack_bytes", 512 * 1024, 0, 64LL * 1024 * 1024));
  c.rt.lock_memory = r.boolean(node, p, "lock_memory", true);
}

void read_loop(const ConfigReader& r, const YAML::Node& root, RuntimeConfig& c) {
  const std::string p = "loop";
  const YAML::Node node = root[p];
  if (!node.IsDefined()) return;
  r.require_map(node, p);
  r.only_keys(node, p, {"rate_hz", "activate_after_s"});
  c.loop.rate_hz = r.number(node, p, "rate_hz", 1000.0, {1.0, 10000.0});
  c.loop.activate_after_s = r.number(node, p, "activate_after_s", 0.5, {-1.0, 3600.0});
}

void read_lcm(const ConfigReader& r, const YAML::Node& root, const std::string& base_dir, RuntimeConfig& c) {
  const std::string p = "lcm";
  const YAML::Node node = root[p];
  if (!node.IsDefined()) return;
  r.require_map(node, p);
  r.only_keys(node, p, {"url", "channel_prefix", "joint_state_decimation", "cartesian_state_decimation",
                        "timing_period_ticks", "command_channel_enabled", "command_key_file",
                        "command_unsigned_from_loopback", "command_max_clock_ahead_s", "allow_without_telemetry"});
  auto& l = c.lcm;
  l.url = r.string(node, p, "url", l.url);
  static const std::regex kUrl(R"(^(udpm|memq|file|tcpq|mpudpm)://.*$)");
  if (!std::regex_match(l.url, kUrl)) {
    r.fail("lcm.url", "unsupported LCM URL '" + l.url + "'",
           "a URL of provider udpm://, memq://, file://, tcpq:// or mpudpm:// (e.g. udpm://239.255.76.67:7667?ttl=0)");
  }
  l.channel_prefix = r.string(node, p, "channel_prefix", l.channel_prefix);
  static const std::regex kPrefix(R"(^[A-Za-z0-9_]{0,32}$)");
  if (!std::regex_match(l.channel_prefix, kPrefix)) {
    r.fail("lcm.channel_prefix", "invalid prefix '" + l.channel_prefix + "'",
           "at most 32 characters of A-Z, a-z, 0-9 and _");
  }
  l.joint_state_decimation = static_cast<int>(r.integer(node, p, "joint_state_decimation", 1, 1, 10000));
  l.cartesian_state_decimation = static_cast<int>(r.integer(node, p, "cartesian_state_decimation", 1, 1, 10000));
  l.timing_period_ticks = static_cast<int>(r.integer(node, p, "timing_period_ticks", 500, 1, 1000000));
  l.command_channel_enabled = r.boolean(node, p, "command_channel_enabled", false);
  if (node["command_key_file"].IsDefined()) {
    l.command_key_file = existing_file(r, base_dir, "lcm.command_key_file",
                                       r.string(node, p, "command_key_file", std::nullopt));
  }
  l.command_unsigned_from_loopback = r.boolean(node, p, "command_unsigned_from_loopback", true);
  l.command_max_clock_ahead_s = r.number(node, p, "command_max_clock_ahead_s", 10.0, {0.0, 3600.0});
  l.allow_without_telemetry = r.boolean(node, p, "allow_without_telemetry", false);
}

}  // namespace

RuntimeConfig parse_runtime_config(const std::string& yaml_text, const std::string& source_name,
                                   const std::string& base_dir) {
  const ConfigReader r(source_name);
  YAML::Node root;
  try {
    root = common::load_strict_yaml(yaml_text, source_name);
  } catch (const common::StrictYamlError& e) {
    throw ConfigError(e.what());
  }
  if (!root.IsDefined() || root.IsNull()) r.fail("", "file is empty", "a YAML mapping with at least robot, "
                                                                     "joint_bus_map and controller");
  r.require_map(root, "");
  r.only_keys(root, "", {"robot", "joint_bus_map", "controller", "limits", "safety", "rt", "loop", "lcm",
                         "simulation"});

  RuntimeConfig c;
  c.source_file = source_name;

  const YAML::Node robot = root["robot"];
  if (!robot.IsDefined()) r.fail("robot", "missing required section", "a mapping with `model: <path>`");
  r.require_map(robot, "robot");
  r.only_keys(robot, "robot", {"model", "base_link", "tip_link"});
  c.robot_model_path = existing_file(r, base_dir, "robot.model", r.string(robot, "robot", "model", std::nullopt));
  if (robot["base_link"].IsDefined()) c.robot_base_link = r.string(robot, "robot", "base_link", std::nullopt);
  if (robot["tip_link"].IsDefined()) c.robot_tip_link = r.string(robot, "robot", "tip_link", std::nullopt);

  const YAML::Node map = root["joint_bus_map"];
  if (!map.IsDefined() || map.IsNull()) {
    r.fail("joint_bus_map", "missing required key", "a path to a joint↔bus map file or an inline mapping");
  } else if (map.IsScalar()) {
    c.joint_bus_map_path = existing_file(r, base_dir, "joint_bus_map", map.Scalar());
  } else if (map.IsMap() || map.IsSequence()) {
    c.joint_bus_map_yaml = common::emit_yaml(map);  // the drivers' parser validates the content
  }

  // Order matters: loop (rate) and limits (Kc bounds) feed checks in controller.
  read_loop(r, root, c);
  read_limits(r, root, c);
  read_controller(r, root, c);
  read_safety(r, root, c);
  read_rt(r, root, c);
  read_lcm(r, root, base_dir, c);

  if (const YAML::Node sim = root["simulation"]; sim.IsDefined() && !sim.IsNull()) {
    r.require_map(sim, "simulation");
    c.simulation_yaml = common::emit_yaml(sim);  // quoting kept: sim_bus refuses "10" as strictly
  }
  return c;
}

RuntimeConfig load_runtime_config(const std::string& path) {
  std::string text;
  try {
    text = common::read_bounded_file(path, common::kMaxConfigBytes, "config file");
  } catch (const common::FileReadError& e) {
    throw ConfigError(e.what());
  }
  return parse_runtime_config(text, path, fs::path(path).parent_path().string());
}

}  // namespace stiffrt::firmware_rt
