// CiA 402 CST codec: frames against hand-annotated bytes (docs/can-and-drivers.md ids
// and object layout), statusword masks, the enable sequence.
#include <gtest/gtest.h>

#include <cmath>

#include "alloc_counter.hpp"
#include "stiffrt/drivers/protocols/cia402/cia402_codec.hpp"

using namespace stiffrt::drivers;

TEST(Cia402Codec, NmtSyncAndRpdo1HaveTheDocumentedBytes) {
  CanFrame f;
  Cia402Codec::encode_nmt(NmtCommand::kStart, 5, f);
  EXPECT_EQ(f.id, 0x000u);  // NMT
  ASSERT_EQ(f.len, 2);
  EXPECT_EQ(f.data[0], 0x01);  // start
  EXPECT_EQ(f.data[1], 0x05);  // node
  Cia402Codec::encode_sync(f);
  EXPECT_EQ(f.id, 0x080u);
  EXPECT_EQ(f.len, 0);
  // RPDO1 of node 3: 0x200 + 3; controlword 0x000F -> 0F 00; torque -250 per mille = 0xFF06 -> 06 FF.
  Cia402Codec::encode_rpdo1(3, kControlEnableOperation, -250, f);
  EXPECT_EQ(f.id, 0x203u);
  ASSERT_EQ(f.len, 4);
  EXPECT_EQ(f.data[0], 0x0F);
  EXPECT_EQ(f.data[1], 0x00);
  EXPECT_EQ(f.data[2], 0x06);
  EXPECT_EQ(f.data[3], 0xFF);
}

// TPDO1 of node 2 (0x182): statusword 0x0627 (operation enabled), position
// 0x00012345 = 74565 counts, torque actual 0x01F4 = 500 per mille.
TEST(Cia402Codec, Tpdo1DecodesStatusPositionAndTorque) {
  CanFrame f;
  f.id = 0x182;
  f.len = 8;
  f.data = {0x27, 0x06, 0x45, 0x23, 0x01, 0x00, 0xF4, 0x01};
  Cia402Feedback fb;
  ASSERT_EQ(Cia402Codec::decode_tpdo1(f, fb), FeedbackStatus::kOk);
  EXPECT_EQ(fb.node_id, 2);
  EXPECT_EQ(fb.statusword, 0x0627);
  EXPECT_EQ(fb.position_counts, 74565);
  EXPECT_EQ(fb.torque_permille, 500);
  EXPECT_EQ(Cia402Codec::state_of(fb.statusword), Cia402State::kOperationEnabled);
  // Negative position: 0xFFFFFFFE = -2.
  f.data = {0x40, 0x00, 0xFE, 0xFF, 0xFF, 0xFF, 0x00, 0x80};
  ASSERT_EQ(Cia402Codec::decode_tpdo1(f, fb), FeedbackStatus::kOk);
  EXPECT_EQ(fb.position_counts, -2);
  EXPECT_EQ(fb.torque_permille, -32768);
  f.len = 6;
  EXPECT_EQ(Cia402Codec::decode_tpdo1(f, fb), FeedbackStatus::kWrongLength);
  f.len = 8;
  f.id = 0x282;  // TPDO2
  EXPECT_EQ(Cia402Codec::decode_tpdo1(f, fb), FeedbackStatus::kWrongKind);
}

TEST(Cia402Codec, StatuswordMasksGiveTheDocumentedStates) {
  EXPECT_EQ(Cia402Codec::state_of(0x0040), Cia402State::kSwitchOnDisabled);
  EXPECT_EQ(Cia402Codec::state_of(0x0250), Cia402State::kSwitchOnDisabled);  // other bits ignored (mask 0x4F)
  EXPECT_EQ(Cia402Codec::state_of(0x0021), Cia402State::kReadyToSwitchOn);
  EXPECT_EQ(Cia402Codec::state_of(0x0023), Cia402State::kSwitchedOn);
  EXPECT_EQ(Cia402Codec::state_of(0x0027), Cia402State::kOperationEnabled);
  EXPECT_EQ(Cia402Codec::state_of(0x0007), Cia402State::kQuickStopActive);
  EXPECT_EQ(Cia402Codec::state_of(0x0008), Cia402State::kFault);
  EXPECT_EQ(Cia402Codec::state_of(0x0218), Cia402State::kFault);
  EXPECT_EQ(Cia402Codec::state_of(0x0000), Cia402State::kNotReadyToSwitchOn);
}

// Shutdown -> switch on -> enable operation; a fault is reset on a rising edge of bit 7.
TEST(Cia402Codec, ControlwordSequenceLeadsToOperationEnabled) {
  EXPECT_EQ(Cia402Codec::controlword_toward_enabled(Cia402State::kSwitchOnDisabled, false), 0x0006);
  EXPECT_EQ(Cia402Codec::controlword_toward_enabled(Cia402State::kReadyToSwitchOn, false), 0x0007);
  EXPECT_EQ(Cia402Codec::controlword_toward_enabled(Cia402State::kSwitchedOn, false), 0x000F);
  EXPECT_EQ(Cia402Codec::controlword_toward_enabled(Cia402State::kOperationEnabled, false), 0x000F);
  EXPECT_EQ(Cia402Codec::controlword_toward_enabled(Cia402State::kFault, false), 0x0000);
  EXPECT_EQ(Cia402Codec::controlword_toward_enabled(Cia402State::kFault, true), 0x0080);
}

TEST(Cia402Codec, TorqueToPermilleClampsAndRejectsNaN) {
  std::int16_t pm = 0;
  EXPECT_EQ(Cia402Codec::torque_to_permille(2.5, 10.0, 1000, pm), CommandStatus::kOk);
  EXPECT_EQ(pm, 250);
  EXPECT_EQ(Cia402Codec::torque_to_permille(-30.0, 10.0, 1500, pm), CommandStatus::kClamped);
  EXPECT_EQ(pm, -1500);
  EXPECT_EQ(Cia402Codec::torque_to_permille(std::nan(""), 10.0, 1000, pm), CommandStatus::kNonFinite);
  EXPECT_EQ(pm, 0);
  EXPECT_EQ(Cia402Codec::torque_to_permille(1.0, 0.0, 1000, pm), CommandStatus::kNonFinite);
}

TEST(Cia402Codec, EncodeAndDecodeDoNotAllocate) {
  CanFrame f;
  Cia402Feedback fb;
  std::int16_t pm;
  stiffrt::test::AllocationCounter counter;
  for (int k = 0; k < 100; ++k) {
    Cia402Codec::torque_to_permille(0.01 * k, 10.0, 1000, pm);
    Cia402Codec::encode_rpdo1(1, kControlEnableOperation, pm, f);
    f.id = 0x181;
    f.len = 8;
    Cia402Codec::decode_tpdo1(f, fb);
  }
  EXPECT_EQ(counter.count(), 0u);
}
