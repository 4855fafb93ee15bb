#include "trajectory_csv.hpp"

#include <algorithm>
#include <sstream>
#include <iomanip>
#include <stdexcept>

namespace stiffrt::firmware_rt::app {

TrajectoryCsv::TrajectoryCsv(int n, std::uint64_t max_ticks, std::uint64_t every_ticks)
    : n_(n), every_(std::max<std::uint64_t>(every_ticks, 1)), capacity_(static_cast<std::size_t>(max_ticks / every_ + 2)) {
  t_s_.resize(capacity_);
  mode_.resize(capacity_);
  q_.resize(capacity_ * static_cast<std::size_t>(n_));
}

void TrajectoryCsv::after_tick(std::uint64_t tick, double t_s, Mode mode, std::span<const double> q_rad) noexcept {
  if (tick % every_ != 0) return;
  if (rows_ == capacity_) {
    ++dropped_;
    return;
  }
  t_s_[rows_] = t_s;
  mode_[rows_] = mode;
  const std::size_t k = std::min<std::size_t>(q_rad.size(), static_cast<std::size_t>(n_));
  std::copy_n(q_rad.begin(), k, q_.begin() + static_cast<std::ptrdiff_t>(rows_ * static_cast<std::size_t>(n_)));
  ++rows_;
}

std::string TrajectoryCsv::csv() const {
  std::ostringstream f;
  f << "t_s,mode";
  for (int j = 1; j <= n_; ++j) f << ",q" << j << "_rad";
  f << "\n" << std::setprecision(12);
  for (std::size_t r = 0; r < rows_; ++r) {
    f << t_s_[r] << "," << to_string(mode_[r]);
    for (int j = 0; j < n_; ++j) f << "," << q_[r * static_cast<std::size_t>(n_) + static_cast<std::size_t>(j)];
    f << "\n";
  }
  return f.str();
}

}  // namespace stiffrt::firmware_rt::app
