#include "stiffrt/firmware_rt/tick/spsc_ring.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <thread>
#include <vector>

#include "alloc_counter.hpp"

namespace stiffrt::firmware_rt {
namespace {

// Items come out in the order they went in, and an empty ring pops nothing.
TEST(SpscRing, FifoOrderSingleThread) {
  SpscRing<int, 8> ring;
  int out = -1;
  EXPECT_FALSE(ring.try_pop(out));
  EXPECT_EQ(out, -1);
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(ring.try_push(i));
  EXPECT_EQ(ring.size_approx(), 5u);
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(ring.try_pop(out));
    EXPECT_EQ(out, i);
  }
  EXPECT_FALSE(ring.try_pop(out));
  EXPECT_EQ(ring.dropped(), 0u);
}

// A full ring refuses exactly the excess items, counts them, and keeps the old ones.
TEST(SpscRing, FullRingDropsAndCounts) {
  SpscRing<int, 4> ring;
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(ring.try_push(i));
  EXPECT_FALSE(ring.try_push(100));
  EXPECT_FALSE(ring.try_push(101));
  EXPECT_EQ(ring.dropped(), 2u);
  EXPECT_EQ(ring.pushed(), 4u);
  int out = -1;
  ASSERT_TRUE(ring.try_pop(out));
  EXPECT_EQ(out, 0);
  EXPECT_TRUE(ring.try_push(4));  // one slot free again
  for (int expected : {1, 2, 3, 4}) {
    ASSERT_TRUE(ring.try_pop(out));
    EXPECT_EQ(out, expected);
  }
  EXPECT_EQ(ring.dropped(), 2u);
}

// Indices keep working across many wrap-arounds of the slot array.
TEST(SpscRing, WrapsAroundManyTimes) {
  SpscRing<std::uint32_t, 2> ring;
  std::uint32_t out = 0;
  for (std::uint32_t i = 0; i < 10000; ++i) {
    ASSERT_TRUE(ring.try_push(i));
    ASSERT_TRUE(ring.try_pop(out));
    ASSERT_EQ(out, i);
  }
}

// Push and pop are RT-path operations: they never allocate.
TEST(SpscRing, PushPopDoNotAllocate) {
  auto ring = std::make_unique<SpscRing<double, 64>>();
  double out = 0.0;
  test::AllocationCounter counter;
  for (int i = 0; i < 1000; ++i) {
    ring->try_push(i);
    ring->try_pop(out);
  }
  EXPECT_EQ(counter.count(), 0u);
}

// The two indices sit on different cache lines (no false sharing).
TEST(SpscRing, IsCacheLineAligned) { EXPECT_GE(alignof(SpscRing<int, 4>), kCacheLineBytes); }

// Two threads: every item the producer offered either arrives, in order, or
// was counted as dropped — and nothing else arrives.
TEST(SpscRing, TwoThreadStressEveryItemArrivesInOrderOrIsCountedDropped) {
  constexpr std::uint64_t kItems = 2'000'000;
  auto ring = std::make_unique<SpscRing<std::uint64_t, 1024>>();
  std::vector<std::uint8_t> accepted(kItems, 0);
  std::atomic<bool> done{false};

  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kItems; ++i) accepted[i] = ring->try_push(i) ? 1 : 0;
    done.store(true, std::memory_order_release);
  });

  std::vector<std::uint64_t> received;
  received.reserve(kItems);
  std::uint64_t item = 0;
  for (;;) {
    if (ring->try_pop(item)) {
      received.push_back(item);
    } else if (done.load(std::memory_order_acquire)) {
      while (ring->try_pop(item)) received.push_back(item);
      break;
    }
  }
  producer.join();

  std::uint64_t accepted_count = 0;
  for (auto a : accepted) accepted_count += a;
  EXPECT_EQ(accepted_count + ring->dropped(), kItems);
  ASSERT_EQ(received.size(), accepted_count);
  // Received = exactly the accepted items, strictly increasing.
  std::size_t r = 0;
  for (std::uint64_t i = 0; i < kItems; ++i) {
    if (accepted[i]) {
      ASSERT_LT(r, received.size());
      ASSERT_EQ(received[r], i) << "at received index " << r;
      ++r;
    }
  }
}

}  // namespace
}  // namespace stiffrt::firmware_rt
