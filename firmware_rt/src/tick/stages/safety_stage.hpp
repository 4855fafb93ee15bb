#pragma once
// Stage 2, safety: the state machine of docs/architecture.md with the stop folded in,
// the watchdogs, and the operator's mode commands. It is the only stage that
// changes the mode. run() decides the tick's action (TickRecord::action) and,
// in fault, writes the configured safe torque; mode entries do their entry
// work here (x0 captured on hold and active, watchdog and previous torque
// reset on connect, the fault listed). Control and act never call it: they
// write what they found into the record (control_findings, act_findings),
// and the pipeline runs review() after control and close() after act, so a
// fault found mid-tick still takes effect in the same tick.
//
// The stop (SIGTERM, --seconds, an operator shutdown) is a phase of this
// stage: from hold or active the torque ramps into the hold torque over
// safety.shutdown_ramp_s, then the drives are told kDisableRepeats times to
// leave motor mode, then shutdown; from any other mode it disables at once.
#include <array>
#include <atomic>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "stiffrt/firmware_rt/safety/stop_sequence.hpp"  // kDisableRepeats
#include "stiffrt/core/control/controller.hpp"
#include "stiffrt/drivers/joint_map/joint_bus_map.hpp"
#include "stiffrt/firmware_rt/safety/command_validation.hpp"
#include "stiffrt/firmware_rt/safety/fault_action.hpp"
#include "stiffrt/firmware_rt/configuration/runtime_config.hpp"
#include "stiffrt/firmware_rt/safety/safety_state_machine.hpp"
#include "stiffrt/firmware_rt/tick/tick_timing.hpp"
#include "stiffrt/firmware_rt/safety/watchdog.hpp"
#include "safety/plausibility_window.hpp"
#include "safety/stiffness_guard.hpp"
#include "tick/tick_record.hpp"

namespace stiffrt::firmware_rt {

inline constexpr std::size_t kFaultListCapacity = 64;

// Every transition into fault, for the summary (fixed capacity, no heap).
struct FaultLog {
  struct Entry {
    std::int64_t tick = 0;
    ReasonText reason;
  };
  std::array<Entry, kFaultListCapacity> entries{};
  std::size_t count = 0;
  std::uint64_t not_listed = 0;  // beyond the capacity

  void add(std::int64_t tick, std::string_view reason) noexcept;
};

// Durations of the safety config and the loop, in ticks.
struct SafetyTicks {
  std::int64_t connect_timeout = 1;
  std::int64_t activate_after = -1;  // < 0: only on command
  std::int64_t fault_action = 0;
  std::int64_t ramp = 0;
  std::uint64_t max_ticks = 0;       // RuntimeOptions::max_ticks (0: none)
};

class SafetyStage {
 public:
  // last_sent_Nm: the act stage's torque in effect on the drives (n entries),
  // from which the fault torque steps at the allowed rate.
  SafetyStage(const RuntimeConfig& config, const core::RobotModel& model, const SafetyTicks& ticks,
              const WatchdogLimits& watchdog, EventRing& events, CommandRing& commands,
              const drivers::JointBusMap& map, const TickTiming& timing, core::Controller& controller,
              std::span<const double> last_sent_Nm);

  // boot → connect ("drives enabled"), at start-up.
  void start(TickRecord& r) noexcept;
  // Commands, the stop, the watchdogs → r.action (and the fault torque in fault).
  void run(TickRecord& r) noexcept;
  // After control: a controller fault it found (r.control_findings) latches
  // the fault now, and the tick sends the fault action instead.
  void review(TickRecord& r) noexcept;
  // After act: a non-finite torque or a bus down it found (r.act_findings)
  // latches the fault; a hold torque that went out may move hold → active
  // (loop.activate_after_s).
  void close(TickRecord& r) noexcept;

  void request_stop() noexcept { stop_requested_.store(true, std::memory_order_relaxed); }
  bool stop_requested() const noexcept { return stop_requested_.load(std::memory_order_relaxed); }
  bool finished() const noexcept { return finished_; }
  Mode mode() const noexcept { return machine_.mode(); }
  // The operating mode when the stop began (nullopt: no stop yet).
  std::optional<Mode> mode_at_stop() const noexcept { return mode_at_stop_; }
  std::string_view last_reason() const noexcept { return last_reason_.view(); }
  const FaultLog& faults() const noexcept { return faults_; }
  const PlausibilityWindow& plausibility() const noexcept { return plausibility_; }
  // Stiffness the loop's stability bound refused (stiffness_guard.hpp):
  // set_stiffness commands and requests to enter active.
  std::uint64_t stiffness_refused() const noexcept { return stiffness_refused_; }
  // The run's first activation was refused: the configured Kc cannot be held
  // at the start pose (the run then stops from hold; start-up failure).
  bool start_refused() const noexcept { return start_refused_; }
  const core::JointVector& start_refusal_pose() const noexcept { return start_refusal_q_; }
  const core::TaskMatrix& stiffness_in_force() const noexcept { return kc_in_force_; }

 private:
  enum class StopPhase : std::uint8_t { kNone, kRamp, kDisable, kDone };

  void take_commands(TickRecord& r) noexcept;
  // The last set_stiffness of the tick, checked at this tick's pose.
  void apply_pending_stiffness(TickRecord& r) noexcept;
  // Whether the Kc in force holds at this tick's pose (entering active);
  // refusals are counted and reported with `what` (e.g. "request_mode active").
  bool activation_holds(TickRecord& r, std::string_view what) noexcept;
  void report_refusal(TickRecord& r, std::string_view what, const ReasonText& why) noexcept;
  void begin_stop(TickRecord& r) noexcept;
  void plan_connect(TickRecord& r) noexcept;
  void plan_control(TickRecord& r) noexcept;
  void plan_ramp(TickRecord& r) noexcept;
  // A fault found by this stage or reported in the record (the state machine latches it).
  void raise_fault(TickRecord& r, std::string_view reason) noexcept;
  // What the tick sends once in fault: the safe torque for
  // safety.fault_action_s, then the drives' exit frames.
  TickAction fault_action(TickRecord& r) noexcept;
  // The safe torque of the fault action into r.tau_Nm (fault_action.hpp).
  void write_fault_torque(TickRecord& r) noexcept;
  // The hold torque went out: loop.activate_after_s may now move hold → active.
  void after_torque(TickRecord& r) noexcept;
  void transition(TickRecord& r, Trigger trigger, std::string_view reason) noexcept;
  void on_enter(TickRecord& r, Mode from, Mode to, std::string_view reason) noexcept;
  std::int64_t ticks_in_mode(const TickRecord& r) const noexcept {
    return static_cast<std::int64_t>(r.tick) - mode_entered_tick_;
  }

  SafetyTicks ticks_;
  double connect_timeout_s_;  // for the reason text
  int m_;                     // task dimension (commands are checked against it)
  SafetyStateMachine machine_;
  Watchdog watchdog_;
  CommandRing& commands_;
  const drivers::JointBusMap& map_;
  const TickTiming& timing_;
  core::Controller& controller_;  // x0 captured on entering hold and active
  FaultActionConfig fault_;
  std::array<double, kMaxJoints> tau_limit_Nm_{};  // for the fault action's bound
  std::span<const double> last_sent_Nm_;

  std::atomic<bool> stop_requested_{false};
  StopPhase stop_phase_ = StopPhase::kNone;
  std::int64_t stop_tick_ = 0;  // tick the stop began
  std::optional<Mode> mode_at_stop_;
  int disable_sent_ = 0;
  std::int64_t mode_entered_tick_ = 0;
  bool auto_activate_pending_ = false;  // set on entering hold from connect
  bool finished_ = false;
  ReasonText last_reason_;
  FaultLog faults_;
  PlausibilityWindow plausibility_;

  EventRing& events_;
  StiffnessGuard guard_;
  core::TaskMatrix kc_in_force_;      // config.stiffness, then each accepted command
  core::TaskMatrix kc_pending_;       // the tick's last set_stiffness, not yet checked
  bool stiffness_pending_ = false;
  std::uint64_t stiffness_refused_ = 0;
  bool ever_active_ = false;
  bool start_refused_ = false;
  core::JointVector start_refusal_q_;
};

}  // namespace stiffrt::firmware_rt
