#include "stiffrt/firmware_rt/safety/safety_state_machine.hpp"

#include <gtest/gtest.h>

#include <array>
#include <memory>
#include <string>

#include "alloc_counter.hpp"

namespace stiffrt::firmware_rt {
namespace {

constexpr std::array kModes{Mode::kBoot, Mode::kConnect, Mode::kHold, Mode::kActive, Mode::kFault, Mode::kShutdown};
constexpr std::array kTriggers{Trigger::kStart,       Trigger::kFeedbackFresh, Trigger::kRequestActive,
                               Trigger::kRequestHold, Trigger::kFault,         Trigger::kReset,
                               Trigger::kShutdown};

// The expected legal transitions, written independently of the implementation's table.
std::optional<Mode> expected_target(Mode from, Trigger t) {
  if (from == Mode::kShutdown) return std::nullopt;
  if (t == Trigger::kShutdown) return Mode::kShutdown;
  if (from == Mode::kBoot && t == Trigger::kStart) return Mode::kConnect;
  if (from == Mode::kConnect && t == Trigger::kFeedbackFresh) return Mode::kHold;
  if (from == Mode::kHold && t == Trigger::kRequestActive) return Mode::kActive;
  if (from == Mode::kActive && t == Trigger::kRequestHold) return Mode::kHold;
  if (t == Trigger::kFault && (from == Mode::kConnect || from == Mode::kHold || from == Mode::kActive)) {
    return Mode::kFault;
  }
  if (from == Mode::kFault && t == Trigger::kReset) return Mode::kConnect;
  return std::nullopt;
}

// Drives a fresh machine into `mode` through legal transitions only.
void drive_to(SafetyStateMachine& sm, Mode mode) {
  auto step = [&](Trigger t) { ASSERT_TRUE(sm.handle(t, "setup", 0).accepted); };
  switch (mode) {
    case Mode::kBoot: return;
    case Mode::kConnect: step(Trigger::kStart); return;
    case Mode::kHold: step(Trigger::kStart); step(Trigger::kFeedbackFresh); return;
    case Mode::kActive:
      step(Trigger::kStart); step(Trigger::kFeedbackFresh); step(Trigger::kRequestActive); return;
    case Mode::kFault: step(Trigger::kStart); step(Trigger::kFault); return;
    case Mode::kShutdown: step(Trigger::kShutdown); return;
  }
}

// Every (mode, trigger) pair: legal ones move to the expected mode and emit a
// transition event carrying the reason; illegal ones are rejected with a
// reason, emit a rejection event and leave the mode unchanged.
TEST(SafetyStateMachine, EveryPairOfModeAndTrigger) {
  int legal = 0, illegal = 0;
  for (Mode from : kModes) {
    for (Trigger t : kTriggers) {
      auto events = std::make_unique<EventRing>();
      SafetyStateMachine sm(events.get());
      drive_to(sm, from);
      ASSERT_EQ(sm.mode(), from);
      EventSample drained;
      while (events->try_pop(drained)) {
      }
      const auto result = sm.handle(t, "because test", 42);
      const auto expected = expected_target(from, t);
      SCOPED_TRACE(std::string(to_string(from)) + " + " + to_string(t));
      EXPECT_EQ(SafetyStateMachine::target(from, t), expected);
      EventSample event;
      ASSERT_TRUE(events->try_pop(event));
      EXPECT_EQ(event.tick, 42);
      EXPECT_EQ(event.from_mode, from);
      if (expected) {
        ++legal;
        EXPECT_TRUE(result.accepted);
        EXPECT_EQ(result.to, *expected);
        EXPECT_EQ(sm.mode(), *expected);
        EXPECT_TRUE(result.rejection.empty());
        EXPECT_EQ(event.kind, EventKind::kTransition);
        EXPECT_EQ(event.mode, *expected);
        EXPECT_NE(event.reason.view().find("because test"), std::string_view::npos);
      } else {
        ++illegal;
        EXPECT_FALSE(result.accepted);
        EXPECT_EQ(result.to, from);
        EXPECT_EQ(sm.mode(), from);
        EXPECT_FALSE(result.rejection.empty());
        EXPECT_EQ(event.mode, from);
        if (from == Mode::kFault && t == Trigger::kFault) {
          EXPECT_EQ(event.kind, EventKind::kFaultWhileLatched);
        } else {
          EXPECT_EQ(event.kind, EventKind::kRejectedRequest);
          EXPECT_NE(event.reason.view().find(result.rejection), std::string_view::npos);
          EXPECT_NE(event.reason.view().find(to_string(t)), std::string_view::npos);
        }
      }
      EXPECT_FALSE(events->try_pop(event)) << "exactly one event per request";
    }
  }
  EXPECT_EQ(legal, 13);
  EXPECT_EQ(illegal, 6 * 7 - 13);
}

// A fault latches: the first reason stays, later faults are counted, nothing
// but reset or shutdown leaves fault, and reset goes back through connect.
TEST(SafetyStateMachine, FaultLatchesUntilResetAndResetReturnsToConnect) {
  SafetyStateMachine sm(nullptr);
  drive_to(sm, Mode::kActive);
  EXPECT_TRUE(sm.handle(Trigger::kFault, "joint 3 feedback stale", 10).accepted);
  EXPECT_FALSE(sm.handle(Trigger::kFault, "deadline burst", 11).accepted);
  EXPECT_EQ(sm.latched_fault_reason(), "joint 3 feedback stale");
  EXPECT_EQ(sm.fault_count(), 2u);
  for (Trigger t : {Trigger::kRequestActive, Trigger::kRequestHold, Trigger::kFeedbackFresh, Trigger::kStart}) {
    EXPECT_FALSE(sm.handle(t, "try", 12).accepted);
    EXPECT_EQ(sm.mode(), Mode::kFault);
  }
  const auto reset = sm.handle(Trigger::kReset, "operator reset", 13);
  EXPECT_TRUE(reset.accepted);
  EXPECT_EQ(sm.mode(), Mode::kConnect);
  EXPECT_FALSE(sm.handle(Trigger::kRequestActive, "too early", 14).accepted);
  EXPECT_TRUE(sm.handle(Trigger::kFeedbackFresh, "all joints fresh", 15).accepted);
  EXPECT_TRUE(sm.handle(Trigger::kRequestActive, "operator", 16).accepted);
}

// Shutdown is terminal.
TEST(SafetyStateMachine, ShutdownIsTerminal) {
  SafetyStateMachine sm(nullptr);
  drive_to(sm, Mode::kHold);
  EXPECT_TRUE(sm.handle(Trigger::kShutdown, "SIGINT", 1).accepted);
  for (Trigger t : kTriggers) EXPECT_FALSE(sm.handle(t, "after", 2).accepted);
  EXPECT_EQ(sm.mode(), Mode::kShutdown);
}

// Only hold, active and shutdown can be requested by an operator.
TEST(SafetyStateMachine, RequestableModes) {
  EXPECT_EQ(trigger_for_requested_mode(Mode::kHold), Trigger::kRequestHold);
  EXPECT_EQ(trigger_for_requested_mode(Mode::kActive), Trigger::kRequestActive);
  EXPECT_EQ(trigger_for_requested_mode(Mode::kShutdown), Trigger::kShutdown);
  EXPECT_FALSE(trigger_for_requested_mode(Mode::kBoot));
  EXPECT_FALSE(trigger_for_requested_mode(Mode::kConnect));
  EXPECT_FALSE(trigger_for_requested_mode(Mode::kFault));
}

// Long reasons are cut to the fixed capacity, never overflow.
TEST(SafetyStateMachine, LongReasonIsTruncated) {
  auto events = std::make_unique<EventRing>();
  SafetyStateMachine sm(events.get());
  const std::string long_reason(1000, 'x');
  sm.handle(Trigger::kStart, long_reason, 0);
  EventSample e;
  ASSERT_TRUE(events->try_pop(e));
  EXPECT_EQ(e.reason.length, ReasonText::kCapacity - 1);
  EXPECT_EQ(e.reason.text[ReasonText::kCapacity - 1], '\0');
}

// Transitions run on the RT thread: no allocation, even when the ring is full.
TEST(SafetyStateMachine, HandleDoesNotAllocate) {
  auto events = std::make_unique<EventRing>();
  SafetyStateMachine sm(events.get());
  test::AllocationCounter counter;
  for (int i = 0; i < 300; ++i) {  // more than the ring holds
    sm.handle(Trigger::kStart, "s", i);
    sm.handle(Trigger::kFault, "f", i);
    sm.handle(Trigger::kReset, "r", i);
    sm.handle(Trigger::kRequestActive, "illegal", i);
    sm.handle(Trigger::kFeedbackFresh, "h", i);
    sm.handle(Trigger::kFault, "f", i);
    sm.handle(Trigger::kReset, "r", i);
    sm.handle(Trigger::kReset, "illegal", i);
    sm.handle(Trigger::kFault, "back to boot impossible", i);
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_GT(events->dropped(), 0u);
}

}  // namespace
}  // namespace stiffrt::firmware_rt
