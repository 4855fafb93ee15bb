#include "stiffrt/firmware_rt/safety/torque_limiter.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace stiffrt::firmware_rt {

TorqueLimiter::TorqueLimiter(std::span<const double> tau_limit_Nm, double rate_limit_Nm_s, double period_s)
    : n_(static_cast<int>(tau_limit_Nm.size())), max_step_Nm_(rate_limit_Nm_s * period_s) {
  if (tau_limit_Nm.empty() || tau_limit_Nm.size() > static_cast<std::size_t>(kMaxJoints)) {
    throw std::invalid_argument("TorqueLimiter: need 1 to " + std::to_string(kMaxJoints) + " joints, got " +
                                std::to_string(tau_limit_Nm.size()));
  }
  for (std::size_t i = 0; i < tau_limit_Nm.size(); ++i) {
    if (!(tau_limit_Nm[i] > 0.0) || !std::isfinite(tau_limit_Nm[i])) {
      throw std::invalid_argument("TorqueLimiter: torque limit of joint " + std::to_string(i + 1) +
                                  " must be finite and > 0 N·m, got " + std::to_string(tau_limit_Nm[i]));
    }
    limit_Nm_[i] = tau_limit_Nm[i];
  }
  if (!(max_step_Nm_ > 0.0) || !std::isfinite(max_step_Nm_)) {
    throw std::invalid_argument("TorqueLimiter: torque rate limit and period must be finite and > 0");
  }
}

TorqueLimitReport TorqueLimiter::apply(std::span<double> tau_Nm) noexcept {
  TorqueLimitReport report;
  const int n = std::min<int>(n_, static_cast<int>(tau_Nm.size()));
  for (int i = 0; i < n; ++i) {
    const auto bit = std::uint32_t{1} << i;
    const auto k = static_cast<std::size_t>(i);
    double tau = tau_Nm[k];
    if (!std::isfinite(tau)) {
      report.non_finite_mask |= bit;
      tau_Nm[k] = previous_Nm_[k];
      continue;
    }
    if (std::abs(tau) > limit_Nm_[k]) {
      report.saturated_mask |= bit;
      tau = std::clamp(tau, -limit_Nm_[k], limit_Nm_[k]);
    }
    const double step = tau - previous_Nm_[k];
    if (std::abs(step) > max_step_Nm_) {
      report.rate_limited_mask |= bit;
      tau = previous_Nm_[k] + std::copysign(max_step_Nm_, step);
    }
    tau_Nm[k] = tau;
    previous_Nm_[k] = tau;
  }
  return report;
}

void TorqueLimiter::set_previous(std::span<const double> tau_Nm) noexcept {
  const int n = std::min<int>(n_, static_cast<int>(tau_Nm.size()));
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    previous_Nm_[k] = std::isfinite(tau_Nm[k]) ? std::clamp(tau_Nm[k], -limit_Nm_[k], limit_Nm_[k]) : 0.0;
  }
}

}  // namespace stiffrt::firmware_rt
