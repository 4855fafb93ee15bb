#include "stiffrt/firmware_rt/safety/feedback_integrity.hpp"

namespace stiffrt::firmware_rt {

FeedbackIntegrity feedback_integrity(const drivers::JointBusMap& map, const drivers::BusSet& buses) noexcept {
  FeedbackIntegrity out;
  for (std::size_t b = 0; b < buses.size(); ++b) {
    const drivers::BusStats& s = buses.bus(b).stats();
    out.bus_rx_foreign += s.rx_foreign;
    out.bus_rx_malformed += s.rx_malformed;
  }
  for (std::size_t j = 0; j < map.joint_count(); ++j) {
    const drivers::JointCounters& c = map.counters(j);
    out.drive_error_replies += c.drive_faults;
    out.drive_over_temperature_replies += c.over_temperature;
    out.feedback_position_jumps += c.position_jumps;
    out.feedback_excess_replies += c.excess_replies;
  }
  return out;
}

}  // namespace stiffrt::firmware_rt
