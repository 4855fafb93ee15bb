#pragma once
// The runtime's one YAML config, loaded and validated strictly at start-up.
// Every key, its type, unit, default and range: docs/configuration.md.
// Any problem throws ConfigError naming the file, the key path (e.g.
// `controller.stiffness`), the value and what was expected.
#include "stiffrt/error.hpp"
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "stiffrt/firmware_rt/safety/fault_action.hpp"
#include "stiffrt/firmware_rt/platform/rt_setup.hpp"
#include "stiffrt/firmware_rt/safety/stiffness_check.hpp"

namespace stiffrt::firmware_rt {

class ConfigError : public Error {
 public:
  explicit ConfigError(const std::string& message, ErrorContext context = {})
      : Error(ErrorKind::kConfig, message, std::move(context)) {}
};

struct NullspaceConfig {
  double gain = 1.0;                 // scale of the nullspace gradient step, eq. (10)
  double damping_Nms_rad = 0.5;      // joint damping inside the nullspace
  double joint_limit_zone_rad = 0.2;      // joint-limit avoidance zone (0 = off), core::ControllerConfig
  double joint_limit_frequency_Hz = 3.0;  // its spring's natural frequency on M_ii
  // w_i of eq. (9) (l <= m entries, default {1}): w_1 weighs σ along the
  // disturbance direction; w_2..w_l add fixed terms along task axes 1..l-1.
  std::vector<double> axis_weights;
};

struct TorqueLoopConfig {
  // eq. (12): tau_m = tau_d - K_tau (tau - tau_d) - K_tau_dot tau_dot. Diagonal
  // gains: one entry = the same on every joint, else one per joint (checked
  // against the model's joint count when the model is loaded).
  std::vector<double> k_tau{0.0};
  std::vector<double> k_tau_dot_s{0.0};
  double derivative_filter_hz = 100.0;  // first-order low-pass on tau_dot
};

struct ControllerConfig {
  StiffnessMatrix stiffness;  // Kc, m x m, SPD [N/m | N·m/rad]
  double damping_ratio = 0.7;
  double stiffness_ramp_s = 0.2;  // a commanded Kc is blended in over this time (0: at once)
  NullspaceConfig nullspace;
  TorqueLoopConfig torque_loop;
  // Fixed disturbance direction (m entries, any non-zero length); empty: the
  // controller estimates it from the deviation x - x0.
  std::vector<double> disturbance_direction;
  bool gravity_compensation = true;
  int task_dim() const { return static_cast<int>(stiffness.rows()); }
};

struct LimitsConfig {
  double torque_rate_Nm_s = 500.0;
  StiffnessBounds stiffness;  // bounds on Kc from config and from commands
  // The loop's stability bound on Kc (core/control/loop_stability.hpp): a Kc
  // is accepted at a pose when Kc times this margin would still be stable in
  // the sampled loop (one tick of feedback delay and the drives' torque lag).
  double stiffness_stability_margin = 1.5;
  double drive_torque_lag_s = 0.0005;  // the drives' first-order torque time constant
  // The drives' reflected rotor inertia at each joint, kg·m² (one entry: the
  // same on every joint). The stability check's plant is M(q) plus this; the
  // default, none, under-estimates the inertia and so errs on the safe side.
  std::vector<double> drive_armature_kgm2{0.0};
};

// The longest safety.shutdown_ramp_s a config may ask for. The systemd unit's
// TimeoutStopSec must cover it plus writing the summary (a shorter timeout
// SIGKILLs a long ramp half way, with no summary); stop_timeout_test.cpp
// checks the pair.
inline constexpr double kMaxShutdownRampS = 10.0;

struct SafetyConfig {
  int stale_feedback_ticks = 5;     // a joint may miss this many ticks of feedback, then fault
  int missed_deadline_burst = 10;   // this many consecutive missed deadlines fault
  FaultActionConfig fault;
  double fault_action_s = 0.5;        // fault torque this long, then the drives leave motor mode
  double connect_timeout_s = 2.0;     // connect must see every joint fresh within this, else fault
  // hold: tau_i = g_i(q) - rate * qd_i / (M(q)^-1)_ii. Scaling by the inertia
  // the joint sees keeps the damping below the discrete-time stability limit
  // (rate * period << 1) on light wrist joints and still firm on heavy ones.
  double hold_damping_per_s = 20.0;
  // The watchdog faults on a joint beyond its model limits by more than
  // this (rad or m): an arm whose limits are its mechanical stops (OpenArm)
  // rests on a stop a little beyond the limit when unpowered.
  double position_limit_margin_rad = 0.0;
  double shutdown_ramp_s = 0.2;       // stop: torque ramps to zero over this, then drives disabled
  // Feedback plausibility (JointBusMap, plausibility_window.hpp): a joint
  // faults when plausibility_fault_ticks of its last plausibility_window_ticks
  // ticks had a position jump the reported velocity does not allow or an
  // excess reply; 0 counts without faulting.
  int plausibility_window_ticks = 20;
  int plausibility_fault_ticks = 5;
  double position_jump_tolerance_rad = 0.005;  // beyond velocity × time and the quantisation
};

struct LoopConfig {
  double rate_hz = 1000.0;
  // hold -> active this long after hold is entered; negative: only on a
  // request_mode(active) command.
  double activate_after_s = 0.5;
  std::int64_t period_ns() const { return static_cast<std::int64_t>(1e9 / rate_hz + 0.5); }
};

struct LcmConfig {
  std::string url = "udpm://239.255.76.67:7667?ttl=0";
  std::string channel_prefix = "STIFFRT_";
  int joint_state_decimation = 1;      // publish every k-th tick
  int cartesian_state_decimation = 1;
  int timing_period_ticks = 500;       // one timing_stats message per this many ticks
  bool command_channel_enabled = false;
  // Who may command (docs/deployment.md, "Who may command the robot"):
  // signed commands with a key of this file (resolved path; empty: none),
  std::string command_key_file;
  // unsigned ones only from this host, if at all,
  bool command_unsigned_from_loopback = true;
  // and how far a signed command's counter (sender clock) may lead ours.
  double command_max_clock_ahead_s = 10.0;
  bool allow_without_telemetry = false;
};

struct RuntimeConfig {
  std::string source_file;         // the file this was loaded from
  std::string robot_model_path;    // absolute or relative to the process cwd (resolved)
  // robot.base_link / robot.tip_link: the chain of a URDF-based model (empty:
  // the model file's own choice).
  std::string robot_base_link;
  std::string robot_tip_link;
  // joint↔bus map: either a file (path) or an inline section (YAML text),
  // handed as-is to the drivers' parser.
  std::string joint_bus_map_path;
  std::string joint_bus_map_yaml;
  ControllerConfig controller;
  LimitsConfig limits;
  SafetyConfig safety;
  RtSetupOptions rt;
  LoopConfig loop;
  LcmConfig lcm;
  std::string simulation_yaml;     // the `simulation` section as YAML text; empty if absent
};

// Loads and validates; throws ConfigError. Relative paths in the file are
// resolved against the directory of `path`.
RuntimeConfig load_runtime_config(const std::string& path);
// Same from text; `source_name` stands for the file in messages and
// `base_dir` resolves relative paths.
RuntimeConfig parse_runtime_config(const std::string& yaml_text, const std::string& source_name,
                                   const std::string& base_dir);

}  // namespace stiffrt::firmware_rt
