#pragma once
// The loop's time source, injectable so a run can be real time (deployment)
// or lockstep virtual time (tests, replay: bit-for-bit reproducible).
// Times are nanoseconds on CLOCK_MONOTONIC (real) or since the virtual epoch.
#include <cstdint>

namespace stiffrt::firmware_rt {

class Clock {
 public:
  virtual ~Clock() = default;
  virtual std::int64_t now_ns() noexcept = 0;
  // Blocks until now_ns() >= deadline_ns (absolute). Returns at once when the
  // deadline has passed. The only blocking call the RT thread makes.
  virtual void wait_until_ns(std::int64_t deadline_ns) noexcept = 0;
  virtual bool is_virtual() const noexcept = 0;
};

// CLOCK_MONOTONIC with clock_nanosleep(TIMER_ABSTIME): absolute deadlines do
// not accumulate drift, and an interrupted sleep (EINTR) is resumed.
class MonotonicClock final : public Clock {
 public:
  std::int64_t now_ns() noexcept override;
  void wait_until_ns(std::int64_t deadline_ns) noexcept override;
  bool is_virtual() const noexcept override { return false; }
};

// Lockstep virtual time. wait_until_ns jumps straight to the deadline (never
// backwards); time moves only through waits and advance_ns, so the sequence of
// times a loop observes depends only on its own calls.
class VirtualClock final : public Clock {
 public:
  explicit VirtualClock(std::int64_t start_ns = 0) noexcept : now_ns_(start_ns) {}
  std::int64_t now_ns() noexcept override { return now_ns_; }
  void wait_until_ns(std::int64_t deadline_ns) noexcept override {
    if (deadline_ns > now_ns_) now_ns_ = deadline_ns;
  }
  bool is_virtual() const noexcept override { return true; }
  // Lets a test or the simulator model time spent computing (>= 0).
  void advance_ns(std::int64_t dt_ns) noexcept {
    if (dt_ns > 0) now_ns_ += dt_ns;
  }

 private:
  std::int64_t now_ns_;
};

// Absolute-deadline schedule at a fixed period on top of any Clock. Each
// wait_next() sleeps to the next deadline; when a tick overran past later
// deadlines, those are counted as missed and the schedule re-phases to the
// first deadline still in the future (it never tries to "catch up" with a
// burst of zero-length ticks, and never silently skips).
class PeriodicSchedule {
 public:
  struct Wake {
    std::int64_t deadline_ns;       // the deadline this tick belongs to
    std::int64_t woke_ns;           // when wait returned
    std::uint64_t skipped_deadlines;  // deadlines that passed unserved before this one
  };

  // period_ns > 0. The first deadline is start_ns + period_ns.
  PeriodicSchedule(Clock& clock, std::int64_t period_ns, std::int64_t start_ns) noexcept
      : clock_(clock), period_ns_(period_ns), next_deadline_ns_(start_ns + period_ns) {}

  Wake wait_next() noexcept;
  std::int64_t period_ns() const noexcept { return period_ns_; }
  std::int64_t next_deadline_ns() const noexcept { return next_deadline_ns_; }

 private:
  Clock& clock_;
  std::int64_t period_ns_;
  std::int64_t next_deadline_ns_;
};

}  // namespace stiffrt::firmware_rt
