#include "stiffrt/drivers/joint_map/bus_budget.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace stiffrt::drivers {

std::uint32_t worst_case_frame_bits(std::size_t n, bool extended) noexcept {
  const auto data_bits = static_cast<std::uint32_t>(8 * n);
  if (!extended) return data_bits + 47 + (34 + data_bits - 1) / 4;
  return data_bits + 67 + (54 + data_bits - 1) / 4;
}

bool BudgetReport::refused() const noexcept {
  return std::any_of(buses.begin(), buses.end(), [](const BusBudget& b) { return b.verdict == BudgetVerdict::kRefuse; });
}

std::string BudgetReport::summary() const {
  std::string s;
  for (const auto& b : buses) s += b.message + "\n";
  return s;
}

BudgetReport check_bus_budget(const JointMapConfig& config) {
  BudgetReport report;
  for (std::size_t b = 0; b < config.buses.size(); ++b) {
    const BusConfig& bus = config.buses[b];
    BusBudget bb;
    bb.bus = bus.name;
    bb.capacity_bits_per_tick = static_cast<double>(bus.bitrate_bps) / config.tick_rate_hz;
    std::uint64_t worst_joint = 0;
    std::vector<std::string> protocols_seen;
    std::uint64_t bus_bits = 0;  // once-per-bus frames (CiA 402 SYNC)
    for (const JointConfig& j : config.joints) {
      if (j.bus_index != b) continue;
      const auto protocol = make_motor_protocol(j, bus);
      if (std::find(protocols_seen.begin(), protocols_seen.end(), j.protocol) == protocols_seen.end()) {
        protocols_seen.push_back(j.protocol);
        std::array<MotorProtocol::WireFrame, 8> shared{};
        const std::size_t m = protocol->bus_frames_per_tick(shared);
        for (std::size_t k = 0; k < m; ++k) bus_bits += worst_case_frame_bits(shared[k].len, shared[k].extended);
      }
      std::array<MotorProtocol::WireFrame, 8> frames{};
      const std::size_t n = protocol->frames_per_tick(frames);
      std::uint64_t bits = 0;
      for (std::size_t k = 0; k < n; ++k) bits += worst_case_frame_bits(frames[k].len, frames[k].extended);
      bb.bits_per_tick += bits;
      worst_joint = std::max(worst_joint, bits);
      ++bb.joints;
    }
    bb.bits_per_tick += bus_bits;
    bb.load = static_cast<double>(bb.bits_per_tick) / bb.capacity_bits_per_tick;
    if (worst_joint > 0) {
      const double free100 = std::max(0.0, bb.capacity_bits_per_tick - static_cast<double>(bus_bits));
      const double free75 = std::max(0.0, kBudgetWarnLoad * bb.capacity_bits_per_tick - static_cast<double>(bus_bits));
      bb.joints_fit = static_cast<std::size_t>(std::floor(free100 / static_cast<double>(worst_joint)));
      bb.joints_fit_headroom = static_cast<std::size_t>(std::floor(free75 / static_cast<double>(worst_joint)));
    }
    char line[512];
    const char* what = "ok";
    if (bb.load > 1.0) {
      bb.verdict = BudgetVerdict::kRefuse;
      what = "REFUSED: over 100 %";
    } else if (bb.load > kBudgetWarnLoad) {
      bb.verdict = BudgetVerdict::kWarn;
      what = "warning: over 75 %";
    }
    std::snprintf(line, sizeof line,
                  "bus %s: %zu joints need %llu of %.0f bit-times per tick (%.1f %% with worst-case stuffing) "
                  "at %u bit/s and %.0f Hz: %s; %zu joints fit, %zu with 25 %% headroom",
                  bus.name.c_str(), bb.joints, static_cast<unsigned long long>(bb.bits_per_tick),
                  bb.capacity_bits_per_tick, 100.0 * bb.load, bus.bitrate_bps, config.tick_rate_hz, what,
                  bb.joints_fit, bb.joints_fit_headroom);
    bb.message = line;
    report.buses.push_back(std::move(bb));
  }
  return report;
}

}  // namespace stiffrt::drivers
