// Progress and the clean stop of `stiffrt-analyze map` (map_progress.hpp).
#include "map_progress.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include "stiffrt/common/strict_number.hpp"

namespace stiffrt::core::cli {
namespace {

std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler stores into it");

extern "C" void on_stop_signal(int) { g_stop.store(true); }

// Redrawn at most this often (a terminal line; lines into a log when forced).
constexpr double kTerminalPeriod_s = 0.2;
constexpr double kLinePeriod_s = 1.0;

}  // namespace

MapStopSignals::MapStopSignals() {
  g_stop.store(false);
  struct sigaction sa{};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  // SA_RESETHAND: a second Ctrl-C finds the default action and ends the
  // process at once (for a user who does not want to wait for the point).
  sa.sa_flags = SA_RESTART | SA_RESETHAND;
  ::sigaction(SIGINT, &sa, &old_int_);
  ::sigaction(SIGTERM, &sa, &old_term_);
}

MapStopSignals::~MapStopSignals() {
  ::sigaction(SIGINT, &old_int_, nullptr);
  ::sigaction(SIGTERM, &old_term_, nullptr);
}

const std::atomic<bool>* MapStopSignals::flag() const { return &g_stop; }
bool MapStopSignals::stopped() const { return g_stop.load(); }

MapProgress::MapProgress(std::size_t total, bool force)
    : total_(total), terminal_(::isatty(2) == 1), start_(std::chrono::steady_clock::now()), last_print_(start_) {
  enabled_ = terminal_ || force;
  if (const char* hook = std::getenv("STIFFRT_MAP_TEST_STOP_AFTER")) {
    std::string text(hook);
    if (const std::size_t comma = text.find(','); comma != std::string::npos) {
      if (text.substr(comma + 1) == "TERM") stop_signal_ = SIGTERM;
      text.resize(comma);
    }
    const std::optional<std::int64_t> k = common::parse_decimal_integer(text);
    if (k && *k > 0) stop_after_ = static_cast<std::size_t>(*k);
  }
}

double MapProgress::rate() const {
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  return s > 0 ? static_cast<double>(done_) / s : 0.0;
}

void MapProgress::operator()(std::size_t done) {
  done_ = done;
  if (stop_after_ != 0 && done == stop_after_) std::raise(stop_signal_);
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_print_).count();
  if (done != total_ && since < (terminal_ ? kTerminalPeriod_s : kLinePeriod_s)) return;
  last_print_ = now;
  print(done, done == total_);
}

void MapProgress::print(std::size_t done, bool last) {
  const double r = rate();
  char left[32] = "?";
  if (r > 0) {
    const double s = static_cast<double>(total_ - done) / r;
    std::snprintf(left, sizeof left, "%.0f:%02.0f", std::floor(s / 60), std::fmod(std::floor(s), 60.0));
  }
  const double pct = total_ ? 100.0 * static_cast<double>(done) / static_cast<double>(total_) : 100.0;
  std::fprintf(stderr, "%smap: %zu/%zu points (%.1f %%), %.1f points/s, %s left%s", terminal_ ? "\r" : "", done,
               total_, pct, r, left, terminal_ && !last ? "\033[K" : "\n");
  std::fflush(stderr);
}

void MapProgress::finish() {
  if (enabled_ && terminal_ && done_ != total_) std::fputs("\n", stderr);
}

}  // namespace stiffrt::core::cli
