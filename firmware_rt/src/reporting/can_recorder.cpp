#include "stiffrt/firmware_rt/reporting/can_recorder.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>

#include "stiffrt/common/fd_write.hpp"

namespace stiffrt::firmware_rt {
namespace {

// Formatted lines held for the file: enough for a burst, small enough that a
// stalled reader costs little memory (the ring holds the rest).
constexpr std::size_t kPendingBytes = 64 * 1024;
// The writer thread waits for a stalled reader in polls this long, so that
// stop() is seen soon.
constexpr int kWriterPollMs = 20;

std::size_t count_lines(const char* data, std::size_t n) { return static_cast<std::size_t>(std::count(data, data + n, '\n')); }

}  // namespace

CanRecorder::CanRecorder(const std::string& path, std::vector<std::string> bus_names)
    : path_(path),
      bus_names_(std::move(bus_names)),
      pending_(kPendingBytes),
      ring_(std::make_unique<SpscRing<RecordedFrame, kCanRecordRingCapacity>>()) {
  struct stat st {};
  const bool exists = ::stat(path.c_str(), &st) == 0;
  if (exists && S_ISDIR(st.st_mode)) throw CanRecordError("--record-can " + path + ": is a directory");
  int flags = O_WRONLY | O_CLOEXEC | O_NONBLOCK;
  if (!exists || S_ISREG(st.st_mode)) flags |= O_CREAT | O_TRUNC;
  fd_ = ::open(path.c_str(), flags, 0666);
  if (fd_ < 0 && errno == ENXIO) {
    throw CanRecordError("--record-can " + path + ": a FIFO with no reader (start the reader first, e.g. `cat " + path +
                         " > FILE`)");
  }
  if (fd_ < 0) throw CanRecordError("--record-can " + path + ": cannot open for writing: " + std::strerror(errno));
  regular_file_ = ::fstat(fd_, &st) == 0 && S_ISREG(st.st_mode);
}

CanRecorder::~CanRecorder() {
  stop();
  if (fd_ >= 0) ::close(fd_);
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

// Ring -> pending_, while a whole line still fits.
void CanRecorder::format_queued() {
  RecordedFrame r;
  while (pending_.size() - pending_bytes_ > drivers::kMaxCandumpLine + 1 && ring_->try_pop(r)) {
    const std::string_view iface =
        r.frame.bus < bus_names_.size() ? std::string_view(bus_names_[r.frame.bus]) : std::string_view("can?");
    const std::size_t len = drivers::format_candump_line(
        r.frame, iface, r.direction, std::span<char>(pending_.data() + pending_bytes_, drivers::kMaxCandumpLine));
    if (len == 0) {
      write_errors_.fetch_add(1, std::memory_order_relaxed);
      continue;
    }
    pending_[pending_bytes_ + len] = '\n';
    pending_bytes_ += len + 1;
  }
}

// pending_ -> the file. A stall keeps the rest for the next call; a write
// error loses the pending lines (counted) and cuts a regular file back to its
// last whole line.
std::size_t CanRecorder::write_pending(int stall_limit_ms) {
  if (pending_bytes_ == 0) return 0;
  const common::FdWriteResult w =
      common::write_fd(fd_, std::span<const char>(pending_.data(), pending_bytes_), stall_limit_ms);
  std::size_t taken = w.written;
  if (w.error != 0) {
    // Keep only whole lines of what went in; a torn last line is cut off.
    const char* begin = pending_.data();
    const char* last_nl = begin + taken;
    while (last_nl > begin && last_nl[-1] != '\n') --last_nl;
    const auto whole = static_cast<std::size_t>(last_nl - begin);
    if (whole != taken && regular_file_) {
      const auto keep = static_cast<off_t>(file_bytes_ + whole);
      if (::ftruncate(fd_, keep) != 0 || ::lseek(fd_, keep, SEEK_SET) != keep) {
        // The torn line stays; it is one more line that is not a frame.
        write_errors_.fetch_add(1, std::memory_order_relaxed);
      }
    }
    taken = whole;
  }
  const std::size_t lines = count_lines(pending_.data(), taken);
  if (regular_file_) file_bytes_ += taken;
  written_.fetch_add(lines, std::memory_order_relaxed);
  if (w.error != 0) {
    write_errors_.fetch_add(count_lines(pending_.data() + taken, pending_bytes_ - taken), std::memory_order_relaxed);
    pending_bytes_ = 0;
    return lines;
  }
  std::memmove(pending_.data(), pending_.data() + taken, pending_bytes_ - taken);
  pending_bytes_ -= taken;
  return lines;
}

std::size_t CanRecorder::drain_once(int stall_limit_ms) {
  std::size_t lines = 0;
  // A bounded number of rounds: the writer thread returns to look at stop().
  for (int round = 0; round < 16; ++round) {
    format_queued();
    const std::size_t before = pending_bytes_;
    lines += write_pending(stall_limit_ms);
    // Done when nothing is queued, or the reader took nothing this time.
    if (pending_bytes_ == 0 && ring_->size_approx() == 0) break;
    if (pending_bytes_ == before && pending_bytes_ > 0) break;
  }
  return lines;
}

void CanRecorder::start() {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this] {
    while (running_.load(std::memory_order_acquire)) {
      const std::size_t lines = drain_once(kWriterPollMs);
      if (lines == 0 && pending_bytes_ == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    final_drain();
  });
}

// What is queued gets kCanRecordStopLimitMs in all; then it is dropped and counted.
void CanRecorder::final_drain() {
  using clock = std::chrono::steady_clock;
  const auto deadline = clock::now() + std::chrono::milliseconds(kCanRecordStopLimitMs);
  while (pending_bytes_ > 0 || ring_->size_approx() > 0) {
    const auto left_ms = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - clock::now()).count();
    if (left_ms <= 0) break;
    drain_once(static_cast<int>(std::min<long long>(left_ms, kWriterPollMs)));
  }
  std::uint64_t lost = count_lines(pending_.data(), pending_bytes_);
  pending_bytes_ = 0;
  RecordedFrame r;
  while (ring_->try_pop(r)) ++lost;
  stop_dropped_.fetch_add(lost, std::memory_order_relaxed);
}

void CanRecorder::stop() {
  if (stopped_) return;
  stopped_ = true;
  if (running_.exchange(false) && thread_.joinable()) {
    thread_.join();
  } else if (fd_ >= 0) {
    final_drain();
  }
}

}  // namespace stiffrt::firmware_rt
