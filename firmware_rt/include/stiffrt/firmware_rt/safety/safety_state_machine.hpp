#pragma once
// The safety state machine of docs/architecture.md:
//
//   boot ──start──▶ connect ──feedback_fresh──▶ hold ──request_active──▶ active
//                     ▲                          ▲ └──────request_hold───────┘
//                     │ reset                    │
//   connect/hold/active ──fault──▶ fault (latched) ─┘(via connect)
//   any mode but shutdown ──shutdown──▶ shutdown (terminal)
//
// Only the transitions in the table (safety_state_machine.cpp, kRules) exist;
// any other (mode, trigger) pair is rejected with a reason and leaves the
// mode unchanged. A fault latches: further faults are recorded as events but
// change nothing, and only `reset` leaves fault.
//
// Reset rule: reset from fault always goes to connect, never straight to hold
// or active. The loop must see fresh feedback from every joint again
// (feedback_fresh → hold, with the equilibrium re-captured at the current
// pose) and activation needs a new explicit request, so a reset can never make
// the arm jump.
//
// Every accepted transition and every rejection is pushed as an EventSample
// into the event ring given at construction (RT side is its only producer).
// handle() never allocates, locks, throws or prints.
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string_view>

#include "stiffrt/firmware_rt/telemetry/events.hpp"

namespace stiffrt::firmware_rt {

enum class Trigger : std::uint8_t {
  kStart,          // drives enabled, waiting for feedback
  kFeedbackFresh,  // fresh feedback from every joint
  kRequestActive,  // operator/config asks for stiffness control
  kRequestHold,    // operator asks to go back to gravity compensation + damping
  kFault,          // a watchdog or check failed
  kReset,          // explicit reset of a latched fault
  kShutdown,       // SIGINT/SIGTERM, end of run, operator request
};
inline constexpr std::size_t kTriggerCount = 7;

const char* to_string(Trigger trigger) noexcept;

struct TransitionResult {
  bool accepted = false;
  Mode from = Mode::kBoot;
  Mode to = Mode::kBoot;  // == from when rejected
  // Why a request was rejected (static text); empty when accepted.
  std::string_view rejection;
};

class SafetyStateMachine {
 public:
  // events may be null (no event stream, e.g. in a unit test of the table).
  explicit SafetyStateMachine(EventRing* events) noexcept : events_(events) {}

  TransitionResult handle(Trigger trigger, std::string_view reason, std::int64_t tick) noexcept;

  Mode mode() const noexcept { return mode_; }
  bool faulted() const noexcept { return mode_ == Mode::kFault; }
  // Reason of the fault that is latched now (or was latched last).
  std::string_view latched_fault_reason() const noexcept { return fault_reason_.view(); }
  std::uint64_t fault_count() const noexcept { return fault_count_; }       // incl. while latched
  std::uint64_t rejected_count() const noexcept { return rejected_count_; }

  // Whether the table has (from, trigger); the single source of legality.
  static std::optional<Mode> target(Mode from, Trigger trigger) noexcept;

 private:
  void emit(EventKind kind, Mode from, Mode to, std::initializer_list<std::string_view> text,
            std::int64_t tick) noexcept;

  EventRing* events_;
  Mode mode_ = Mode::kBoot;
  ReasonText fault_reason_;
  std::uint64_t fault_count_ = 0;
  std::uint64_t rejected_count_ = 0;
};

// The trigger an operator's mode request maps to (hold, active, shutdown);
// nullopt for modes that cannot be requested (boot, connect, fault).
std::optional<Trigger> trigger_for_requested_mode(Mode requested) noexcept;

}  // namespace stiffrt::firmware_rt
