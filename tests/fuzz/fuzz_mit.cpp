// MIT decoder and the joint map behind it (MIT and CiA 402 joints): any frame
// decodes to values inside the configured ranges or is rejected; the map
// never marks a joint fresh from a frame it rejected.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "stiffrt/drivers/joint_map/joint_bus_map.hpp"
#include "stiffrt/drivers/protocols/mit/mit_protocol.hpp"

using namespace stiffrt::drivers;

namespace {
JointBusMap& map() {
  static JointBusMap m(parse_joint_map(
      "buses:\n  - {name: a, uri: \"loopback:fuzz\"}\n  - {name: b, uri: \"loopback:fuzz2\", host_id: 5}\n"
      "joints:\n  - {bus: a, drive_id: 1}\n  - {bus: a, drive_id: 2, reply_len: 8, direction: -1, gear_ratio: 3}\n"
      "  - {bus: b, drive_id: 1, ranges: {torque_min_Nm: -65, torque_max_Nm: 65}}\n"
      "  - {bus: b, drive_id: 2, protocol: cia402, counts_per_rad: 1000, rated_torque_Nm: 10}\n",
      "fuzz.yaml"));
  return m;
}
bool inside(double x, double lo, double hi) { return std::isfinite(x) && x >= lo - 1e-9 && x <= hi + 1e-9; }
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 3) return 0;
  CanFrame f;
  const std::uint8_t kind = data[0];
  f.extended = kind & 0x01;
  f.rtr = kind & 0x02;
  f.error = kind & 0x04;
  f.fd = kind & 0x08;
  f.bus = (kind >> 4) & 0x3;
  // data[1] picks the id; bit 7 moves it into the TPDO1 range (0x180 + node).
  f.id = (static_cast<std::uint32_t>(data[1] & 0x7F) + ((data[1] & 0x80) ? 0x180u : 0u)) &
         (f.extended ? kExtendedIdMask : 0x7FF);
  f.len = static_cast<std::uint8_t>(data[2] % 65);
  const std::size_t copy = std::min<std::size_t>(size - 3, kFdMaxLen);
  std::memcpy(f.data.data(), data + 3, copy);

  const MitRanges r;
  MitReply y;
  if (MitCodec::decode_reply(f, r, y) == DecodeStatus::kOk) {
    if (!inside(y.position_rad, r.position_min_rad, r.position_max_rad) ||
        !inside(y.velocity_rad_s, r.velocity_min_rad_s, r.velocity_max_rad_s) ||
        !inside(y.torque_Nm, r.torque_min_Nm, r.torque_max_Nm) || !is_mit_reply_length(f.len) ||
        y.has_bus_voltage != (f.len == 7) ||
        (y.has_bus_voltage && !inside(y.bus_voltage_V, r.bus_voltage_min_V, r.bus_voltage_max_V))) {
      std::abort();
    }
  }
  MitCommand c;
  if (MitCodec::decode_command(f, r, c) == DecodeStatus::kOk) {
    if (!inside(c.torque_Nm, r.torque_min_Nm, r.torque_max_Nm) || !inside(c.kp_Nm_per_rad, r.kp_min_Nm_per_rad, r.kp_max_Nm_per_rad)) {
      std::abort();
    }
    // Re-encoding lands within one code of the original (truncating conversion).
    CanFrame g;
    MitCodec::encode_command(c, r, g);
    const int t0 = ((f.data[6] & 0xF) << 8) | f.data[7], t1 = ((g.data[6] & 0xF) << 8) | g.data[7];
    if (std::abs(t0 - t1) > 1 && t0 <= MitCodec::kTorqueCollisionCap) std::abort();
  }
  JointBusMap& m = map();
  constexpr std::size_t kJoints = 4;
  std::uint64_t before[kJoints];
  for (std::size_t j = 0; j < kJoints; ++j) before[j] = m.counters(j).replies;
  m.decode(f, 1);
  for (std::size_t j = 0; j < kJoints; ++j) {
    const bool accepted = m.counters(j).replies != before[j];
    if (accepted && (f.error || f.fd || f.rtr || f.extended || !is_mit_reply_length(f.len))) std::abort();
    const JointFeedback& fb = m.feedback(j);
    if (fb.received && (!std::isfinite(fb.position_rad) || !std::isfinite(fb.torque_Nm))) std::abort();
  }
  return 0;
}
