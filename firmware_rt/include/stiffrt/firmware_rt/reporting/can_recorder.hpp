#pragma once
// --record-can: every frame the loop sends and receives, written in candump
// log format (`(secs.usecs) IFACE ID#DATA T|R`, readable by canplayer and
// `stiffrt-can decode`) by a non-RT thread. The RT side only copies frames
// into a fixed-capacity SPSC ring; when the writer falls behind, frames are
// dropped and counted, never waited for. The writer writes whole lines with
// write(2) (no stdio buffer), so a crash loses at most the frames still
// queued, never a line already written. The interface name of a frame is its
// bus's name in the joint map; timestamps are the loop's clock at the tick.
//
// Whatever the output does, the stop is bounded: the file is opened
// non-blocking (a FIFO without a reader is refused at start-up, not waited
// for), the writer waits for a stalled reader in short polls, and stop()
// gives it kCanRecordStopLimitMs to write what is queued, then drops the rest
// and counts it (dropped(), stop_dropped()). Lines go out in pieces of whole
// lines that a pipe takes atomically; a regular file that fills up (ENOSPC,
// EFBIG) is cut back to its last whole line, so written() is exactly the
// number of lines in the file.
#include "stiffrt/error.hpp"
#include <atomic>
#include <cstdint>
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
// After the loop stopped, the writer may take this long to write what is queued.
inline constexpr int kCanRecordStopLimitMs = 2000;

class CanRecorder {
 public:
  // Opens (truncates) path without blocking; throws CanRecordError naming it
  // when it cannot (a directory, no permission, a FIFO with no reader).
  // bus_names[b] is the interface written for frames of bus b.
  CanRecorder(const std::string& path, std::vector<std::string> bus_names);
  ~CanRecorder();
  CanRecorder(const CanRecorder&) = delete;
  CanRecorder& operator=(const CanRecorder&) = delete;

  // RT side: copy frames into the ring, stamped with time_ns. Never waits.
  void record(std::span<const drivers::CanFrame> frames, drivers::Direction direction,
              std::int64_t time_ns) noexcept;

  // Writes what is in the ring now, waiting at most stall_limit_ms for a
  // reader to take bytes; returns the number of lines written.
  std::size_t drain_once(int stall_limit_ms = 0);
  void start();  // writer thread: drain, sleep ~2 ms when idle
  void stop();   // final drain (bounded by kCanRecordStopLimitMs), join

  // Frames never written: the ring was full, or still queued at the stop.
  std::uint64_t dropped() const noexcept { return ring_->dropped() + stop_dropped(); }
  std::uint64_t stop_dropped() const noexcept { return stop_dropped_.load(std::memory_order_relaxed); }
  std::uint64_t written() const noexcept { return written_.load(std::memory_order_relaxed); }
  std::uint64_t write_errors() const noexcept { return write_errors_.load(std::memory_order_relaxed); }
  const std::string& path() const noexcept { return path_; }

 private:
  void format_queued();
  std::size_t write_pending(int stall_limit_ms);
  void final_drain();

  std::string path_;
  std::vector<std::string> bus_names_;
  int fd_ = -1;
  bool regular_file_ = false;
  std::uint64_t file_bytes_ = 0;   // regular file: bytes of whole lines in it
  std::vector<char> pending_;      // formatted lines not yet taken by the file (writer thread)
  std::size_t pending_bytes_ = 0;
  std::unique_ptr<SpscRing<RecordedFrame, kCanRecordRingCapacity>> ring_;
  std::atomic<std::uint64_t> written_{0}, write_errors_{0}, stop_dropped_{0};
  std::atomic<bool> running_{false};
  bool stopped_ = false;
  std::thread thread_;
};

}  // namespace stiffrt::firmware_rt
