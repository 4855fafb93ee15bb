#include "stiffrt/firmware_rt/safety/mode_command.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "alloc_counter.hpp"

namespace stiffrt::firmware_rt {
namespace {

ValidatedCommand mode_request(std::int64_t seq, Mode mode) {
  ValidatedCommand c;
  c.seq = seq;
  c.kind = CommandKind::kRequestMode;
  c.mode = mode;
  return c;
}

ValidatedCommand reset(std::int64_t seq) {
  ValidatedCommand c;
  c.seq = seq;
  c.kind = CommandKind::kReset;
  return c;
}

// An operator session: activation before hold is refused (event names the
// command), then hold -> active -> fault -> reset -> connect, each with the
// command's sequence number as the reason.
TEST(ModeCommand, OperatorRequestsGoThroughTheStateMachine) {
  auto events = std::make_unique<EventRing>();
  SafetyStateMachine sm(events.get());
  sm.handle(Trigger::kStart, "drives enabled", 0);
  EventSample e;
  while (events->try_pop(e)) {
  }

  auto r = apply_mode_command(sm, mode_request(7, Mode::kActive), 1);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(sm.mode(), Mode::kConnect);
  ASSERT_TRUE(events->try_pop(e));
  EXPECT_EQ(e.kind, EventKind::kRejectedRequest);
  EXPECT_NE(e.reason.view().find("operator command seq 7"), std::string_view::npos) << e.reason.view();

  sm.handle(Trigger::kFeedbackFresh, "all joints fresh", 2);
  EXPECT_TRUE(apply_mode_command(sm, mode_request(8, Mode::kActive), 3).accepted);
  EXPECT_EQ(sm.mode(), Mode::kActive);
  EXPECT_TRUE(apply_mode_command(sm, mode_request(9, Mode::kHold), 4).accepted);
  EXPECT_EQ(sm.mode(), Mode::kHold);
  EXPECT_FALSE(apply_mode_command(sm, reset(10), 5).accepted);  // nothing to reset
  sm.handle(Trigger::kFault, "joint 2 velocity limit", 6);
  EXPECT_TRUE(apply_mode_command(sm, reset(11), 7).accepted);
  EXPECT_EQ(sm.mode(), Mode::kConnect);
  EXPECT_TRUE(apply_mode_command(sm, mode_request(12, Mode::kShutdown), 8).accepted);
  EXPECT_EQ(sm.mode(), Mode::kShutdown);
}

// Non-mode commands and unrequestable modes never change the mode; no allocation.
TEST(ModeCommand, NonModeCommandsDoNothing) {
  SafetyStateMachine sm(nullptr);
  sm.handle(Trigger::kStart, "s", 0);
  ValidatedCommand stiffness;
  stiffness.kind = CommandKind::kSetStiffness;
  test::AllocationCounter counter;
  EXPECT_FALSE(apply_mode_command(sm, stiffness, 1).accepted);
  EXPECT_FALSE(apply_mode_command(sm, mode_request(1, Mode::kFault), 1).accepted);
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_EQ(sm.mode(), Mode::kConnect);
}

}  // namespace
}  // namespace stiffrt::firmware_rt
