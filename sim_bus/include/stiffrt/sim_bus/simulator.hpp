#pragma once
// The simulated robot on the bus: a Plant, one emulated drive per joint of
// the joint map, sensors, and seeded faults. Advanced by the caller, one
// on_tick() per control period (lockstep), or by stiffrt-sim in real time.
//
// Order inside on_tick() at tick k (simulated time t_k = k·period):
//  1. sensors sample the plant state at t_k (encoder quantisation, noise,
//     faults) — this is what every reply of this tick reports;
//  2. replies held back by the late-frame fault and now due are sent;
//  3. every bus is drained; each frame addressed to a drive is handled
//     (special frame or command, decoded through the MIT codec; Damiao
//     register frames on 0x7FF go to the drive their bytes 0-1 name) and answered
//     at once with the step-1 measurement (drop/late/corrupt faults apply);
//  4. each drive's watchdog counts a tick without a command;
//  5. the plant is integrated from t_k to t_k+1 (substeps; the drive law runs
//     at every substep with that substep's state);
//  6. the tick counter moves to k+1.
// So a command that reaches the simulator in tick k acts from t_k on, and the
// reply to it carries q(t_k): the controller sees the effect of its command of
// tick k in the replies of tick k+1 (one tick of latency, as with real drives
// that answer a command with the state they had when it arrived).
//
// Lockstep with the runtime on a loopback bus, per period:
//   runtime: receive replies → compute → send commands;  sim.on_tick();
//   network.advance_tick();
//
// Everything per tick is noexcept and allocation-free; the same seed and the
// same inputs give bit-for-bit the same run.
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "stiffrt/core/model/robot_model.hpp"
#include "stiffrt/drivers/buses/can_bus.hpp"
#include "stiffrt/drivers/joint_map/joint_map_config.hpp"
#include "stiffrt/sim_bus/mit_drive.hpp"
#include "stiffrt/sim_bus/plant.hpp"
#include "stiffrt/sim_bus/rng.hpp"
#include "stiffrt/sim_bus/sim_config.hpp"

namespace stiffrt::sim_bus {

// The true state, for tests and tools (never seen by the runtime on the bus).
struct GroundTruth {
  std::uint64_t tick = 0;
  double time_s = 0.0;
  JointVector q, qd;            // rad, rad/s
  JointVector tau_commanded;    // N·m, joint side, what the drives asked of the motors
  JointVector tau_applied;      // N·m, after the torque limit and the actuator lag
  JointVector tau_external;     // N·m, Jvᵀ f_ext
  Eigen::Vector3d f_ext_W = Eigen::Vector3d::Zero();  // N, on the tool point, world frame
  Eigen::Isometry3d X_W_tool = Eigen::Isometry3d::Identity();
};

struct SimCounters {
  std::uint64_t ticks = 0;
  std::uint64_t frames_in = 0;        // frames read from the buses
  std::uint64_t frames_out = 0;       // replies handed to the buses
  std::uint64_t unaddressed = 0;      // frames for no simulated drive (other nodes, replies)
  std::uint64_t dropped_in = 0;       // commands lost to the drop fault
  std::uint64_t dropped_out = 0;      // replies lost to the drop fault
  std::uint64_t late = 0;             // replies held back
  std::uint64_t late_queue_full = 0;  // late replies lost: queue full
  std::uint64_t corrupted = 0;        // replies with a corrupted byte
  std::uint64_t duplicated = 0;       // replies sent twice (faults.duplicate)
  std::uint64_t silenced = 0;         // frames the silent joint did not hear
  std::uint64_t bus_down_lost = 0;    // frames lost while the bus was away
  std::uint64_t unattended_ticks = 0; // periods caught up without reading the bus (on_unattended_tick)
  std::uint64_t send_failures = 0;    // CanBus::send did not return kOk
};

class Simulator final : private TorqueSource {
 public:
  // Start-up. Throws std::runtime_error (config source named) when the model
  // and the joint map disagree (joint count), a protocol is neither "mit" nor "damiao", the
  // initial state has the wrong size, or a value is out of range.
  Simulator(core::RobotModel model, drivers::JointMapConfig joint_map, SimConfig config);
  ~Simulator() override;

  // One bus per joint-map bus, in the joint map's order (not owned; must
  // outlive the simulator or be detached). Throws on a count mismatch.
  void attach(std::span<drivers::CanBus* const> buses);
  void attach(drivers::CanBus& bus);

  // One control period (see the order above). noexcept, no heap.
  void on_tick() noexcept;
  // One period in which the drives were not listening (the simulator's
  // process was stalled and is catching up): the arm moves on under the
  // torques last commanded, nothing is read or answered. Frames that
  // arrived meanwhile are answered by the next on_tick() with the state of
  // then, as a drive that was late answers with its state when it answers,
  // not with the state of when it fell behind. noexcept, no heap.
  void on_unattended_tick() noexcept;

  // Back to the configured initial state (start-up: not for the tick path).
  void reset();

  // Run time (between ticks): disturbances and faults.
  void set_environment(const EnvironmentConfig& env) noexcept { plant_.set_environment(env); }
  const EnvironmentConfig& environment() const noexcept { return plant_.environment(); }
  void set_faults(const FaultConfig& faults) noexcept;
  const FaultConfig& faults() const noexcept { return config_.faults; }

  const GroundTruth& truth() const noexcept { return truth_; }
  const SimCounters& counters() const noexcept { return counters_; }
  const SimDrive& drive(std::size_t joint) const noexcept { return *drives_[joint]; }
  const JointMeasurement& measurement(std::size_t joint) const noexcept { return meas_[joint]; }
  const Plant& plant() const noexcept { return plant_; }
  const SimConfig& config() const noexcept { return config_; }
  const drivers::JointMapConfig& joint_map() const noexcept { return map_; }
  std::uint64_t tick() const noexcept { return tick_; }
  double period_s() const noexcept { return period_s_; }
  std::size_t joint_count() const noexcept { return drives_.size(); }

 private:
  void motor_torque(const JointVector& q, const JointVector& qd, JointVector& tau_Nm) noexcept override;
  void sample_sensors() noexcept;
  std::uint16_t drive_for(std::size_t bus, const drivers::CanFrame& frame) const noexcept;
  void send_reply(std::size_t bus, drivers::CanFrame& reply) noexcept;
  void send_due_late() noexcept;
  bool draw_drop() noexcept;
  void update_truth() noexcept;
  void advance_physics() noexcept;  // the plant's period (or the support's rest), the tick count

  struct Late {
    drivers::CanFrame frame;
    std::size_t bus = 0;
    std::uint64_t due_tick = 0;
  };

  drivers::JointMapConfig map_;
  SimConfig config_;
  Plant plant_;
  std::vector<std::unique_ptr<SimDrive>> drives_;  // MitDrive or DamiaoDrive, one per joint
  std::vector<std::size_t> joint_bus_;          // joint -> bus index
  std::vector<std::uint16_t> drive_lookup_;     // bus*128 + drive id -> joint (0xFFFF none)
  std::vector<drivers::CanBus*> buses_;
  std::vector<JointMeasurement> meas_;
  std::vector<JointMeasurement> stuck_value_;
  std::vector<bool> stuck_latched_;
  std::vector<Late> late_;                      // reserved at start-up
  std::array<drivers::CanFrame, 64> rx_{};
  Rng fault_rng_, noise_rng_;
  std::uint32_t drop_remaining_ = 0;
  bool supported_ = false;  // SimConfig::supported_until_enabled, until a drive is enabled
  double period_s_ = 1e-3;
  std::uint64_t tick_ = 0;
  GroundTruth truth_;
  SimCounters counters_;
};

// The robot model a config names (start-up). Uses core's model loader when
// it is in the build; `builtin:paper_4link` / `builtin:paper_2link` name the
// paper's planar arms made in code (see builtin_models.cpp).
core::RobotModel load_model_file(const std::string& path, const std::string& config_source);
bool model_loader_available() noexcept;

// Start-up: model + joint map + simulator from one config file's contents.
std::unique_ptr<Simulator> make_simulator(const SimConfig& config);

}  // namespace stiffrt::sim_bus
