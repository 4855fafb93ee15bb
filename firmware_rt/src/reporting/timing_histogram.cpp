#include "stiffrt/firmware_rt/reporting/timing_histogram.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace stiffrt::firmware_rt {

TimingHistogram::TimingHistogram(double bucket_width_us, std::size_t bucket_count)
    : width_us_(bucket_width_us) {
  if (!(bucket_width_us > 0.0) || !std::isfinite(bucket_width_us)) {
    throw std::invalid_argument("TimingHistogram: bucket width must be a finite value > 0 us, got " +
                                std::to_string(bucket_width_us));
  }
  if (bucket_count == 0) throw std::invalid_argument("TimingHistogram: bucket_count must be >= 1");
  buckets_.assign(bucket_count + 1, 0);
}

void TimingHistogram::record(double value_us) noexcept {
  if (!(value_us > 0.0)) value_us = 0.0;  // also maps NaN to 0 rather than poisoning max
  const double index_f = std::floor(value_us / width_us_);
  const std::size_t regular = buckets_.size() - 1;
  const std::size_t index =
      index_f >= static_cast<double>(regular) ? regular : static_cast<std::size_t>(index_f);
  ++buckets_[index];
  if (count_ == 0) {
    max_us_ = min_us_ = value_us;
  } else {
    max_us_ = std::max(max_us_, value_us);
    min_us_ = std::min(min_us_, value_us);
  }
  ++count_;
}

void TimingHistogram::reset() noexcept {
  std::fill(buckets_.begin(), buckets_.end(), 0);
  count_ = 0;
  max_us_ = min_us_ = 0.0;
}

double TimingHistogram::percentile(double p) const noexcept {
  if (count_ == 0) return 0.0;
  p = std::clamp(p, 0.0, 100.0);
  // Nearest rank, 1-based: ceil(p/100 * N), at least 1.
  auto rank = static_cast<std::uint64_t>(std::ceil(p / 100.0 * static_cast<double>(count_)));
  rank = std::clamp<std::uint64_t>(rank, 1, count_);
  std::uint64_t cumulative = 0;
  for (std::size_t i = 0; i < buckets_.size(); ++i) {
    cumulative += buckets_[i];
    if (cumulative >= rank) {
      if (i + 1 == buckets_.size()) return max_us_;  // overflow: only the max is exact
      return std::min(static_cast<double>(i + 1) * width_us_, max_us_);
    }
  }
  return max_us_;
}

}  // namespace stiffrt::firmware_rt
