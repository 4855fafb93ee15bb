#include <cmath>
#include <cstdio>

#include "stiffrt/firmware_rt/telemetry/status_snapshot.hpp"

namespace stiffrt::firmware_rt {

namespace {
// Margins and σ are in metres; shown in mm, "inf" when no limit is approached.
void format_mm(char* out, std::size_t size, double m) {
  if (std::isinf(m)) {
    std::snprintf(out, size, "inf");
  } else {
    std::snprintf(out, size, "%.1f mm", m * 1e3);
  }
}
}  // namespace

std::string format_status_line(const StatusSnapshot& s, double loop_rate_hz) {
  char sigma[32], margin[32], line[512];
  format_mm(sigma, sizeof sigma, s.sigma_m);
  format_mm(margin, sizeof margin, s.sfr_margin_m);
  char sat[48];
  if (s.saturated_mask == 0) {
    std::snprintf(sat, sizeof sat, "%llu ticks", static_cast<unsigned long long>(s.saturated_ticks));
  } else {
    std::snprintf(sat, sizeof sat, "%llu ticks, now mask 0x%x", static_cast<unsigned long long>(s.saturated_ticks),
                  s.saturated_mask);
  }
  std::snprintf(line, sizeof line,
                "t=%7.2fs %-8s rate %6.0f Hz | wake p99 %6.1f us | compute p99 %6.1f us | misses %llu | sigma %s | "
                "SFR margin %s (joint %d) | saturated %s | faults %llu",
                s.t_s, to_string(s.mode), loop_rate_hz, s.wake_p99_us, s.compute_p99_us,
                static_cast<unsigned long long>(s.deadline_misses), sigma, margin, s.saturating_joint, sat,
                static_cast<unsigned long long>(s.faults));
  return line;
}

}  // namespace stiffrt::firmware_rt
