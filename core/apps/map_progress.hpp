#pragma once
// What `stiffrt-analyze map` does while it runs: a progress line on stderr
// (points done of the total, the rate in points/s, the time left) when
// stderr is a terminal or --progress asks for it, and the clean stop on
// SIGINT (Ctrl-C) and SIGTERM: the handler only sets the flag the workers
// read before each point, so they finish the point they are on and stop.
// A second signal of the same kind ends the process at once (the default
// action is restored by the first).
//
// Test hook: with STIFFRT_MAP_TEST_STOP_AFTER=k (or k,TERM) in the
// environment, the run raises SIGINT (SIGTERM) itself once k points are
// done, so the stop path is tested through the real handler at a known
// point, without timing.
#include <atomic>
#include <chrono>
#include <cstddef>
#include <csignal>

namespace stiffrt::core::cli {

// Installs the SIGINT/SIGTERM handlers for its lifetime (one at a time).
class MapStopSignals {
 public:
  MapStopSignals();
  ~MapStopSignals();
  MapStopSignals(const MapStopSignals&) = delete;
  MapStopSignals& operator=(const MapStopSignals&) = delete;
  const std::atomic<bool>* flag() const;
  bool stopped() const;

 private:
  struct sigaction old_int_{}, old_term_{};
};

class MapProgress {
 public:
  // force: print even when stderr is not a terminal (--progress).
  MapProgress(std::size_t total, bool force);
  // After each finished point (called under the map's lock).
  void operator()(std::size_t done);
  // Ends the progress line (a terminal's line is rewritten in place).
  void finish();
  // Points per second so far (for the summary line).
  double rate() const;

 private:
  void print(std::size_t done, bool last);
  std::size_t total_;
  bool enabled_, terminal_;
  std::size_t stop_after_ = 0;  // the test hook; 0: none
  int stop_signal_ = SIGINT;
  std::size_t done_ = 0;
  std::chrono::steady_clock::time_point start_, last_print_;
};

}  // namespace stiffrt::core::cli
