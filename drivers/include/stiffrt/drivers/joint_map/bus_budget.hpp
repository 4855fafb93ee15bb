#pragma once
// Start-up check that every bus can carry its joints' frames every tick, with
// worst-case bit stuffing: above 100 % of the bit-times in one tick it refuses,
// above 75 % it warns, and it says how many joints would fit.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "stiffrt/drivers/joint_map/joint_map_config.hpp"

namespace stiffrt::drivers {

// Classical CAN frame with n data bytes, worst-case stuffing:
// 8n + 47 + floor((34 + 8n - 1) / 4) for 11-bit ids (135 bits for n = 8);
// 29-bit ids add 20 bits of which 20 are stuffable: 8n + 67 + floor((54 + 8n - 1) / 4).
std::uint32_t worst_case_frame_bits(std::size_t data_len, bool extended) noexcept;

enum class BudgetVerdict : std::uint8_t { kOk, kWarn, kRefuse };

struct BusBudget {
  std::string bus;
  std::size_t joints = 0;
  std::uint64_t bits_per_tick = 0;        // all joints, command + reply
  double capacity_bits_per_tick = 0.0;    // bitrate / tick rate
  double load = 0.0;                      // bits_per_tick / capacity
  std::size_t joints_fit = 0;             // at 100 %, with this bus's largest per-joint cost
  std::size_t joints_fit_headroom = 0;    // at 75 %
  BudgetVerdict verdict = BudgetVerdict::kOk;
  std::string message;                    // one line for a person
};

struct BudgetReport {
  std::vector<BusBudget> buses;
  bool refused() const noexcept;
  std::string summary() const;            // every bus's message, one a line
};

inline constexpr double kBudgetWarnLoad = 0.75;

BudgetReport check_bus_budget(const JointMapConfig& config);

}  // namespace stiffrt::drivers
