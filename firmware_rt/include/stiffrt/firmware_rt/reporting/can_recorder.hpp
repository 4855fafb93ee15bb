#pragma once
// --record-can: every frame the loop sends and receives, written in candump
// log format (`(secs.usecs) IFACE ID#DATA T|R`, readable by canplayer and
// `stiffrt-can decode`) by a non-RT thread. The RT side only copies frames
// into a fixed-capacity SPSC ring; when the writer falls behind, frames are
// dropped and counted, never waited for. The writer flushes after every
// batch, so a crash loses at most the frames still in the ring, never a line
// already written. The interface name of a frame is its bus's name in the
// joint map; timestamps are the loop's clock at the tick.
#include "stiffrt/error.hpp"
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "stiffrt/drivers/buses/can_frame.hpp"
#include "stiffrt/drivers/logs/candump_log.hpp"
#include "stiffrt/firmware_rt/tick/spsc_ring.hpp"

namespace stiffrt::firmware_rt {

class CanRecordError : public Error {
 public:
  explicit CanRecordError(const std::string& message, ErrorContext context = {})
      : Error(ErrorKind::kIo, message, std::move(context)) {}
};

struct RecordedFrame {
  drivers::CanFrame frame;
  drivers::Direction direction = drivers::Direction::kUnknown;
};

inline constexpr std::size_t kCanRecordRingCapacity = 16384;  // ~1 s of a 7-joint arm at 1 kHz

class CanRecorder {
 public:
  // Opens (truncates) path; throws CanRecordError naming it when it cannot.
  // bus_names[b] is the interface written for frames of bus b.
  CanRecorder(const std::string& path, std::vector<std::string> bus_names);
  ~CanRecorder();
  CanRecorder(const CanRecorder&) = delete;
  CanRecorder& operator=(const CanRecorder&) = delete;

  // RT side: copy frames into the ring, stamped with time_ns. Never waits.
  void record(std::span<const drivers::CanFrame> frames, drivers::Direction direction,
              std::int64_t time_ns) noexcept;

  // Writes what is in the ring now; returns the number of lines written.
  std::size_t drain_once();
  void start();  // writer thread: drain, sleep ~2 ms when idle
  void stop();   // final drain, flush, join

  std::uint64_t dropped() const noexcept { return ring_->dropped(); }
  std::uint64_t written() const noexcept { return written_.load(std::memory_order_relaxed); }
  std::uint64_t write_errors() const noexcept { return write_errors_.load(std::memory_order_relaxed); }
  const std::string& path() const noexcept { return path_; }

 private:
  std::string path_;
  std::vector<std::string> bus_names_;
  std::FILE* file_ = nullptr;
  std::unique_ptr<SpscRing<RecordedFrame, kCanRecordRingCapacity>> ring_;
  std::atomic<std::uint64_t> written_{0}, write_errors_{0};
  std::atomic<bool> running_{false};
  std::thread thread_;
};

}  // namespace stiffrt::firmware_rt
