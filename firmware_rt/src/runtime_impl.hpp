#pragma once
// Private state of Runtime (runtime.cpp: start-up; runtime_tick.cpp: the
// per-tick path). Every member is sized in the constructor; nothing here
// grows afterwards.
#include <array>
#include <atomic>
#include <memory>
#include <optional>

#include <Eigen/Cholesky>

#include "stiffrt/core/controller.hpp"
#include "stiffrt/core/workspace.hpp"
#include "stiffrt/drivers/joint_bus_map.hpp"
#include "stiffrt/firmware_rt/can_recorder.hpp"
#include "stiffrt/firmware_rt/clock.hpp"
#include "stiffrt/firmware_rt/robot_link.hpp"
#include "stiffrt/firmware_rt/runtime.hpp"
#include "stiffrt/firmware_rt/safety_state_machine.hpp"
#include "stiffrt/firmware_rt/timing_histogram.hpp"
#include "stiffrt/firmware_rt/torque_limiter.hpp"
#include "stiffrt/firmware_rt/watchdog.hpp"

namespace stiffrt::firmware_rt {

inline constexpr std::size_t kRxFramesPerDrain = 256;
inline constexpr std::size_t kTxFramesMax = 64;
inline constexpr std::size_t kFaultListCapacity = 64;
inline constexpr int kDisableRepeats = 3;  // exit-motor-mode frames are sent this many ticks
inline constexpr double kMarginDisplacement_m = 1e-3;  // see RunSummary::sfr_margin_initial_m

// How a stop request is carried out, tick by tick.
enum class StopPhase : std::uint8_t { kNone, kRamp, kDisable, kDone };

struct FaultRecord {
  std::int64_t tick = 0;
  ReasonText reason;
};

struct Runtime::Impl {
  Impl(const RuntimeConfig& config, const RuntimeOptions& options);

  // --- start-up state (constant after construction)
  RuntimeConfig config;
  RuntimeOptions options;
  core::RobotModel model;
  drivers::JointBusMap map;
  std::unique_ptr<RobotLink> link;
  core::Controller controller;
  int n = 0;  // joints
  int m = 0;  // task dimension
  std::int64_t period_ns = 0;
  double period_s = 0.0;
  std::array<double, kMaxJoints> tau_limit_Nm{};
  std::int64_t connect_timeout_ticks = 0;
  std::int64_t activate_after_ticks = -1;  // < 0: only on command
  std::int64_t fault_action_ticks = 0;
  std::int64_t ramp_ticks = 0;
  std::int64_t status_every_ticks = 100;
  core::TaskVector configured_direction;  // empty: estimator

  // --- clocks and timing
  MonotonicClock real_clock;
  VirtualClock virtual_clock;
  Clock* clock = nullptr;
  std::optional<PeriodicSchedule> schedule;
  std::int64_t start_ns = 0;
  TickTiming timing;
  TimingHistogram compute_hist;  // CLOCK_MONOTONIC compute time, also in lockstep

  // --- safety and telemetry
  std::unique_ptr<TelemetryRings> rings;
  std::unique_ptr<CommandRing> commands;
  std::unique_ptr<StatusRing> status;
  TelemetryProducer producer;
  SafetyStateMachine safety;
  Watchdog watchdog;
  TorqueLimiter limiter;
  core::Workspace hold_ws;  // g(q), M(q) in hold
  Eigen::LDLT<core::JointMatrix> hold_ldlt;
  core::JointMatrix hold_minv;

  // --- per-tick buffers
  std::array<drivers::CanFrame, kRxFramesPerDrain> rx{};
  std::array<drivers::CanFrame, kTxFramesMax> tx{};
  std::array<bool, kMaxJoints> fresh{};
  std::array<double, kMaxJoints> q{}, qd{}, tau_meas{}, tau_cmd{}, tau_prev{};
  std::array<double, kMaxJoints> tau_gravity{};  // g(q) of this tick (hold and active)
  std::array<double, kMaxJoints> tau_ramp_from{};  // stop ramp: this tick's control torque before blending
  core::ControllerInputs inputs;
  core::TaskMatrix stiffness_override;
  bool have_stiffness_override = false;
  core::TaskVector direction_override;
  bool have_direction_override = false;

  // --- run state
  std::uint64_t tick = 0;
  std::int64_t mode_entered_tick = 0;
  std::atomic<bool> stop_requested{false};
  StopPhase stop_phase = StopPhase::kNone;
  Mode mode_at_stop = Mode::kBoot;  // the operating mode when the stop began
  bool have_mode_at_stop = false;
  std::int64_t stop_phase_tick = 0;
  double stop_scale = 1.0;
  int disable_sent = 0;
  bool finished = false;
  bool auto_activate_pending = false;  // set on entering hold from connect
  double margin_before_tick_m = 0.0;   // the SFR margin predicted by the previous active tick
  int margin_before_tick_joint = 0;

  // --- what the summary reports
  std::array<FaultRecord, kFaultListCapacity> faults{};
  std::size_t fault_count = 0;
  std::uint64_t faults_not_listed = 0;
  ReasonText last_reason;
  bool was_active = false;
  std::uint64_t active_ticks = 0;
  bool have_sigma_initial = false;
  bool have_margin_initial = false;
  double sigma_initial = 0.0, sigma_final = 0.0, margin_initial = 0.0, margin_final = 0.0;
  double ee_error_max = 0.0;
  std::array<double, kMaxJoints> q_initial{}, q_final{};
  std::array<std::uint64_t, kMaxJoints> sat_ticks{};
  std::array<std::int64_t, kMaxJoints> sat_first_tick{};
  std::array<double, kMaxJoints> sat_predicted_margin{};
  std::array<int, kMaxJoints> sat_predicted_joint{};
  std::uint32_t saturated_mask = 0;
  std::uint64_t saturated_ticks = 0;
  double last_margin_m = 0.0;  // predicted margin of the previous active tick
  int last_margin_joint = 0;
  double last_sigma_m = 0.0;

  // --- per-tick steps (runtime_tick.cpp)
  bool tick_once() noexcept;
  void drain_buses(std::int64_t now_ns) noexcept;
  void read_feedback() noexcept;
  void take_commands() noexcept;
  void handle_stop_request() noexcept;
  void transition(Trigger trigger, std::string_view reason) noexcept;
  void on_enter(Mode from, Mode to, std::string_view reason) noexcept;
  std::size_t fault_frames() noexcept;
  std::size_t connect_frames() noexcept;
  std::size_t torque_frames() noexcept;  // stop ramp, clamp, rate limit, encode
  void hold_torque() noexcept;
  bool active_torque() noexcept;
  void note_saturation(std::uint32_t mask) noexcept;
  void send(std::size_t count, std::int64_t now_ns) noexcept;
  void publish(std::int64_t now_ns) noexcept;
};

}  // namespace stiffrt::firmware_rt
