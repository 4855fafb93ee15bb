// The Damiao DM-J codec (damiao_codec.hpp; sources there).
#include "stiffrt/drivers/protocols/damiao/damiao_codec.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>

namespace stiffrt::drivers::damiao {
namespace {

// PMAX rad, VMAX rad/s, TMAX N·m as the vendor library lists them
// (openarm_can dm_motor_constants.hpp, MOTOR_LIMIT_PARAMS).
constexpr std::array<MotorType, 10> kMotorTypes{{
    {"DM4310", 12.5, 30.0, 10.0},
    {"DM4310_48V", 12.5, 50.0, 10.0},
    {"DM4340", 12.5, 10.0, 28.0},
    {"DM4340_48V", 12.5, 10.0, 28.0},
    {"DM6006", 12.5, 45.0, 20.0},
    {"DM8006", 12.5, 45.0, 40.0},
    {"DM8009", 12.5, 45.0, 54.0},
    {"DM10010", 12.5, 20.0, 200.0},
    {"DM10010L", 12.5, 25.0, 200.0},
    {"DM3507", 12.5, 50.0, 5.0},
}};

bool is_data_frame(const CanFrame& f) noexcept { return !f.extended && !f.rtr && !f.error; }

void apply_format(FrameFormat format, CanFrame& out) noexcept {
  out.fd = format.fd;
  out.fd_flags = format.fd && format.brs ? kFdFlagBrs : 0;
}

void put_le32(std::uint32_t v, CanFrame& out) noexcept {
  for (int k = 0; k < 4; ++k) out.data[static_cast<std::size_t>(4 + k)] = static_cast<std::uint8_t>(v >> (8 * k));
}

void register_head(std::uint16_t esc_id, RegisterOp op, std::uint8_t rid, CanFrame& out) noexcept {
  out = CanFrame{};
  out.id = kRegisterCanId;
  out.len = 8;
  out.data[0] = static_cast<std::uint8_t>(esc_id & 0xFF);
  out.data[1] = static_cast<std::uint8_t>(esc_id >> 8);
  out.data[2] = static_cast<std::uint8_t>(op);
  out.data[3] = rid;
}

}  // namespace

std::span<const MotorType> motor_types() noexcept { return kMotorTypes; }

std::optional<MotorType> find_motor_type(std::string_view name) noexcept {
  for (const MotorType& t : kMotorTypes) {
    if (t.name == name) return t;
  }
  return std::nullopt;
}

std::string_view motor_type_list() noexcept {
  return "DM4310, DM4310_48V, DM4340, DM4340_48V, DM6006, DM8006, DM8009, DM10010, DM10010L, DM3507";
}

MitRanges ranges_of(const MotorType& type) noexcept {
  MitRanges r;
  r.position_min_rad = -type.pmax_rad;
  r.position_max_rad = type.pmax_rad;
  r.velocity_min_rad_s = -type.vmax_rad_s;
  r.velocity_max_rad_s = type.vmax_rad_s;
  r.kp_min_Nm_per_rad = 0.0;
  r.kp_max_Nm_per_rad = 500.0;
  r.kd_min_Nm_s_per_rad = 0.0;
  r.kd_max_Nm_s_per_rad = 5.0;
  r.torque_min_Nm = -type.tmax_Nm;
  r.torque_max_Nm = type.tmax_Nm;
  return r;
}

std::string_view status_name(std::uint8_t status) noexcept {
  switch (status) {
    case 0x0: return "disabled";
    case 0x1: return "enabled";
    case 0x8: return "over-voltage";
    case 0x9: return "under-voltage";
    case 0xA: return "over-current";
    case 0xB: return "MOS over-temperature";
    case 0xC: return "coil over-temperature";
    case 0xD: return "communication lost";
    case 0xE: return "overload";
    default: return "unknown status";
  }
}

std::string_view rid_name(std::uint8_t rid) noexcept {
  switch (rid) {
    case 7: return "MST_ID";
    case 8: return "ESC_ID";
    case 9: return "TIMEOUT";
    case 10: return "CTRL_MODE";
    case 13: return "hw_ver";
    case 14: return "sw_ver";
    case 15: return "SN";
    case 21: return "PMAX";
    case 22: return "VMAX";
    case 23: return "TMAX";
    case 35: return "can_br";
    case 36: return "sub_ver";
    default: return "RID";
  }
}

std::string_view ctrl_mode_name(std::uint32_t mode) noexcept {
  switch (mode) {
    case 1: return "MIT";
    case 2: return "POS_VEL";
    case 3: return "VEL";
    case 4: return "POS_FORCE";
    default: return "unknown";
  }
}

double RegisterFrame::value() const noexcept {
  if (rid_is_uint32(rid)) return static_cast<double>(raw);
  return static_cast<double>(std::bit_cast<float>(raw));
}

EncodeStatus DamiaoCodec::encode_command(std::uint16_t esc_id, const MitCommand& cmd, const MitRanges& ranges,
                                         FrameFormat format, CanFrame& out) noexcept {
  const EncodeStatus s = MitCodec::encode_command(cmd, ranges, out);
  out.id = esc_id & kStandardIdMask;
  apply_format(format, out);
  return s;
}

void DamiaoCodec::encode_special(std::uint16_t esc_id, MitSpecial kind, FrameFormat format, CanFrame& out) noexcept {
  MitCodec::encode_special(0, kind, out);
  out.id = esc_id & kStandardIdMask;
  apply_format(format, out);
}

DecodeStatus DamiaoCodec::decode_reply(const CanFrame& f, const MitRanges& r, Reply& out) noexcept {
  if (!is_data_frame(f)) return DecodeStatus::kWrongKind;
  if (f.len != 8) return DecodeStatus::kWrongLength;
  const auto& d = f.data;
  const std::uint32_t p = (std::uint32_t{d[1]} << 8) | d[2];
  const std::uint32_t v = (std::uint32_t{d[3]} << 4) | (d[4] >> 4);
  const std::uint32_t t = ((std::uint32_t{d[4]} & 0xF) << 8) | d[5];
  out.status = static_cast<std::uint8_t>(d[0] >> 4);
  out.esc_id_low = static_cast<std::uint8_t>(d[0] & 0xF);
  out.position_rad = MitCodec::uint_to_float(p, r.position_min_rad, r.position_max_rad, 16);
  out.velocity_rad_s = MitCodec::uint_to_float(v, r.velocity_min_rad_s, r.velocity_max_rad_s, 12);
  out.torque_Nm = MitCodec::uint_to_float(t, r.torque_min_Nm, r.torque_max_Nm, 12);
  out.mos_temperature_C = static_cast<double>(d[6]);
  out.rotor_temperature_C = static_cast<double>(d[7]);
  return DecodeStatus::kOk;
}

void DamiaoCodec::encode_reply(std::uint32_t reply_id, std::uint16_t esc_id, const Reply& y, const MitRanges& r,
                               FrameFormat format, CanFrame& out) noexcept {
  const auto finite_or_zero = [](double x) { return std::isfinite(x) ? x : 0.0; };
  const std::uint32_t p = MitCodec::float_to_uint(finite_or_zero(y.position_rad), r.position_min_rad, r.position_max_rad, 16);
  const std::uint32_t v =
      MitCodec::float_to_uint(finite_or_zero(y.velocity_rad_s), r.velocity_min_rad_s, r.velocity_max_rad_s, 12);
  const std::uint32_t t = MitCodec::float_to_uint(finite_or_zero(y.torque_Nm), r.torque_min_Nm, r.torque_max_Nm, 12);
  const auto celsius = [&](double c) {
    return static_cast<std::uint8_t>(std::clamp(std::lround(finite_or_zero(c)), 0L, 255L));
  };
  out = CanFrame{};
  out.id = reply_id & kStandardIdMask;
  out.len = 8;
  out.data[0] = static_cast<std::uint8_t>(((y.status & 0xF) << 4) | (esc_id & 0xF));
  out.data[1] = static_cast<std::uint8_t>(p >> 8);
  out.data[2] = static_cast<std::uint8_t>(p & 0xFF);
  out.data[3] = static_cast<std::uint8_t>(v >> 4);
  out.data[4] = static_cast<std::uint8_t>(((v & 0xF) << 4) | (t >> 8));
  out.data[5] = static_cast<std::uint8_t>(t & 0xFF);
  out.data[6] = celsius(y.mos_temperature_C);
  out.data[7] = celsius(y.rotor_temperature_C);
  apply_format(format, out);
}

std::uint32_t DamiaoCodec::register_bits(std::uint8_t rid, double value) noexcept {
  if (rid_is_uint32(rid)) {
    if (!std::isfinite(value) || value <= 0.0) return 0;
    return value >= 4294967295.0 ? 0xFFFFFFFFu : static_cast<std::uint32_t>(std::llround(value));
  }
  return std::bit_cast<std::uint32_t>(static_cast<float>(value));
}

void DamiaoCodec::encode_register_read(std::uint16_t esc_id, std::uint8_t rid, CanFrame& out) noexcept {
  register_head(esc_id, RegisterOp::kRead, rid, out);
}

void DamiaoCodec::encode_register_write(std::uint16_t esc_id, std::uint8_t rid, double value, CanFrame& out) noexcept {
  register_head(esc_id, RegisterOp::kWrite, rid, out);
  put_le32(register_bits(rid, value), out);
}

void DamiaoCodec::encode_save(std::uint16_t esc_id, CanFrame& out) noexcept {
  register_head(esc_id, RegisterOp::kSave, 0, out);
}

void DamiaoCodec::encode_refresh(std::uint16_t esc_id, CanFrame& out) noexcept {
  register_head(esc_id, RegisterOp::kRefresh, 0, out);
}

bool DamiaoCodec::decode_register(const CanFrame& f, RegisterFrame& out) noexcept {
  if (!is_data_frame(f) || f.len != 8) return false;
  const std::uint8_t op = f.data[2];
  if (op != 0x33 && op != 0x55 && op != 0xAA && op != 0xCC) return false;
  out.esc_id = static_cast<std::uint16_t>(f.data[0] | (f.data[1] << 8));
  out.op = static_cast<RegisterOp>(op);
  out.rid = f.data[3];
  out.raw = 0;
  for (int k = 0; k < 4; ++k) out.raw |= std::uint32_t{f.data[static_cast<std::size_t>(4 + k)]} << (8 * k);
  return true;
}

void DamiaoCodec::encode_register_reply(std::uint32_t reply_id, const RegisterFrame& reply, FrameFormat format,
                                        CanFrame& out) noexcept {
  register_head(reply.esc_id, reply.op, reply.rid, out);
  out.id = reply_id & kStandardIdMask;
  put_le32(reply.raw, out);
  apply_format(format, out);
}

}  // namespace stiffrt::drivers::damiao
