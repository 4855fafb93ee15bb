#pragma once
// Fixed linear histogram of durations in microseconds. All memory is taken in
// the constructor; record() is O(1), never allocates and never fails (values
// past the last bucket land in an overflow bucket, and the exact maximum is
// kept separately).
//
// Percentiles use the nearest-rank definition (the smallest recorded value v
// such that at least p % of the samples are <= v) and are reported as the
// upper edge of the bucket that holds that sample, clamped to the exact
// maximum: the true value v satisfies  v <= percentile(p) <= v + bucket width.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace stiffrt::firmware_rt {

class TimingHistogram {
 public:
  // bucket_width_us > 0, bucket_count >= 1; throws std::invalid_argument otherwise.
  TimingHistogram(double bucket_width_us, std::size_t bucket_count);

  void record(double value_us) noexcept;  // negative values count as 0
  void reset() noexcept;

  std::uint64_t count() const noexcept { return count_; }
  // 0 when nothing was recorded. p in [0, 100].
  double percentile(double p) const noexcept;
  double max_us() const noexcept { return count_ == 0 ? 0.0 : max_us_; }
  double min_us() const noexcept { return count_ == 0 ? 0.0 : min_us_; }
  double bucket_width_us() const noexcept { return width_us_; }
  // Samples at or beyond the histogram's range (bucket_count * width).
  std::uint64_t overflow_count() const noexcept { return buckets_.back(); }

 private:
  double width_us_;
  std::vector<std::uint64_t> buckets_;  // bucket_count regular buckets + 1 overflow
  std::uint64_t count_ = 0;
  double max_us_ = 0.0;
  double min_us_ = 0.0;
};

}  // namespace stiffrt::firmware_rt
