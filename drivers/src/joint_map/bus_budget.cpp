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

FdFrameBits worst_case_fd_frame_bits(std::size_t n, bool extended, bool brs) noexcept {
  const auto data_bits = static_cast<std::uint32_t>(8 * n);
  const std::uint32_t arbitration = extended ? 36 : 17;
  const std::uint32_t stuffed = arbitration + 1 + 4 + data_bits;  // + ESI, DLC, data
  const std::uint32_t dynamic_stuff = (stuffed - 1) / 4;
  const std::uint32_t arbitration_stuff = (arbitration - 1) / 4;
  const std::uint32_t crc = n <= 16 ? 17 : 21;
  const std::uint32_t fixed_stuff = 1 + (4 + crc) / 4;
  const std::uint32_t crc_field = 4 + crc + fixed_stuff + 1;  // stuff count, CRC, fixed stuff bits, delimiter
  const std::uint32_t tail = 1 + 1 + 7 + 3;                   // ACK slot, ACK delimiter, EOF, intermission
  FdFrameBits bits;
  bits.nominal_bits = arbitration + arbitration_stuff + tail;
  bits.data_bits = 1 + 4 + data_bits + (dynamic_stuff - arbitration_stuff) + crc_field;
  if (!brs) {
    bits.nominal_bits += bits.data_bits;
    bits.data_bits = 0;
  }
  return bits;
}

double frame_bit_times(const MotorProtocol::WireFrame& f, std::uint32_t bitrate_bps,
                       std::uint32_t data_bitrate_bps) noexcept {
  if (!f.fd) return worst_case_frame_bits(f.len, f.extended);
  const bool brs = f.brs && data_bitrate_bps > bitrate_bps;
  const FdFrameBits b = worst_case_fd_frame_bits(f.len, f.extended, brs);
  const double ratio = brs ? static_cast<double>(bitrate_bps) / static_cast<double>(data_bitrate_bps) : 1.0;
  return static_cast<double>(b.nominal_bits) + static_cast<double>(b.data_bits) * ratio;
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
    bb.data_bitrate_bps = bus.data_bitrate_bps;
    const auto bit_times = [&](const MotorProtocol::WireFrame& f) {
      return frame_bit_times(f, bus.bitrate_bps, bus.data_bitrate_bps);
    };
    double worst_joint = 0.0;
    std::vector<std::string> protocols_seen;
    double bus_bits = 0.0;  // once-per-bus frames (CiA 402 SYNC)
    for (const JointConfig& j : config.joints) {
      if (j.bus_index != b) continue;
      const auto protocol = make_motor_protocol(j, bus);
      if (std::find(protocols_seen.begin(), protocols_seen.end(), j.protocol) == protocols_seen.end()) {
        protocols_seen.push_back(j.protocol);
        std::array<MotorProtocol::WireFrame, 8> shared{};
        const std::size_t m = protocol->bus_frames_per_tick(shared);
        for (std::size_t k = 0; k < m; ++k) bus_bits += bit_times(shared[k]);
      }
      std::array<MotorProtocol::WireFrame, 8> frames{};
      const std::size_t n = protocol->frames_per_tick(frames);
      double bits = 0.0;
      for (std::size_t k = 0; k < n; ++k) bits += bit_times(frames[k]);
      bb.bit_times_per_tick += bits;
      worst_joint = std::max(worst_joint, bits);
      ++bb.joints;
    }
    bb.bit_times_per_tick += bus_bits;
    // Rounded up; exact sums (classical CAN) stay exact.
    bb.bits_per_tick = static_cast<std::uint64_t>(std::ceil(bb.bit_times_per_tick - 1e-9));
    bb.load = bb.bit_times_per_tick / bb.capacity_bits_per_tick;
    if (worst_joint > 0.0) {
      const double free100 = std::max(0.0, bb.capacity_bits_per_tick - bus_bits);
      const double free75 = std::max(0.0, kBudgetWarnLoad * bb.capacity_bits_per_tick - bus_bits);
      bb.joints_fit = static_cast<std::size_t>(std::floor(free100 / worst_joint + 1e-9));
      bb.joints_fit_headroom = static_cast<std::size_t>(std::floor(free75 / worst_joint + 1e-9));
    }
    char rate[96] = "";
    if (bus.data_bitrate_bps > 0) {
      std::snprintf(rate, sizeof rate, ", CAN FD data phase at %u bit/s", bus.data_bitrate_bps);
    }
    char line[640];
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
                  "at %u bit/s%s and %.0f Hz: %s; %zu joints fit, %zu with 25 %% headroom",
                  bus.name.c_str(), bb.joints, static_cast<unsigned long long>(bb.bits_per_tick),
                  bb.capacity_bits_per_tick, 100.0 * bb.load, bus.bitrate_bps, rate, config.tick_rate_hz, what,
                  bb.joints_fit, bb.joints_fit_headroom);
    bb.message = line;
    report.buses.push_back(std::move(bb));
  }
  return report;
}

}  // namespace stiffrt::drivers
