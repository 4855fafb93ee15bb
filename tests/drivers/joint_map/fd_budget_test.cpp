// The bus budget of CAN FD frames, against a hand computation written out
// here field by field (ISO 11898-1:2015 frame layout), and the OpenArm case:
// eight Damiao joints at 1 kHz refused on classical CAN at 1 Mbit/s,
// accepted on CAN FD at 1 / 5 Mbit/s with BRS.
#include <gtest/gtest.h>

#include <string>

#include "stiffrt/drivers/joint_map/bus_budget.hpp"
#include "stiffrt/drivers/buses/bus_error.hpp"
#include "stiffrt/drivers/buses/bus_set.hpp"
#include "stiffrt/drivers/joint_map/joint_bus_map.hpp"
#include "stiffrt/drivers/joint_map/joint_map_config.hpp"

using namespace stiffrt::drivers;

namespace {

std::string damiao_map(int joints, bool fd, const std::string& uri = "loopback:fd_budget") {
  std::string y = "tick_rate_hz: 1000\nbuses:\n  - {name: arm, uri: '" + uri + "', bitrate_bps: 1000000";
  if (fd) y += ", data_bitrate_bps: 5000000";
  y += "}\njoints:\n";
  for (int j = 0; j < joints; ++j) {
    y += "  - {name: j";
    y += std::to_string(j + 1);
    y += ", bus: arm, protocol: damiao, motor: DM4310, drive_id: ";
    y += std::to_string(j + 1);
    y += ", reply_id: ";
    y += std::to_string(0x11 + j);
    y += "}\n";
  }
  return y;
}

}  // namespace

// One 8-byte FD frame, 11-bit id, BRS, worked by hand:
//  nominal: SOF 1 + id 11 + RRS 1 + IDE 1 + FDF 1 + res 1 + BRS 1 = 17,
//           worst-case stuff bits in those 17: (17 - 1) / 4 = 4,
//           ACK 1 + ACK delimiter 1 + EOF 7 + IFS 3 = 12  -> 33 bits;
//  data:    ESI 1 + DLC 4 + 64 data bits = 69,
//           dynamic stuffing over SOF..data (17 + 5 + 64 = 86 bits): (86 - 1) / 4 = 21,
//           of which 4 already counted at the nominal rate -> 17,
//           stuff count 4 + CRC-17 17 + fixed stuff bits 6 (1 + 21 / 4) + CRC delimiter 1 = 28
//           -> 69 + 17 + 28 = 114 bits.
// At 1 Mbit/s nominal and 5 Mbit/s data: 33 + 114 / 5 = 55.8 bit-times.
TEST(FdBudget, EightByteFrameByHand) {
  const FdFrameBits b = worst_case_fd_frame_bits(8, false, true);
  EXPECT_EQ(b.nominal_bits, 33u);
  EXPECT_EQ(b.data_bits, 114u);
  EXPECT_DOUBLE_EQ(frame_bit_times({8, false, true, true}, 1'000'000, 5'000'000), 33.0 + 114.0 / 5.0);
  // Without BRS the whole FD frame goes at the nominal rate: 147 bits,
  // longer than the classical frame's 135.
  const FdFrameBits slow = worst_case_fd_frame_bits(8, false, false);
  EXPECT_EQ(slow.nominal_bits, 147u);
  EXPECT_EQ(slow.data_bits, 0u);
  EXPECT_DOUBLE_EQ(frame_bit_times({8, false, false, false}, 1'000'000, 0), 135.0);
  // An FD frame on a bus without a faster data phase has nothing to switch to.
  EXPECT_DOUBLE_EQ(frame_bit_times({8, false, true, true}, 1'000'000, 1'000'000), 147.0);
}

// 64 bytes, 29-bit id: CRC-21 and its 7 fixed stuff bits.
//  nominal: SOF 1 + 11 + SRR 1 + IDE 1 + 18 + RRS 1 + FDF 1 + res 1 + BRS 1 = 36,
//           stuff (36 - 1) / 4 = 8, tail 12 -> 56;
//  data:    1 + 4 + 512 = 517, dynamic stuffing over 36 + 5 + 512 = 553 bits:
//           (553 - 1) / 4 = 138, minus 8 -> 130; 4 + 21 + 7 + 1 = 33 -> 680.
TEST(FdBudget, SixtyFourByteExtendedFrameByHand) {
  const FdFrameBits b = worst_case_fd_frame_bits(64, true, true);
  EXPECT_EQ(b.nominal_bits, 56u);
  EXPECT_EQ(b.data_bits, 680u);
  // 20 bytes is the first length with CRC-21: 7 fixed stuff bits instead of 6, 4 more CRC bits.
  const FdFrameBits b16 = worst_case_fd_frame_bits(16, false, true), b20 = worst_case_fd_frame_bits(20, false, true);
  // data bits: 5 + 8n + ((22 + 8n - 1) / 4 - 4) + 4 + crc + fsb + 1
  EXPECT_EQ(b16.data_bits, 5u + 128u + ((22u + 128u - 1u) / 4u - 4u) + 4u + 17u + 6u + 1u);
  EXPECT_EQ(b20.data_bits, 5u + 160u + ((22u + 160u - 1u) / 4u - 4u) + 4u + 21u + 7u + 1u);
}

// Eight Damiao joints (command + reply, 8 bytes each) at 1 kHz:
//  classical: 2 x 135 = 270 bit-times a joint, 2160 of 1000: refused; 3 fit (2 with headroom);
//  CAN FD 1 / 5 Mbit/s BRS: 2 x 55.8 = 111.6 a joint, 892.8 of 1000 (89.3 %): over 75 %,
//  a warning, accepted; 8 fit (6 with headroom).
TEST(FdBudget, EightDamiaoJointsRefusedClassicalAcceptedFd) {
  const BudgetReport classical = check_bus_budget(parse_joint_map(damiao_map(8, false), "c.yaml"));
  ASSERT_EQ(classical.buses.size(), 1u);
  EXPECT_TRUE(classical.refused());
  EXPECT_EQ(classical.buses[0].bits_per_tick, 2160u);
  EXPECT_EQ(classical.buses[0].joints_fit, 3u);
  EXPECT_EQ(classical.buses[0].joints_fit_headroom, 2u);
  EXPECT_THROW(JointBusMap(parse_joint_map(damiao_map(8, false), "c.yaml")), std::runtime_error);

  const BudgetReport fd = check_bus_budget(parse_joint_map(damiao_map(8, true), "c.yaml"));
  EXPECT_FALSE(fd.refused());
  EXPECT_EQ(fd.buses[0].verdict, BudgetVerdict::kWarn);
  EXPECT_NEAR(fd.buses[0].bit_times_per_tick, 8 * 2 * (33.0 + 114.0 / 5.0), 1e-9);
  EXPECT_EQ(fd.buses[0].bits_per_tick, 893u);
  EXPECT_EQ(fd.buses[0].joints_fit, 8u);
  EXPECT_EQ(fd.buses[0].joints_fit_headroom, 6u);
  EXPECT_NE(fd.buses[0].message.find("CAN FD data phase at 5000000 bit/s"), std::string::npos);
  EXPECT_NO_THROW(JointBusMap(parse_joint_map(damiao_map(8, true), "c.yaml")));
}

// data_bitrate_bps on a bus opened without FD is refused at open, naming it.
TEST(FdBudget, FdMapNeedsAnFdBus) {
  const JointMapConfig c = parse_joint_map(damiao_map(2, true, "udp://127.0.0.1:0?remote=127.0.0.1:9&fd=0"), "c.yaml");
  try {
    (void)BusSet::open(c);
    FAIL() << "expected BusOpenError";
  } catch (const BusOpenError& e) {
    EXPECT_NE(std::string(e.what()).find("data_bitrate_bps 5000000 asks for CAN FD"), std::string::npos) << e.what();
  }
}
