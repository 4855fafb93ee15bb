#pragma once
// stiffrt::firmware_rt::Runtime — the 1 kHz loop of `stiffrt`.
//
// Construction (start-up: loads the model and the joint map, builds the
// link to the robot through RuntimeOptions::make_link, sizes every buffer,
// may throw) then one tick() per period on the RT thread. A tick is a
// pipeline of five stages fed by one per-tick record (docs/runtime.md):
//
//   wait for the absolute deadline, then
//   read:    drain every bus (non-blocking), decode, freshness
//   safety:  operator commands, the stop, watchdogs, the state machine →
//            the tick's action (enable, hold, active, fault torque, disable)
//   control: the action's torque (hold: g(q) − rate q̇ / (M⁻¹)_ii; active:
//            core::Controller::step, eq. (3)–(12); fault: the safe action)
//   act:     clamp to the torque limits (a clamp is reported per joint with
//            the SFR margin that predicted it, not a fault) → torque-rate
//            limit → encode → send
//   observe: timing, telemetry rings, run statistics (the summary)
//
// tick() never allocates, locks, throws or prints (tests/firmware_rt count
// the heap). The clock is injected by RuntimeOptions::lockstep: CLOCK_MONOTONIC
// with clock_nanosleep(TIMER_ABSTIME), or virtual time in which the simulated
// robot is advanced by the loop (bit-for-bit reproducible, as fast as the CPU
// allows).
//
// Safety (docs/architecture.md): boot → connect → hold → active → fault → shutdown, a
// reason on every transition (EVENT channel, and the summary). The
// equilibrium x0 is captured at the current pose on entering hold and again
// on entering active, so activation never jumps; the nullspace law (eq. 10)
// is a gradient of V with joint damping and has no posture reference to
// capture. A fault latches until a reset command (→ connect → hold, with a
// fresh equilibrium; activation again needs its request or the configured
// activate_after_s).
//
// Threads: tick() on one thread; request_stop() from any thread (signal
// handlers included); the rings are read by the telemetry, command and
// status threads; summary() after the loop has stopped.
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <span>

#include "stiffrt/core/control/controller.hpp"
#include "stiffrt/core/model/robot_model.hpp"
#include "stiffrt/drivers/joint_map/joint_bus_map.hpp"
#include "stiffrt/firmware_rt/tick/clock.hpp"
#include "stiffrt/firmware_rt/safety/command_validation.hpp"
#include "stiffrt/firmware_rt/tick/robot_link.hpp"
#include "stiffrt/firmware_rt/reporting/run_summary.hpp"
#include "stiffrt/firmware_rt/configuration/runtime_config.hpp"
#include "stiffrt/firmware_rt/telemetry/status_snapshot.hpp"
#include "stiffrt/firmware_rt/telemetry/telemetry_samples.hpp"
#include "stiffrt/firmware_rt/tick/tick_timing.hpp"

namespace stiffrt::firmware_rt {

class CanRecorder;

struct RuntimeOptions {
  // Virtual time (VirtualClock): wait_next returns at once; the simulated
  // robot, if any, is advanced by the loop. false: CLOCK_MONOTONIC.
  bool lockstep = false;
  // Stop (ramp down, disable drives, shutdown) after this many ticks; 0 = run
  // until request_stop().
  std::uint64_t max_ticks = 0;
  // Optional --record-can sink (not owned; outlives the runtime's ticks).
  CanRecorder* recorder = nullptr;
  // Status snapshots per second pushed into status_ring().
  double status_rate_hz = 10.0;
  // Builds the link to the robot at start-up. Empty: open_hardware_link
  // (the joint map's buses by URI). The in-process simulated robot:
  // sim_link::robot_link_factory() (target stiffrt::sim_link).
  RobotLinkFactory make_link;
};

class Runtime {
 public:
  // Start-up. Throws ConfigError (the config or the model does not fit),
  // core::ModelError, std::runtime_error from the joint map (file, key,
  // value) or drivers::BusOpenError. The state machine is in connect when
  // this returns ("drives enabled").
  Runtime(const RuntimeConfig& config, const RuntimeOptions& options);
  ~Runtime();
  Runtime(const Runtime&) = delete;
  Runtime& operator=(const Runtime&) = delete;

  // One period (RT thread). Returns false once the run has reached shutdown
  // (stop requested or max_ticks, torque ramped down, drives disabled).
  bool tick() noexcept;
  // tick() until it returns false.
  void run() noexcept;
  // Ask the loop to stop: ramp the torque down over safety.shutdown_ramp_s,
  // send the drives' exit frames, enter shutdown. Async-signal-safe.
  void request_stop() noexcept;
  bool stop_requested() const noexcept;

  // The rings the non-RT threads serve.
  TelemetryRings& telemetry_rings() noexcept;
  CommandRing& command_ring() noexcept;
  StatusRing& status_ring() noexcept;
  CommandLimits command_limits() const;

  // After the loop stopped (or between ticks, from the ticking thread).
  RunSummary summary() const;

  // Inspection between ticks (tests, replay; same thread as tick()).
  Mode mode() const noexcept;
  std::uint64_t ticks() const noexcept;            // ticks run so far
  double period_s() const noexcept;
  Clock& clock() noexcept;
  const RuntimeConfig& config() const noexcept;
  const core::RobotModel& model() const noexcept;
  const core::Controller& controller() const noexcept;
  const drivers::JointBusMap& joint_map() const noexcept;
  RobotLink& link() noexcept;                       // the buses (sim_link::simulator_of for the simulated robot)
  const TickTiming& timing() const noexcept;
  // The torques sent this tick (joint side, N·m, after clamp and rate limit).
  std::span<const double> last_command_Nm() const noexcept;
  // Latest measured joint state (what the loop decoded this tick).
  std::span<const double> measured_q_rad() const noexcept;

  struct Pipeline;

 private:
  std::unique_ptr<Pipeline> pipeline_;
};

// The joint map the config names (file or inline section), parsed by the
// drivers' loader (throws std::runtime_error naming file, key and value).
drivers::JointMapConfig load_joint_map_config(const RuntimeConfig& config);

}  // namespace stiffrt::firmware_rt
