#include "stiffrt/firmware_rt/reporting/can_recorder.hpp"

#include <array>
#include <cerrno>
#include <chrono>
#include <cstring>

namespace stiffrt::firmware_rt {

CanRecorder::CanRecorder(const std::string& path, std::vector<std::string> bus_names)
    : path_(path),
      bus_names_(std::move(bus_names)),
      ring_(std::make_unique<SpscRing<RecordedFrame, kCanRecordRingCapacity>>()) {
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) {
    throw CanRecordError("--record-can " + path + ": cannot open for writing: " + std::strerror(errno));
  }
}

CanRecorder::~CanRecorder() {
  stop();
  if (file_ != nullptr) std::fclose(file_);
}

void CanRecorder::record(std::span<const drivers::CanFrame> frames, drivers::Direction direction,
                         std::int64_t time_ns) noexcept {
  RecordedFrame r;
  r.direction = direction;
  for (const drivers::CanFrame& f : frames) {
    r.frame = f;
    r.frame.timestamp_ns = time_ns;
    ring_->try_push(r);  // full: dropped and counted by the ring
  }
}

std::size_t CanRecorder::drain_once() {
  std::array<char, drivers::kMaxCandumpLine + 1> line{};
  RecordedFrame r;
  std::size_t lines = 0;
  while (ring_->try_pop(r)) {
    const std::string_view iface =
        r.frame.bus < bus_names_.size() ? std::string_view(bus_names_[r.frame.bus]) : std::string_view("can?");
    const std::size_t len =
        drivers::format_candump_line(r.frame, iface, r.direction, std::span<char>(line.data(), drivers::kMaxCandumpLine));
    if (len == 0) {
      write_errors_.fetch_add(1, std::memory_order_relaxed);
      continue;
    }
    line[len] = '\n';
    if (std::fwrite(line.data(), 1, len + 1, file_) != len + 1) {
      write_errors_.fetch_add(1, std::memory_order_relaxed);
      continue;
    }
    ++lines;
  }
  if (lines > 0) {
    // Whole lines reach the file before the next batch: nothing written is
    // lost. A failed flush (a full disk, /dev/full) leaves the batch's lines
    // unconfirmed: they count as write errors, not as written.
    if (std::fflush(file_) != 0) {
      write_errors_.fetch_add(lines, std::memory_order_relaxed);
      std::clearerr(file_);
      return 0;
    }
    written_.fetch_add(lines, std::memory_order_relaxed);
  }
  return lines;
}

void CanRecorder::start() {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this] {
    while (running_.load(std::memory_order_acquire)) {
      if (drain_once() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  });
}

void CanRecorder::stop() {
  if (running_.exchange(false) && thread_.joinable()) thread_.join();
  if (file_ != nullptr) drain_once();
}

}  // namespace stiffrt::firmware_rt
