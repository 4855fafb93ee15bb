#pragma once
// The one record a tick fills as it goes down the pipeline (runtime_pipeline.cpp):
// read → safety → control → safety review → act → safety close → observe.
// Each field names the stage that writes it; a stage only reads what the
// stages before it wrote, and no stage calls another: a fault that control or
// act finds is written here (findings) and the safety stage decides on it
// further down the same tick. The record is sized once at start-up and
// refilled every tick (no heap).
#include <array>
#include <cstdint>
#include <span>
#include <string_view>

#include "stiffrt/core/control/controller.hpp"
#include "stiffrt/drivers/buses/can_frame.hpp"
#include "stiffrt/firmware_rt/tick/clock.hpp"
#include "stiffrt/firmware_rt/telemetry/events.hpp"
#include "stiffrt/firmware_rt/telemetry/telemetry_samples.hpp"

namespace stiffrt::firmware_rt {

// What the tick does with the drives; chosen by the safety stage, carried
// out by control (the torque) and act (the frames).
enum class TickAction : std::uint8_t {
  kNone,          // nothing to send (fault, after the drives were told to stop)
  kEnable,        // connect: enable frames, no torque yet
  kHoldTorque,    // gravity compensation + joint damping
  kActiveTorque,  // core::Controller::step, eq. (3)–(12)
  kFaultTorque,   // the configured safe action (fault_action.hpp)
  kDisable,       // the drives leave motor mode
};

inline bool is_control_torque(TickAction a) noexcept { return a == TickAction::kHoldTorque || a == TickAction::kActiveTorque; }

// Faults a stage found this tick, in the order it found them. Only the safety
// stage turns them into transitions (SafetyStage::review after control,
// SafetyStage::close after act), so a fault found mid-tick still takes effect
// in the same tick.
struct TickFindings {
  // act: a non-finite torque plus one bus down per tracked bus (act_stage.hpp checks it)
  static constexpr std::size_t kCapacity = 17;
  std::array<ReasonText, kCapacity> reasons{};
  std::size_t count = 0;

  void add(std::string_view reason) noexcept {
    if (count < kCapacity) reasons[count++].assign(reason);
  }
};

struct TickRecord {
  // --- the loop (Pipeline::tick_once)
  std::uint64_t tick = 0;
  PeriodicSchedule::Wake wake{};
  double t_s = 0.0;                 // since the first tick, on the loop clock
  std::int64_t cpu_start_ns = 0;    // CLOCK_MONOTONIC at wake-up (compute time)

  // --- read: this tick's measurements (n entries used)
  std::array<bool, kMaxJoints> fresh{};
  std::array<double, kMaxJoints> drive_temperature_C{};  // the drive's own (Damiao: MOS), from its last reply
  std::array<double, kMaxJoints> rotor_temperature_C{};  // Damiao's rotor temperature; NaN for other protocols
  core::ControllerInputs inputs;    // q, q̇, τ measured; control adds Kc and the direction

  // --- safety: the mode, the action, and what a mode entry asks of others
  Mode mode = Mode::kBoot;          // kept current by every transition of the tick
  std::uint64_t fault_count = 0;    // faults so far, latched ones included (ditto)
  TickAction action = TickAction::kNone;
  std::uint32_t stale_mask = 0;     // joints without fresh feedback (they keep their last torque)
  bool ramping = false;             // stop ramp: blend the active torque into the hold torque
  double ramp_scale = 1.0;          // weight of the active torque in that blend (1 → 0)
  bool stopping = false;            // a stop is under way ("final" statistics are taken before it)
  bool may_activate = false;        // hold → active may follow this tick's torque (loop.activate_after_s)
  bool drives_reenabled = false;    // connect entered: the previous torque starts over at zero
  bool entered_active = false;      // active entered this tick (q at activation)
  bool new_stiffness = false;       // operator Kc this tick (the last one wins)
  core::TaskMatrix stiffness;
  bool new_direction = false;       // operator disturbance direction this tick
  core::TaskVector direction;

  // --- control: the torque of the action, before limits (N·m, n entries);
  // safety writes it instead for the fault torque (its own safe action)
  std::array<double, kMaxJoints> tau_Nm{};
  const core::ControllerOutput* active = nullptr;  // this tick's controller output (active torque only)
  TickFindings control_findings;    // the controller's fault, for SafetyStage::review

  // --- act: what was limited and sent
  bool limited = false;             // the limiter's report below is this tick's
  std::uint32_t saturated_mask = 0; // joints clamped at their limit now (held over ticks without torque)
  std::uint32_t saturation_onset_mask = 0;  // ... that were not clamped before this tick
  std::span<const double> tau_sent_Nm;  // the torque in effect on the drives after this tick
  std::span<const drivers::CanFrame> tx;  // the frames sent
  TickFindings act_findings;        // a non-finite torque, a bus down: for SafetyStage::close

  // Start of a tick: everything a stage decides is cleared; the sizes stay.
  void begin(std::uint64_t tick_number) noexcept {
    tick = tick_number;
    action = TickAction::kNone;
    stale_mask = 0;
    ramping = false;
    ramp_scale = 1.0;
    stopping = false;
    may_activate = false;
    drives_reenabled = false;
    entered_active = false;
    new_stiffness = false;
    new_direction = false;
    active = nullptr;
    control_findings.count = 0;
    limited = false;
    saturation_onset_mask = 0;
    tx = {};
    act_findings.count = 0;
  }
};

}  // namespace stiffrt::firmware_rt
