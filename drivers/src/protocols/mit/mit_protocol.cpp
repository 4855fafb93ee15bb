#include "stiffrt/drivers/protocols/mit/mit_protocol.hpp"

#include <algorithm>
#include <cmath>

namespace stiffrt::drivers {
namespace {

constexpr std::uint8_t kSpecialTail[] = {0xFC, 0xFD, 0xFE};  // enter, exit, zero

bool in_range(double x, double lo, double hi) { return x >= lo && x <= hi; }

bool is_classical_data(const CanFrame& f) { return !f.extended && !f.rtr && !f.error && !f.fd; }

}  // namespace

std::string_view check_ranges(const MitRanges& r) noexcept {
  auto bad = [](double lo, double hi) { return !std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi); };
  if (bad(r.position_min_rad, r.position_max_rad)) return "position range must be finite with min < max";
  if (bad(r.velocity_min_rad_s, r.velocity_max_rad_s)) return "velocity range must be finite with min < max";
  if (bad(r.kp_min_Nm_per_rad, r.kp_max_Nm_per_rad)) return "kp range must be finite with min < max";
  if (bad(r.kd_min_Nm_s_per_rad, r.kd_max_Nm_s_per_rad)) return "kd range must be finite with min < max";
  if (bad(r.torque_min_Nm, r.torque_max_Nm)) return "torque range must be finite with min < max";
  if (!std::isfinite(r.temperature_offset_C)) return "temperature offset must be finite";
  return {};
}

std::string_view to_string(MitFault f) noexcept {
  switch (f) {
    case MitFault::kNone: return "none";
    case MitFault::kOverTemperature: return "over-temperature";
    case MitFault::kOverCurrent: return "over-current";
    case MitFault::kOverVoltage: return "over-voltage";
    case MitFault::kUnderVoltage: return "under-voltage";
    case MitFault::kEncoder: return "encoder";
    case MitFault::kPhaseCurrentUnbalance: return "phase-current unbalance";
    case MitFault::kUnknown: return "unknown";
  }
  return "unknown";
}

std::string_view to_string(DecodeStatus s) noexcept {
  switch (s) {
    case DecodeStatus::kOk: return "ok";
    case DecodeStatus::kWrongLength: return "wrong length";
    case DecodeStatus::kWrongKind: return "wrong frame kind";
    case DecodeStatus::kSpecial: return "special frame";
  }
  return "?";
}

std::uint32_t MitCodec::float_to_uint(double x, double min, double max, int bits) noexcept {
  const double span = max - min;
  const double clamped = std::clamp(x, min, max);
  const auto top = static_cast<double>((1u << bits) - 1u);
  // u = (int)((x - min) * ((1<<bits) - 1) / (max - min)); truncation as in the firmware.
  const double u = (clamped - min) * top / span;
  return static_cast<std::uint32_t>(std::clamp(u, 0.0, top));
}

double MitCodec::uint_to_float(std::uint32_t u, double min, double max, int bits) noexcept {
  const auto top = static_cast<double>((1u << bits) - 1u);
  return static_cast<double>(u) * (max - min) / top + min;
}

EncodeStatus MitCodec::encode_command(const MitCommand& cmd, const MitRanges& r, CanFrame& out) noexcept {
  MitCommand c = cmd;
  EncodeStatus status = EncodeStatus::kOk;
  if (!std::isfinite(c.position_rad) || !std::isfinite(c.velocity_rad_s) || !std::isfinite(c.kp_Nm_per_rad) ||
      !std::isfinite(c.kd_Nm_s_per_rad) || !std::isfinite(c.torque_Nm)) {
    // Safe reaction: a limp drive (no stiffness, no damping, no torque).
    c.position_rad = c.velocity_rad_s = c.kp_Nm_per_rad = c.kd_Nm_s_per_rad = c.torque_Nm = 0.0;
    status = EncodeStatus::kNonFinite;
  } else if (!in_range(c.position_rad, r.position_min_rad, r.position_max_rad) ||
             !in_range(c.velocity_rad_s, r.velocity_min_rad_s, r.velocity_max_rad_s) ||
             !in_range(c.kp_Nm_per_rad, r.kp_min_Nm_per_rad, r.kp_max_Nm_per_rad) ||
             !in_range(c.kd_Nm_s_per_rad, r.kd_min_Nm_s_per_rad, r.kd_max_Nm_s_per_rad) ||
             !in_range(c.torque_Nm, r.torque_min_Nm, r.torque_max_Nm)) {
    status = EncodeStatus::kClamped;
  }
  // Zero gains / zero torque may lie outside a configured range: clamping
  // handles that too (the drive would clamp nothing).
  const std::uint32_t p = float_to_uint(c.position_rad, r.position_min_rad, r.position_max_rad, 16);
  const std::uint32_t v = float_to_uint(c.velocity_rad_s, r.velocity_min_rad_s, r.velocity_max_rad_s, 12);
  const std::uint32_t kp = float_to_uint(c.kp_Nm_per_rad, r.kp_min_Nm_per_rad, r.kp_max_Nm_per_rad, 12);
  const std::uint32_t kd = float_to_uint(c.kd_Nm_s_per_rad, r.kd_min_Nm_s_per_rad, r.kd_max_Nm_s_per_rad, 12);
  std::uint32_t t = float_to_uint(c.torque_Nm, r.torque_min_Nm, r.torque_max_Nm, 12);
  // All fields at maximum would read as a special frame (FF .. FF FC/FD/FE).
  if (p == 0xFFFF && v == 0xFFF && kp == 0xFFF && kd == 0xFFF && t > kTorqueCollisionCap) {
    t = kTorqueCollisionCap;
  }
  out = CanFrame{};
  out.id = cmd.drive_id & kStandardIdMask;
  out.len = 8;
  out.data[0] = static_cast<std::uint8_t>(p >> 8);
  out.data[1] = static_cast<std::uint8_t>(p & 0xFF);
  out.data[2] = static_cast<std::uint8_t>(v >> 4);
  out.data[3] = static_cast<std::uint8_t>(((v & 0xF) << 4) | (kp >> 8));
  out.data[4] = static_cast<std::uint8_t>(kp & 0xFF);
  out.data[5] = static_cast<std::uint8_t>(kd >> 4);
  out.data[6] = static_cast<std::uint8_t>(((kd & 0xF) << 4) | (t >> 8));
  out.data[7] = static_cast<std::uint8_t>(t & 0xFF);
  return status;
}

void MitCodec::encode_special(std::uint8_t drive_id, MitSpecial kind, CanFrame& out) noexcept {
  out = CanFrame{};
  out.id = drive_id & kStandardIdMask;
  out.len = 8;
  for (int i = 0; i < 7; ++i) out.data[static_cast<std::size_t>(i)] = 0xFF;
  out.data[7] = kSpecialTail[static_cast<int>(kind)];
}

std::optional<MitSpecial> MitCodec::special_kind(const CanFrame& f) noexcept {
  if (!is_classical_data(f) || f.len != 8) return std::nullopt;
  for (int i = 0; i < 7; ++i) {
    if (f.data[static_cast<std::size_t>(i)] != 0xFF) return std::nullopt;
  }
  for (int k = 0; k < 3; ++k) {
    if (f.data[7] == kSpecialTail[k]) return static_cast<MitSpecial>(k);
  }
  return std::nullopt;
}

DecodeStatus MitCodec::decode_command(const CanFrame& f, const MitRanges& r, MitCommand& out) noexcept {
  if (!is_classical_data(f)) return DecodeStatus::kWrongKind;
  if (f.len != 8) return DecodeStatus::kWrongLength;
  if (special_kind(f)) return DecodeStatus::kSpecial;
  const auto& d = f.data;
  const std::uint32_t p = (std::uint32_t{d[0]} << 8) | d[1];
  const std::uint32_t v = (std::uint32_t{d[2]} << 4) | (d[3] >> 4);
  const std::uint32_t kp = ((std::uint32_t{d[3]} & 0xF) << 8) | d[4];
  const std::uint32_t kd = (std::uint32_t{d[5]} << 4) | (d[6] >> 4);
  const std::uint32_t t = ((std::uint32_t{d[6]} & 0xF) << 8) | d[7];
  out.drive_id = static_cast<std::uint8_t>(f.id & 0x7F);
  out.position_rad = uint_to_float(p, r.position_min_rad, r.position_max_rad, 16);
  out.velocity_rad_s = uint_to_float(v, r.velocity_min_rad_s, r.velocity_max_rad_s, 12);
  out.kp_Nm_per_rad = uint_to_float(kp, r.kp_min_Nm_per_rad, r.kp_max_Nm_per_rad, 12);
  out.kd_Nm_s_per_rad = uint_to_float(kd, r.kd_min_Nm_s_per_rad, r.kd_max_Nm_s_per_rad, 12);
  out.torque_Nm = uint_to_float(t, r.torque_min_Nm, r.torque_max_Nm, 12);
  return DecodeStatus::kOk;
}

EncodeStatus MitCodec::encode_reply(const MitReply& reply, const MitRanges& r, std::uint32_t host_id,
                                    std::uint8_t reply_len, CanFrame& out) noexcept {
  const bool with_status = reply_len == 8;
  MitReply y = reply;
  EncodeStatus status = EncodeStatus::kOk;
  if (!std::isfinite(y.position_rad) || !std::isfinite(y.velocity_rad_s) || !std::isfinite(y.torque_Nm)) {
    y.position_rad = y.velocity_rad_s = y.torque_Nm = 0.0;
    status = EncodeStatus::kNonFinite;
  } else if (!in_range(y.position_rad, r.position_min_rad, r.position_max_rad) ||
             !in_range(y.velocity_rad_s, r.velocity_min_rad_s, r.velocity_max_rad_s) ||
             !in_range(y.torque_Nm, r.torque_min_Nm, r.torque_max_Nm)) {
    status = EncodeStatus::kClamped;
  }
  const std::uint32_t p = float_to_uint(y.position_rad, r.position_min_rad, r.position_max_rad, 16);
  const std::uint32_t v = float_to_uint(y.velocity_rad_s, r.velocity_min_rad_s, r.velocity_max_rad_s, 12);
  const std::uint32_t i = float_to_uint(y.torque_Nm, r.torque_min_Nm, r.torque_max_Nm, 12);
  out = CanFrame{};
  out.id = host_id & kStandardIdMask;
  out.len = is_mit_reply_length(reply_len) ? reply_len : 6;
  out.data[0] = y.drive_id;
  out.data[1] = static_cast<std::uint8_t>(p >> 8);
  out.data[2] = static_cast<std::uint8_t>(p & 0xFF);
  out.data[3] = static_cast<std::uint8_t>(v >> 4);
  out.data[4] = static_cast<std::uint8_t>(((v & 0xF) << 4) | (i >> 8));
  out.data[5] = static_cast<std::uint8_t>(i & 0xFF);
  if (with_status) {
    const double t = std::isfinite(y.temperature_C) ? y.temperature_C - r.temperature_offset_C : 0.0;
    out.data[6] = static_cast<std::uint8_t>(std::clamp(std::lround(t), 0L, 255L));
    out.data[7] = y.error_code;
  } else if (out.len == 7) {
    const double vb = std::isfinite(y.bus_voltage_V) ? y.bus_voltage_V : r.bus_voltage_min_V;
    out.data[6] = static_cast<std::uint8_t>(float_to_uint(vb, r.bus_voltage_min_V, r.bus_voltage_max_V, 8));
  }
  return status;
}

DecodeStatus MitCodec::decode_reply(const CanFrame& f, const MitRanges& r, MitReply& out) noexcept {
  if (!is_classical_data(f)) return DecodeStatus::kWrongKind;
  if (!is_mit_reply_length(f.len)) return DecodeStatus::kWrongLength;
  const auto& d = f.data;
  const std::uint32_t p = (std::uint32_t{d[1]} << 8) | d[2];
  const std::uint32_t v = (std::uint32_t{d[3]} << 4) | (d[4] >> 4);
  const std::uint32_t i = ((std::uint32_t{d[4]} & 0xF) << 8) | d[5];
  out.drive_id = d[0];
  out.position_rad = uint_to_float(p, r.position_min_rad, r.position_max_rad, 16);
  out.velocity_rad_s = uint_to_float(v, r.velocity_min_rad_s, r.velocity_max_rad_s, 12);
  out.torque_Nm = uint_to_float(i, r.torque_min_Nm, r.torque_max_Nm, 12);
  out.has_status = f.len == 8;
  if (out.has_status) {
    out.temperature_C = static_cast<double>(d[6]) + r.temperature_offset_C;
    out.error_code = d[7];
    out.fault = d[7] <= 6 ? static_cast<MitFault>(d[7]) : MitFault::kUnknown;
  } else {
    out.temperature_C = 0.0;
    out.error_code = 0;
    out.fault = MitFault::kNone;
  }
  out.has_bus_voltage = f.len == 7;
  out.bus_voltage_V = out.has_bus_voltage ? uint_to_float(d[6], r.bus_voltage_min_V, r.bus_voltage_max_V, 8) : 0.0;
  return DecodeStatus::kOk;
}

}  // namespace stiffrt::drivers
