#pragma once
// Fixed-capacity lock-free single-producer / single-consumer ring.
//
// One thread calls try_push, one other thread calls try_pop; neither ever
// waits. When the ring is full try_push drops the item and counts it, so the
// real-time producer never blocks on a slow consumer (docs/architecture.md, RT rules).
//
// Indices are free-running 64-bit counters (they never wrap in practice) kept
// on separate cache lines so the producer and the consumer do not false-share.
// The producer publishes an item with a release store of head_; the consumer
// sees it with an acquire load, and hands the slot back the same way on tail_.
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace stiffrt::firmware_rt {

inline constexpr std::size_t kCacheLineBytes = 64;

template <typename T, std::size_t Capacity>
class SpscRing {
  static_assert(Capacity >= 2 && (Capacity & (Capacity - 1)) == 0,
                "SpscRing capacity must be a power of two");
  static_assert(std::is_trivially_copyable_v<T>,
                "SpscRing items are copied by value on the RT path; keep them trivially copyable");

 public:
  static constexpr std::size_t kCapacity = Capacity;

  SpscRing() = default;
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  // Producer side. Returns false (and counts a drop) when the ring is full.
  bool try_push(const T& item) noexcept {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (head - cached_tail_ >= Capacity) {
      cached_tail_ = tail_.load(std::memory_order_acquire);
      if (head - cached_tail_ >= Capacity) {
        dropped_.fetch_add(1, std::memory_order_relaxed);
        return false;
      }
    }
    slots_[head & kMask] = item;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  // Consumer side. Returns false when the ring is empty; `out` is untouched then.
  bool try_pop(T& out) noexcept {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == cached_head_) {
      cached_head_ = head_.load(std::memory_order_acquire);
      if (tail == cached_head_) return false;
    }
    out = slots_[tail & kMask];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  // Items pushed and not yet popped; exact only when both sides are quiet.
  std::size_t size_approx() const noexcept {
    const std::uint64_t head = head_.load(std::memory_order_acquire);
    const std::uint64_t tail = tail_.load(std::memory_order_acquire);
    return static_cast<std::size_t>(head - tail);
  }

  // Items refused by try_push because the ring was full (readable from any thread).
  std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }
  // Items accepted by try_push so far.
  std::uint64_t pushed() const noexcept { return head_.load(std::memory_order_acquire); }

 private:
  static constexpr std::uint64_t kMask = Capacity - 1;

  // Producer-owned line: its index, its cached view of the consumer, drop count.
  alignas(kCacheLineBytes) std::atomic<std::uint64_t> head_{0};
  std::uint64_t cached_tail_{0};
  std::atomic<std::uint64_t> dropped_{0};
  // Consumer-owned line.
  alignas(kCacheLineBytes) std::atomic<std::uint64_t> tail_{0};
  std::uint64_t cached_head_{0};
  alignas(kCacheLineBytes) std::array<T, Capacity> slots_{};
};

}  // namespace stiffrt::firmware_rt
