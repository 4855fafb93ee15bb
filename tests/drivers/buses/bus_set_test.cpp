// BusSet: opens a joint map's buses by URI, routes frames by bus index, drains
// every bus fairly, reports open errors with the config file and bus.
#include <gtest/gtest.h>

#include <array>

#include "alloc_counter.hpp"
#include "stiffrt/drivers/buses/bus_set.hpp"
#include "stiffrt/drivers/joint_map/joint_bus_map.hpp"
#include "stiffrt/drivers/buses/loopback_bus.hpp"

using namespace stiffrt::drivers;

TEST(BusSet, OpensTheConfiguredBusesAndRoutesByBusIndex) {
  const JointMapConfig c = load_joint_map(STIFFRT_TEST_DATA_DIR "/arm7_three_buses.yaml");
  BusSet host = BusSet::open(c);
  BusSet drives = BusSet::open(c);  // the other end of the same named loopback buses
  ASSERT_EQ(host.size(), 3u);
  EXPECT_EQ(host.bus(2).bus_index(), 2);
  EXPECT_EQ(host.bus(1).name(), "loopback:arm7_b");
  JointBusMap map(c);
  std::array<double, 7> tau{};
  std::array<CanFrame, 7> tx;
  map.encode_torques(tau, tx);
  stiffrt::test::AllocationCounter counter;
  EXPECT_EQ(host.send(tx), 7u);
  std::array<CanFrame, 16> rx;
  const std::size_t n = drives.receive(rx);
  EXPECT_EQ(counter.count(), 0u);
  ASSERT_EQ(n, 7u);
  std::array<int, 3> per_bus{};
  for (std::size_t i = 0; i < n; ++i) ++per_bus[rx[i].bus];
  EXPECT_EQ(per_bus[0], 3);
  EXPECT_EQ(per_bus[1], 2);
  EXPECT_EQ(per_bus[2], 2);
  CanFrame stray;
  stray.bus = 7;
  EXPECT_EQ(host.send(std::span<const CanFrame>(&stray, 1)), 0u);
  EXPECT_EQ(host.misrouted(), 1u);
}

TEST(BusSet, EveryBusGetsItsShareOfASmallBuffer) {
  auto net0 = loopback_network("share0"), net1 = loopback_network("share1");
  auto src0 = net0->open_node(), src1 = net1->open_node();
  std::vector<std::unique_ptr<CanBus>> buses;
  buses.push_back(net0->open_node());
  buses.push_back(net1->open_node());
  BusSet set(std::move(buses));
  CanFrame f;
  f.len = 1;
  for (int k = 0; k < 10; ++k) {
    src0->send(f);
    src1->send(f);
  }
  std::array<CanFrame, 4> rx;
  ASSERT_EQ(set.receive(rx), 4u);
  int from1 = 0;
  for (const auto& g : rx) from1 += g.bus == 1;
  EXPECT_EQ(from1, 2);
}

TEST(BusSet, OpenErrorsNameTheConfigAndTheBus) {
  JointMapConfig c = parse_joint_map(
      "buses:\n  - {name: arm, uri: \"socketcan:nosuchcan3\"}\njoints:\n  - {bus: arm, drive_id: 1}\n", "rig.yaml");
  try {
    BusSet::open(c);
    FAIL();
  } catch (const BusOpenError& e) {
    EXPECT_EQ(e.failure(), BusOpenFailure::kNoInterface);
    EXPECT_NE(std::string(e.what()).find("rig.yaml: buses[0] (arm): socketcan:nosuchcan3: no network interface"),
              std::string::npos)
        << e.what();
  }
}
