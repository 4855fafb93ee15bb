#include "stiffrt/firmware_rt/tick/clock.hpp"

#include <cerrno>
#include <ctime>

namespace stiffrt::firmware_rt {

namespace {
constexpr std::int64_t kNsPerS = 1'000'000'000;
}

std::int64_t MonotonicClock::now_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

void MonotonicClock::wait_until_ns(std::int64_t deadline_ns) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(deadline_ns / kNsPerS);
  ts.tv_nsec = static_cast<long>(deadline_ns % kNsPerS);
  // clock_nanosleep returns the error number directly; resume after signals.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

PeriodicSchedule::Wake PeriodicSchedule::wait_next() noexcept {
  const std::int64_t now = clock_.now_ns();
  std::uint64_t skipped = 0;
  if (now > next_deadline_ns_) {
    // Deadlines strictly before now are lost: serve the latest one that has
    // passed (so the tick is late, not skipped) and count the ones before it.
    const std::int64_t behind = (now - next_deadline_ns_) / period_ns_;
    skipped = static_cast<std::uint64_t>(behind);
    next_deadline_ns_ += behind * period_ns_;
  }
  clock_.wait_until_ns(next_deadline_ns_);
  Wake wake{next_deadline_ns_, clock_.now_ns(), skipped};
  next_deadline_ns_ += period_ns_;
  return wake;
}

}  // namespace stiffrt::firmware_rt
