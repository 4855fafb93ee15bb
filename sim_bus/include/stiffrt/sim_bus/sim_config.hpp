#pragma once
// Everything the simulator is configured with, as plain structs with defaults,
// and the strict YAML loader (unknown keys are errors). The schema is in
// docs/simulation.md (## Config).
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace stiffrt::sim_bus {

enum class ProfileShape : std::uint8_t { kConstant, kRamp, kSine };

// s(t) for t ≥ start_s (0 before):
//   constant: amplitude
//   ramp:     sign(amplitude) · min(rate_per_s · (t − start_s), |amplitude|)
//   sine:     amplitude · sin(2π frequency_hz (t − start_s))
struct Profile {
  ProfileShape shape = ProfileShape::kConstant;
  double amplitude = 0.0;     // m (displacement) or N (force)
  double rate_per_s = 0.0;    // ramp slope, m/s or N/s, > 0
  double frequency_hz = 0.0;  // sine
  double start_s = 0.0;       // simulated time the profile starts
  double value(double t_s) const noexcept;
};

enum class EnvironmentKind : std::uint8_t { kNone, kDisplacement, kForce };

// Displacement (the paper's experiment): the tool point is tied to a stiff
// spring whose anchor moves along `direction`: anchor(t) = anchor_W + s(t)·d,
// f = K (anchor(t) − x) − D ẋ. Force: f = s(t)·d. The force acts on the tool
// point (τ_ext = Jvᵀ f).
struct EnvironmentConfig {
  EnvironmentKind kind = EnvironmentKind::kNone;
  Eigen::Vector3d direction_W = Eigen::Vector3d::UnitX();  // normalised by the loader/setter
  Profile profile;
  double stiffness_N_per_m = 1.0e4;
  double damping_N_s_per_m = 0.0;
  bool anchor_from_pose = true;  // anchor_W = tool position when the environment is set
  Eigen::Vector3d anchor_W = Eigen::Vector3d::Zero();
};

struct ActuatorConfig {
  double time_constant_s = 0.0;  // first-order torque lag; 0 = none
  // Reflected rotor inertia of each drive (N² · J_rotor, kg·m² joint side;
  // kg for a prismatic joint), added to the diagonal of M: the armature the
  // link model does not contain. Empty = none; else one value ≥ 0 per joint.
  std::vector<double> armature_kgm2;
};

struct SensorConfig {
  double torque_noise_Nm = 0.0;       // std. dev. of the torque sensor, joint side
  double velocity_noise_rad_s = 0.0;  // std. dev. of the reported velocity
  std::uint32_t encoder_counts_per_rev = 0;  // joint-side resolution; 0 = exact
};

struct EndStopConfig {
  double stiffness_Nm_per_rad = 1.0e4;  // spring beyond position_min/max
  double damping_Nm_s_per_rad = 20.0;   // only while inside the stop
};

struct FrictionConfig {
  bool enabled = true;                    // viscous + Coulomb from the model's joints
  double coulomb_smoothing_rad_s = 1e-3;  // τc = Fc · tanh(q̇ / this)
};

// How one simulated Damiao motor is really set up, when it differs from the
// joint map: the commissioning mistakes the start-up check and the probe
// must find. Unset fields follow the joint map.
struct DamiaoSetup {
  int joint = 0;                   // 0-based in code, 1-based in config
  std::string motor;               // the motor type it really is ("" = the joint map's)
  int esc_id = -1;                 // its ESC id (-1 = the joint map's drive_id)
  int mst_id = -1;                 // its master id (-1 = the joint map's reply_id)
  std::uint32_t ctrl_mode = 1;     // CTRL_MODE register (1 = MIT)
  bool silent = false;             // answers nothing (another baud rate, no power)
  bool classical_replies = false;  // answers CAN FD frames with classical ones
};

struct DriveConfig {
  std::uint32_t watchdog_ticks = 20;  // zero the command after this many ticks with no command; 0 = off
  std::vector<DamiaoSetup> damiao;    // drive.damiao: per-joint Damiao set-up (protocol damiao only)
};

// A fault that is on from start_tick for duration_ticks (0 = for ever).
struct FaultWindow {
  bool enabled = false;
  std::uint64_t start_tick = 0;
  std::uint64_t duration_ticks = 0;
  bool active(std::uint64_t tick) const noexcept {
    return enabled && tick >= start_tick && (duration_ticks == 0 || tick - start_tick < duration_ticks);
  }
};

struct JointFault {
  FaultWindow window;
  int joint = 0;       // 0-based in code, 1-based in config
  double value = 0.0;  // encoder jump (rad) or torque spike (N·m); unused otherwise
};

struct FaultConfig {
  double drop_rate = 0.0;        // per frame (commands in and replies out)
  std::uint32_t drop_burst = 1;  // frames lost per drop event
  double late_rate = 0.0;        // per reply
  std::uint32_t late_ticks = 1;  // how many ticks a late reply is held back
  double corrupt_rate = 0.0;     // per reply: one payload byte XOR-ed
  double duplicate_rate = 0.0;   // per reply: sent twice (a second answer to one command)
  JointFault silent;             // the joint neither hears nor answers
  JointFault stuck;              // reported position/velocity/torque frozen
  JointFault encoder_jump;       // reported position offset by value (rad)
  JointFault torque_spike;       // reported torque offset by value (N·m)
  FaultWindow bus_down;          // every bus: nothing in, nothing out
};

struct SimConfig {
  std::string source = "<config>";  // file name for messages
  std::string model_path;           // resolved against the config's folder
  std::string joint_map_path;
  double rate_hz = 1000.0;
  int substeps = 10;
  std::uint64_t seed = 1;
  std::vector<double> initial_q;   // rad; empty = zeros
  std::vector<double> initial_qd;  // rad/s; empty = zeros
  // The arm rests at initial_q on a support (a stand, an operator's hand)
  // until the first drive enters motor mode, as a real arm is started: an
  // unpowered arm otherwise falls onto its end stops while the runtime
  // starts and verifies its drives, and a joint on its stop reads past its
  // limit. The simulated clock (the environment's profile) starts when the
  // support goes. false: the arm is free from the first tick.
  bool supported_until_enabled = false;
  ActuatorConfig actuator;
  SensorConfig sensors;
  EndStopConfig end_stops;
  FrictionConfig friction;
  DriveConfig drive;
  EnvironmentConfig environment;
  FaultConfig faults;
};

// Throws std::runtime_error("FILE: KEY: value 'V': expected E").
SimConfig load_sim_config(const std::string& path);
SimConfig parse_sim_config(const std::string& yaml_text, const std::string& source_name,
                           const std::string& base_dir = ".");

}  // namespace stiffrt::sim_bus
