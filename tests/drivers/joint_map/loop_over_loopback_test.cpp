// The 1 kHz exchange end to end over loopback buses: a host with the joint
// map on three buses, a simulated drive per joint answering every frame
// (the MIT rule), and faults injected on one bus. Nothing allocates per tick;
// lost replies turn joints stale and are counted, never silently fresh.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <memory>
#include <vector>

#include "alloc_counter.hpp"
#include "stiffrt/drivers/buses/bus_uri.hpp"
#include "stiffrt/drivers/joint_map/joint_bus_map.hpp"
#include "stiffrt/drivers/buses/loopback_bus.hpp"

using namespace stiffrt::drivers;

namespace {
// A drive that holds a position and answers every command with its state,
// reporting the commanded torque back as its measured torque.
struct SimDrives {
  std::unique_ptr<LoopbackBus> node;
  const JointMapConfig* config;
  std::size_t bus;
  void step() {
    std::array<CanFrame, 32> rx;
    const std::size_t n = node->receive(rx);
    for (std::size_t i = 0; i < n; ++i) {
      for (const JointConfig& j : config->joints) {
        if (j.bus_index != bus || rx[i].id != j.drive_id) continue;
        MitCommand c;
        MitReply y;
        y.drive_id = j.drive_id;
        y.position_rad = 0.5;
        if (MitCodec::decode_command(rx[i], j.ranges, c) == DecodeStatus::kOk) y.torque_Nm = c.torque_Nm;
        CanFrame reply;
        MitCodec::encode_reply(y, j.ranges, config->buses[bus].host_id, j.reply_len, reply);
        node->send(reply);
      }
    }
  }
};

struct Rig {
  std::unique_ptr<JointBusMap> map;
  std::vector<std::shared_ptr<LoopbackNetwork>> nets;
  std::vector<std::unique_ptr<LoopbackBus>> host;
  std::vector<SimDrives> drives;

  explicit Rig(const std::string& prefix) {
    map = std::make_unique<JointBusMap>(load_joint_map(STIFFRT_TEST_DATA_DIR "/arm7_three_buses.yaml"));
    for (std::size_t b = 0; b < map->bus_count(); ++b) {
      nets.push_back(LoopbackNetwork::create(prefix + std::to_string(b)));
      host.push_back(nets[b]->open_node());
      host[b]->set_bus_index(static_cast<std::uint8_t>(b));
      drives.push_back({nets[b]->open_node(), &map->config(), b});
    }
  }

  // One tick: send commands, drives answer, receive and decode, age.
  void tick(std::uint64_t t, std::span<const double> tau) {
    std::array<CanFrame, 8> tx;
    const std::size_t n = map->encode_torques(tau, tx);
    for (std::size_t i = 0; i < n; ++i) host[tx[i].bus]->send(tx[i]);
    for (auto& d : drives) d.step();
    std::array<CanFrame, 32> rx;
    for (auto& h : host) {
      const std::size_t m = h->receive(rx);
      map->decode(std::span<const CanFrame>(rx.data(), m), t);
    }
    map->update_freshness(t);
    for (auto& net : nets) net->advance_tick();
  }
};
}  // namespace

TEST(LoopOverLoopback, SevenJointsStayFreshAndTorquesComeBack) {
  Rig rig("loop-ok-");
  const std::array<double, 7> tau = {1.0, -2.0, 3.0, 4.0, -5.0, 6.0, -7.0};
  stiffrt::test::AllocationCounter counter;
  for (std::uint64_t t = 0; t < 100; ++t) rig.tick(t, tau);
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_TRUE(rig.map->all_fresh(99));
  for (std::size_t j = 0; j < 7; ++j) {
    EXPECT_EQ(rig.map->counters(j).replies, 100u) << j;
    EXPECT_EQ(rig.map->counters(j).stale_ticks, 0u) << j;
    // Joint torque out -> drive torque -> reply -> joint torque, two quantisations.
    const auto& r = rig.map->config().joints[j].ranges;
    const double step = (r.torque_max_Nm - r.torque_min_Nm) / 4095.0 * rig.map->config().joints[j].gear_ratio;
    EXPECT_NEAR(rig.map->feedback(j).torque_Nm, tau[j], 2 * step) << j;
  }
  for (std::size_t b = 0; b < 3; ++b) {
    EXPECT_EQ(rig.map->bus_counters(b).unknown_id, 0u);
    EXPECT_EQ(rig.host[b]->stats().frames_out, b == 0 ? 300u : 200u);
  }
}

TEST(LoopOverLoopback, LostRepliesMakeJointsStaleAndAreCounted) {
  Rig rig("loop-drop-");
  const std::array<double, 7> tau{};
  for (std::uint64_t t = 0; t < 10; ++t) rig.tick(t, tau);
  ASSERT_TRUE(rig.map->all_fresh(9));
  LoopbackFaults drop_all;
  drop_all.drop_probability = 1.0;
  rig.nets[2]->set_faults(drop_all);  // bus c goes quiet
  for (std::uint64_t t = 10; t < 20; ++t) rig.tick(t, tau);
  // Joints 6 and 7 (bus c): last reply at tick 9, stale from tick 13 on.
  EXPECT_FALSE(rig.map->fresh(5, 19));
  EXPECT_FALSE(rig.map->fresh(6, 19));
  EXPECT_EQ(rig.map->counters(5).stale_ticks, 7u);  // ticks 13..19
  EXPECT_EQ(rig.map->age_ticks(6, 19), 10u);
  EXPECT_TRUE(rig.map->fresh(0, 19));
  EXPECT_FALSE(rig.map->all_fresh(19));
  rig.nets[2]->set_faults(LoopbackFaults{});
  rig.tick(20, tau);
  EXPECT_TRUE(rig.map->all_fresh(20));
}

TEST(LoopOverLoopback, DelayedDuplicatedAndCorruptedTrafficNeverCrashesOrLies) {
  Rig rig("loop-faults-");
  LoopbackFaults f;
  f.delay_probability = 0.2;
  f.delay_ticks = 2;
  f.duplicate_probability = 0.2;
  f.corrupt_probability = 0.3;
  f.seed = 17;
  for (auto& n : rig.nets) n->set_faults(f);
  const std::array<double, 7> tau = {1, 1, 1, 1, 1, 1, 1};
  stiffrt::test::AllocationCounter counter;
  for (std::uint64_t t = 0; t < 500; ++t) rig.tick(t, tau);
  EXPECT_EQ(counter.count(), 0u);
  std::uint64_t unexpected = 0, replies = 0;
  for (std::size_t b = 0; b < 3; ++b) unexpected += rig.map->bus_counters(b).unexpected_drive_id;
  for (std::size_t j = 0; j < 7; ++j) replies += rig.map->counters(j).replies;
  // Corrupting data[0] of a reply names a drive that is not there: counted.
  EXPECT_GT(unexpected, 0u);
  EXPECT_GT(replies, 7u * 400u);
  for (std::size_t j = 0; j < 7; ++j) {
    EXPECT_TRUE(std::isfinite(rig.map->feedback(j).position_rad));
    EXPECT_LE(rig.map->age_ticks(j, 499), 3u) << j;
  }
}
