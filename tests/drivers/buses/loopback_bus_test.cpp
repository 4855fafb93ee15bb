// Loopback bus: delivery semantics, fixed capacity, seeded fault injection
// with explicit ticks, and no allocation in send/receive/advance_tick.
#include <gtest/gtest.h>

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "stiffrt/drivers/buses/loopback_bus.hpp"

using namespace stiffrt::drivers;

namespace {
CanFrame frame(std::uint32_t id, std::uint8_t first = 0) {
  CanFrame f;
  f.id = id;
  f.len = 8;
  for (std::size_t i = 0; i < 8; ++i) f.data[i] = static_cast<std::uint8_t>(first + i);
  return f;
}

std::vector<CanFrame> drain(CanBus& bus) {
  std::vector<CanFrame> all;
  std::array<CanFrame, 16> buf;
  while (const std::size_t n = bus.receive(buf)) all.insert(all.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
  return all;
}

// A network of two nodes, a sending and b receiving, with `faults`
// injected when given (a network without set_faults is the fault-free one).
struct TwoNodes {
  std::shared_ptr<LoopbackNetwork> net;
  std::unique_ptr<LoopbackBus> a, b;
};
TwoNodes two_nodes(const std::string& name, std::optional<LoopbackFaults> faults = std::nullopt,
                   LoopbackOptions options = {}) {
  TwoNodes n{LoopbackNetwork::create(name, options), nullptr, nullptr};
  n.a = n.net->open_node();
  n.b = n.net->open_node();
  if (faults) n.net->set_faults(*faults);
  return n;
}
}  // namespace

TEST(LoopbackBus, EveryOtherNodeReceivesASentFrameButNotTheSender) {
  auto [net, a, b] = two_nodes("t1");
  auto c = net->open_node();
  c->set_bus_index(2);
  ASSERT_EQ(a->send(frame(0x10, 1)), SendStatus::kOk);
  EXPECT_TRUE(drain(*a).empty());
  const auto rb = drain(*b);
  const auto rc = drain(*c);
  ASSERT_EQ(rb.size(), 1u);
  ASSERT_EQ(rc.size(), 1u);
  EXPECT_TRUE(same_on_wire(rb[0], frame(0x10, 1)));
  EXPECT_EQ(rc[0].bus, 2);
  EXPECT_EQ(a->stats().frames_out, 1u);
  EXPECT_EQ(b->stats().frames_in, 1u);
}

TEST(LoopbackBus, FramesArriveInOrderAndBatchReceiveRespectsTheSpan) {
  auto [net, a, b] = two_nodes("t2");
  for (std::uint32_t k = 0; k < 10; ++k) a->send(frame(k));
  std::array<CanFrame, 4> buf;
  EXPECT_EQ(b->receive(buf), 4u);
  EXPECT_EQ(buf[0].id, 0u);
  EXPECT_EQ(buf[3].id, 3u);
  EXPECT_EQ(b->receive(buf), 4u);
  EXPECT_EQ(buf[0].id, 4u);
  EXPECT_EQ(b->receive(buf), 2u);
  EXPECT_EQ(buf[1].id, 9u);
  EXPECT_EQ(b->receive(buf), 0u);
}

TEST(LoopbackBus, AFullReceiveRingCountsOverflowAndKeepsTheOldestFrames) {
  auto [net, a, b] = two_nodes("t3", std::nullopt, LoopbackOptions{.rx_capacity = 4});
  for (std::uint32_t k = 0; k < 6; ++k) a->send(frame(k));
  EXPECT_EQ(b->stats().rx_overflow, 2u);
  const auto got = drain(*b);
  ASSERT_EQ(got.size(), 4u);
  EXPECT_EQ(got.back().id, 3u);
}

TEST(LoopbackBus, InvalidFramesAreRefusedAndCounted) {
  auto [net, a, b] = two_nodes("t4");
  CanFrame f = frame(0x800);  // 12-bit id on a standard frame
  EXPECT_EQ(a->send(f), SendStatus::kInvalid);
  f = frame(1);
  f.len = 9;
  EXPECT_EQ(a->send(f), SendStatus::kInvalid);
  EXPECT_EQ(a->stats().tx_invalid, 2u);
  EXPECT_TRUE(drain(*b).empty());
}

TEST(LoopbackBus, TooManyNodesIsAStartUpError) {
  auto [net, a, b] = two_nodes("t5", std::nullopt, LoopbackOptions{.max_nodes = 2});
  EXPECT_THROW(net->open_node(), std::runtime_error);
  b.reset();  // a slot frees when a node closes
  EXPECT_NO_THROW(net->open_node());
}

TEST(LoopbackBus, SameNameGivesTheSameNetwork) {
  auto n1 = loopback_network("shared-name-test");
  auto n2 = loopback_network("shared-name-test");
  EXPECT_EQ(n1.get(), n2.get());
  EXPECT_NE(loopback_network("another-name").get(), n1.get());
}

TEST(LoopbackFaults, DropEverythingDeliversNothing) {
  auto [net, a, b] = two_nodes("f1", LoopbackFaults{.drop_probability = 1.0});
  for (int k = 0; k < 5; ++k) a->send(frame(1));
  EXPECT_TRUE(drain(*b).empty());
  EXPECT_EQ(net->fault_stats().dropped, 5u);
}

TEST(LoopbackFaults, DelayHoldsAFrameExactlyNTicks) {
  auto [net, a, b] = two_nodes("f2", LoopbackFaults{.delay_probability = 1.0, .delay_ticks = 3});
  a->send(frame(7));
  for (int t = 0; t < 2; ++t) {
    EXPECT_TRUE(drain(*b).empty()) << "tick " << net->tick();
    net->advance_tick();
  }
  EXPECT_TRUE(drain(*b).empty());
  net->advance_tick();  // tick 3: due
  const auto got = drain(*b);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].id, 7u);
  EXPECT_EQ(got[0].timestamp_ns, 3 * 1'000'000);  // stamped with the virtual arrival time
}

TEST(LoopbackFaults, CorruptChangesExactlyOneByte) {
  auto [net, a, b] = two_nodes("f3", LoopbackFaults{.corrupt_probability = 1.0, .seed = 99});
  for (int k = 0; k < 50; ++k) {
    a->send(frame(1, static_cast<std::uint8_t>(k)));
    const auto got = drain(*b);
    ASSERT_EQ(got.size(), 1u);
    int changed = 0;
    for (std::size_t i = 0; i < 8; ++i) changed += got[0].data[i] != frame(1, static_cast<std::uint8_t>(k)).data[i];
    EXPECT_EQ(changed, 1);
  }
}

TEST(LoopbackFaults, DuplicateDeliversTwice) {
  auto [net, a, b] = two_nodes("f4", LoopbackFaults{.duplicate_probability = 1.0});
  a->send(frame(3));
  EXPECT_EQ(drain(*b).size(), 2u);
}

// Same seed -> same faults; a different seed -> a different pattern; the
// observed drop rate is near the configured probability.
TEST(LoopbackFaults, SeededFaultsAreDeterministic) {
  auto run = [](std::uint64_t seed) {
    auto [net, a, b] = two_nodes("det", LoopbackFaults{.drop_probability = 0.3, .duplicate_probability = 0.1, .seed = seed});
    std::vector<std::uint32_t> ids;
    for (std::uint32_t k = 0; k < 1000; ++k) {
      a->send(frame(k & 0x7FF));
      for (const auto& g : drain(*b)) ids.push_back(g.id);
    }
    return std::make_pair(ids, net->fault_stats().dropped);
  };
  const auto r1 = run(5), r2 = run(5), r3 = run(6);
  EXPECT_EQ(r1.first, r2.first);
  EXPECT_NE(r1.first, r3.first);
  EXPECT_NEAR(static_cast<double>(r1.second) / 1000.0, 0.3, 0.05);
}

TEST(LoopbackBus, SendReceiveAndTicksDoNotAllocate) {
  auto [net, a, b] = two_nodes("alloc", LoopbackFaults{.duplicate_probability = 0.1, .corrupt_probability = 0.1,
                                                        .delay_probability = 0.5, .delay_ticks = 2});
  std::array<CanFrame, 32> buf;
  stiffrt::test::AllocationCounter counter;
  for (int t = 0; t < 200; ++t) {
    for (std::uint32_t k = 0; k < 14; ++k) a->send(frame(k));
    b->receive(buf);
    net->advance_tick();
  }
  EXPECT_EQ(counter.count(), 0u);
}

TEST(LoopbackBus, InjectedErrorFramesReachEveryNodeAndSetTheBusState) {
  auto [net, a, b] = two_nodes("inject");
  CanFrame bus_off;
  bus_off.error = true;
  bus_off.id = 0x040;  // CAN_ERR_BUSOFF
  bus_off.len = 8;
  net->inject(bus_off);
  const auto ra = drain(*a);
  const auto rb = drain(*b);
  ASSERT_EQ(ra.size(), 1u);
  ASSERT_EQ(rb.size(), 1u);
  EXPECT_TRUE(ra[0].error);
  EXPECT_EQ(a->stats().state, BusState::kBusOff);
  EXPECT_EQ(b->stats().error_frames, 1u);
  EXPECT_EQ(b->stats().frames_in, 0u);
  // Nodes themselves cannot send error frames.
  EXPECT_EQ(a->send(bus_off), SendStatus::kInvalid);
}
