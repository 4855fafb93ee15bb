// Error frames -> statistics and bus state, as linux/can/error.h describes
// the classes (tested without a kernel CAN stack).
#include <gtest/gtest.h>

#include "stiffrt/drivers/buses/can_bus.hpp"

using namespace stiffrt::drivers;

namespace {
CanFrame error_frame(std::uint32_t cls, std::uint8_t ctrl = 0) {
  CanFrame f;
  f.error = true;
  f.id = cls;
  f.len = 8;
  f.data[1] = ctrl;
  return f;
}
}  // namespace

TEST(BusStats, ControllerWarningPassiveAndRecoveryMoveTheState) {
  BusStats s;
  apply_error_frame(error_frame(0x004, 0x04), s);  // RX warning
  EXPECT_EQ(s.state, BusState::kWarning);
  apply_error_frame(error_frame(0x004, 0x20), s);  // TX passive
  EXPECT_EQ(s.state, BusState::kPassive);
  apply_error_frame(error_frame(0x004, 0x08), s);  // back down to warning
  EXPECT_EQ(s.state, BusState::kWarning);
  apply_error_frame(error_frame(0x004, 0x40), s);  // active again
  EXPECT_EQ(s.state, BusState::kActive);
  EXPECT_EQ(s.error_frames, 4u);
  EXPECT_EQ(s.error_frames_by_class[static_cast<std::size_t>(ErrorClass::kController)], 4u);
}

TEST(BusStats, BusOffLatchesUntilRestart) {
  BusStats s;
  apply_error_frame(error_frame(0x040), s);
  EXPECT_EQ(s.state, BusState::kBusOff);
  apply_error_frame(error_frame(0x004, 0x04), s);  // a warning does not leave bus-off
  EXPECT_EQ(s.state, BusState::kBusOff);
  apply_error_frame(error_frame(0x100), s);
  EXPECT_EQ(s.state, BusState::kActive);
  EXPECT_EQ(s.error_frames_by_class[static_cast<std::size_t>(ErrorClass::kBusOff)], 1u);
  EXPECT_EQ(s.error_frames_by_class[static_cast<std::size_t>(ErrorClass::kRestarted)], 1u);
}

TEST(BusStats, ClassesAreCountedByBitAndOverflowIsCounted) {
  BusStats s;
  apply_error_frame(error_frame(0x001 | 0x002 | 0x020), s);  // tx timeout, lost arbitration, no ack
  apply_error_frame(error_frame(0x004, 0x01), s);             // controller RX overflow
  EXPECT_EQ(s.error_frames_by_class[static_cast<std::size_t>(ErrorClass::kTxTimeout)], 1u);
  EXPECT_EQ(s.error_frames_by_class[static_cast<std::size_t>(ErrorClass::kLostArbitration)], 1u);
  EXPECT_EQ(s.error_frames_by_class[static_cast<std::size_t>(ErrorClass::kAck)], 1u);
  EXPECT_EQ(s.rx_overflow, 1u);
  EXPECT_EQ(s.state, BusState::kActive);
}

TEST(CanFrame, ValidityFollowsTheFrameKind) {
  CanFrame f;
  f.id = 0x7FF;
  f.len = 8;
  EXPECT_TRUE(is_valid(f));
  f.id = 0x800;
  EXPECT_FALSE(is_valid(f));
  f.extended = true;
  EXPECT_TRUE(is_valid(f));
  f.id = 0x20000000;
  EXPECT_FALSE(is_valid(f));
  f = CanFrame{};
  f.fd = true;
  f.len = 12;
  EXPECT_TRUE(is_valid(f));
  f.len = 13;
  EXPECT_FALSE(is_valid(f));
  f.len = 8;
  f.rtr = true;
  EXPECT_FALSE(is_valid(f));
  f = CanFrame{};
  f.len = 12;
  EXPECT_FALSE(is_valid(f));
}
