#pragma once
// Start-up check that every bus can carry its joints' frames every tick, with
// worst-case bit stuffing: above 100 % of the bit-times in one tick it refuses,
// above 75 % it warns, and it says how many joints would fit. CAN FD frames
// are timed phase by phase (arbitration at the nominal rate, the data phase
// at the data rate when BRS is set); times are in nominal bit-times.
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

// A CAN FD frame with n data bytes (ISO 11898-1:2015), worst case, split into
// the bits sent at the nominal rate and those sent at the data rate.
//  arbitration, nominal: SOF, 11-bit id, RRS, IDE, FDF, res, BRS = 17 bits
//    (29-bit ids: SOF, 11, SRR, IDE, 18, RRS, FDF, res, BRS = 36);
//  data phase: ESI, DLC (4), 8n data bits, stuff count (4), CRC (17 bits up to
//    16 data bytes, 21 above) with its fixed stuff bits (one before the stuff
//    count and one after every 4 bits: 6 for CRC-17, 7 for CRC-21), CRC delimiter;
//  nominal again: ACK slot, ACK delimiter, EOF (7), intermission (3) = 12.
//  Dynamic stuffing from SOF to the end of the data: at most floor((S-1)/4)
//    bits over S bits, of which floor((A-1)/4) within the arbitration field
//    (counted at the nominal rate, the slower one).
// Without BRS every bit goes at the nominal rate (data_bits = 0).
struct FdFrameBits {
  std::uint32_t nominal_bits = 0;
  std::uint32_t data_bits = 0;
};
FdFrameBits worst_case_fd_frame_bits(std::size_t data_len, bool extended, bool brs) noexcept;
// The worst-case duration of one frame in nominal bit-times (classical or FD).
double frame_bit_times(const MotorProtocol::WireFrame& frame, std::uint32_t bitrate_bps,
                       std::uint32_t data_bitrate_bps) noexcept;

enum class BudgetVerdict : std::uint8_t { kOk, kWarn, kRefuse };

struct BusBudget {
  std::string bus;
  std::size_t joints = 0;
  std::uint64_t bits_per_tick = 0;        // all joints, command + reply, nominal bit-times rounded up
  double bit_times_per_tick = 0.0;        // the same, exact (FD data phase at its rate)
  std::uint32_t data_bitrate_bps = 0;     // the bus's CAN FD data rate (0: classical)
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
