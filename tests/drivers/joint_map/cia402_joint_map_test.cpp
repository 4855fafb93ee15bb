// CiA 402 CST joints in the joint bus map, next to an MIT joint on the same
// bus: config, TPDO1 -> joint values, RPDO1 + one SYNC per bus, the enable
// sequence against an emulated drive state machine, and the bus budget.
#include <gtest/gtest.h>

#include <array>

#include "alloc_counter.hpp"
#include "stiffrt/drivers/protocols/cia402/cia402_codec.hpp"
#include "stiffrt/drivers/joint_map/joint_bus_map.hpp"

using namespace stiffrt::drivers;

namespace {
const std::string kCfg = STIFFRT_TEST_DATA_DIR "/cia402_two_joints.yaml";

CanFrame tpdo1(std::uint8_t node, std::uint16_t sw, std::int32_t pos, std::int16_t torque) {
  CanFrame f;
  f.id = 0x180u + node;
  f.len = 8;
  const auto p = static_cast<std::uint32_t>(pos);
  const auto t = static_cast<std::uint16_t>(torque);
  f.data = {static_cast<std::uint8_t>(sw), static_cast<std::uint8_t>(sw >> 8), static_cast<std::uint8_t>(p),
            static_cast<std::uint8_t>(p >> 8), static_cast<std::uint8_t>(p >> 16), static_cast<std::uint8_t>(p >> 24),
            static_cast<std::uint8_t>(t), static_cast<std::uint8_t>(t >> 8)};
  return f;
}

std::string error_of(const std::string& yaml) {
  try {
    parse_joint_map(yaml, "c.yaml");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

// knee: node 2, 4096 counts/rad, rated 10 N m, direction -1, gear 2.
// TPDO1 position 8192 counts = 2 rad drive -> q = -(2 - 0) / 2 = -1 rad;
// torque 300 per mille = 3 N m drive -> tau = -3 * 2 = -6 N m.
TEST(Cia402JointMap, Tpdo1BecomesJointValues) {
  JointBusMap map(load_joint_map(kCfg));
  map.decode(tpdo1(2, 0x0627, 8192, 300), 4);
  const JointFeedback& f = map.feedback(1);
  ASSERT_TRUE(f.received);
  EXPECT_DOUBLE_EQ(f.position_rad, -1.0);
  EXPECT_DOUBLE_EQ(f.torque_Nm, -6.0);
  EXPECT_FALSE(f.has_velocity);
  EXPECT_TRUE(f.operational);
  EXPECT_EQ(f.status_word, 0x0627);
  EXPECT_FALSE(map.feedback(0).received);
  // A TPDO naming the MIT drive's node id is not taken as MIT feedback.
  map.decode(tpdo1(3, 0x0627, 0, 0), 4);
  EXPECT_FALSE(map.feedback(2).received);
  EXPECT_EQ(map.bus_counters(0).unexpected_drive_id, 1u);
  // A fault statusword is reported as a drive fault.
  map.decode(tpdo1(1, 0x0008, 0, 0), 5);
  EXPECT_EQ(map.counters(0).drive_faults, 1u);
  EXPECT_FALSE(map.feedback(0).operational);
}

// hip: 5 N m joint torque = 250 per mille of 20 N m; knee: 4 N m joint ->
// -4 / 2 = -2 N m drive = -200 per mille; then one SYNC for the bus.
TEST(Cia402JointMap, TorquesBecomeRpdo1FramesAndOneSync) {
  JointBusMap map(load_joint_map(kCfg));
  ASSERT_EQ(map.frames_per_tick(), 4u);
  std::array<double, 3> tau = {5.0, 4.0, 0.0};
  std::array<CanFrame, 4> out;
  ASSERT_EQ(map.encode_torques(tau, out), 4u);
  EXPECT_EQ(out[0].id, 0x201u);
  ASSERT_EQ(out[0].len, 4);
  EXPECT_EQ(out[0].data[0], 0x0F);  // enable operation
  EXPECT_EQ(out[0].data[2] | (out[0].data[3] << 8), 250);
  EXPECT_EQ(out[1].id, 0x202u);
  EXPECT_EQ(static_cast<std::int16_t>(out[1].data[2] | (out[1].data[3] << 8)), -200);
  EXPECT_EQ(out[2].id, 3u);  // MIT command
  EXPECT_EQ(out[3].id, 0x080u);
  EXPECT_EQ(out[3].len, 0);
  // 40 N m on the hip is 2000 per mille: clamped at 1500 and counted.
  tau[0] = 40.0;
  map.encode_torques(tau, out);
  EXPECT_EQ(out[0].data[2] | (out[0].data[3] << 8), 1500);
  EXPECT_EQ(map.counters(0).commands_clamped, 1u);
  std::array<CanFrame, 3> small;
  EXPECT_EQ(map.encode_torques(tau, small), 0u);
  stiffrt::test::AllocationCounter counter;
  map.encode_torques(tau, out);
  map.decode(tpdo1(1, 0x0627, 1, 1), 1);
  EXPECT_EQ(counter.count(), 0u);
}

// An emulated CiA 402 drive walks its state machine on the controlwords the
// map sends; after a few ticks every joint is operational.
TEST(Cia402JointMap, EnableSequenceReachesOperationEnabled) {
  JointBusMap map(load_joint_map(kCfg));
  std::array<std::uint16_t, 3> sw = {0x0040, 0x0008, 0};  // node 1 switch-on disabled, node 2 in fault
  bool started[3] = {false, false, false};
  std::uint16_t last_cw[3] = {0, 0, 0};
  std::array<CanFrame, 16> out;
  for (std::uint64_t tick = 0; tick < 20 && !map.all_operational(); ++tick) {
    const std::size_t n = map.enable_frames(out, tick);
    bool sync = false;
    for (std::size_t i = 0; i < n; ++i) {
      const CanFrame& f = out[i];
      if (f.id == 0x000 && f.data[0] == 0x01 && f.data[1] >= 1 && f.data[1] <= 2) started[f.data[1] - 1] = true;
      if (f.id == 0x080) sync = true;
      if (f.id == 0x201 || f.id == 0x202) {
        const std::size_t k = f.id - 0x201;
        const std::uint16_t cw = static_cast<std::uint16_t>(f.data[0] | (f.data[1] << 8));
        const Cia402State s = Cia402Codec::state_of(sw[k]);
        if (s == Cia402State::kFault && (cw & 0x80) && !(last_cw[k] & 0x80)) sw[k] = 0x0040;
        else if (s == Cia402State::kSwitchOnDisabled && cw == 0x0006) sw[k] = 0x0021;
        else if (s == Cia402State::kReadyToSwitchOn && cw == 0x0007) sw[k] = 0x0023;
        else if (s == Cia402State::kSwitchedOn && cw == 0x000F) sw[k] = 0x0027;
        last_cw[k] = cw;
      }
      if (f.id == 3 && MitCodec::special_kind(f) == MitSpecial::kEnterMotorMode) {
        MitReply y;
        y.drive_id = 3;
        CanFrame r;
        MitCodec::encode_reply(y, MitRanges{}, 16, 6, r);
        map.decode(r, tick);
      }
    }
    ASSERT_TRUE(sync) << "enable frames carry the SYNC that makes TPDOs go out";
    for (std::uint8_t node = 1; node <= 2; ++node) {
      if (started[node - 1]) map.decode(tpdo1(node, sw[node - 1], 0, 0), tick);
    }
  }
  EXPECT_TRUE(map.all_operational());
  EXPECT_EQ(Cia402Codec::state_of(sw[0]), Cia402State::kOperationEnabled);
  EXPECT_EQ(Cia402Codec::state_of(sw[1]), Cia402State::kOperationEnabled);
}

// RPDO1 4 bytes (95 bits worst case) + TPDO1 8 bytes (135) per CiA joint,
// MIT 135 + 115, one SYNC (55) per bus: 2 * 230 + 250 + 55 = 765 of 1000 bits.
TEST(Cia402JointMap, BudgetCountsOneSyncPerBus) {
  EXPECT_EQ(worst_case_frame_bits(4, false), 95u);
  EXPECT_EQ(worst_case_frame_bits(0, false), 55u);
  const auto r = check_bus_budget(load_joint_map(kCfg));
  EXPECT_EQ(r.buses[0].bits_per_tick, 765u);
  EXPECT_EQ(r.buses[0].verdict, BudgetVerdict::kWarn);
}

TEST(Cia402JointMap, ConfigErrorsAreClear) {
  const std::string base = "buses:\n  - {name: a, uri: \"loopback:x\", host_id: 16}\njoints:\n";
  std::string msg = error_of(base + "  - {bus: a, drive_id: 1, protocol: cia402, rated_torque_Nm: 5}\n");
  EXPECT_NE(msg.find("joints[0].counts_per_rad (joint 1): value '<missing>'"), std::string::npos) << msg;
  msg = error_of(base + "  - {bus: a, drive_id: 1, protocol: cia402, counts_per_rad: 100, rated_torque_Nm: -1}\n");
  EXPECT_NE(msg.find("rated_torque_Nm"), std::string::npos) << msg;
  msg = error_of(base + "  - {bus: a, drive_id: 1, counts_per_rad: 100}\n");
  EXPECT_NE(msg.find("cia402 only"), std::string::npos) << msg;
  msg = error_of(base + "  - {bus: a, drive_id: 1, protocol: cia402, counts_per_rad: 100, rated_torque_Nm: 5, reply_len: 8}\n");
  EXPECT_NE(msg.find("joints[0].reply_len (joint 1): value '8': expected no such key for protocol cia402"), std::string::npos) << msg;
  msg = error_of(base + "  - {bus: a, drive_id: 1, protocol: canopen}\n");
  EXPECT_NE(msg.find("one of: mit, cia402"), std::string::npos) << msg;
  msg = error_of("buses:\n  - {name: a, uri: \"loopback:x\"}\njoints:\n  - {bus: a, drive_id: 1}\n"
                 "  - {bus: a, drive_id: 2, protocol: cia402, counts_per_rad: 100, rated_torque_Nm: 5}\n");
  EXPECT_NE(msg.find("buses[0].host_id: value '0'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("NMT"), std::string::npos) << msg;
}
