// The Damiao DM-J protocol (protocol: damiao) against the published formulas,
// written again here: MIT packing over ±PMAX/±VMAX/±TMAX of each motor type
// (DM-J manual; openarm_can dm_motor_constants.hpp), the reply with its
// status nibble and two temperatures, routing by the reply (master) id, the
// 0x7FF register frames, and the joint-map keys.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "alloc_counter.hpp"
#include "stiffrt/drivers/joint_map/joint_bus_map.hpp"
#include "stiffrt/drivers/protocols/damiao/damiao_codec.hpp"
#include "stiffrt/drivers/protocols/damiao/damiao_motor_protocol.hpp"

using namespace stiffrt::drivers;

namespace {

// The published limits (PMAX rad, VMAX rad/s, TMAX N·m), typed in from the
// vendor table, independent of the table in the code.
struct Published {
  const char* name;
  double p, v, t;
};
constexpr Published kPublished[] = {
    {"DM4310", 12.5, 30, 10},   {"DM4310_48V", 12.5, 50, 10}, {"DM4340", 12.5, 10, 28}, {"DM4340_48V", 12.5, 10, 28},
    {"DM6006", 12.5, 45, 20},   {"DM8006", 12.5, 45, 40},     {"DM8009", 12.5, 45, 54}, {"DM10010", 12.5, 20, 200},
    {"DM10010L", 12.5, 25, 200}, {"DM3507", 12.5, 50, 5},
};

// u = (x - min) (2^bits - 1) / (max - min), truncated, after clamping.
std::uint32_t to_uint(double x, double lo, double hi, int bits) {
  x = std::min(std::max(x, lo), hi);
  return static_cast<std::uint32_t>((x - lo) * static_cast<double>((1u << bits) - 1u) / (hi - lo));
}
double to_real(std::uint32_t u, double lo, double hi, int bits) {
  return lo + static_cast<double>(u) * (hi - lo) / static_cast<double>((1u << bits) - 1u);
}

std::string joint_yaml(const std::string& name, int esc, int reply, const std::string& motor,
                       const std::string& extra = "") {
  return "  - {name: " + name + ", bus: arm, protocol: damiao, motor: " + motor + ", drive_id: " + std::to_string(esc) +
         ", reply_id: " + std::to_string(reply) + extra + "}\n";
}

std::string openarm_map(bool fd, int joints = 8) {
  const char* motors[] = {"DM8009", "DM8009", "DM4340", "DM4340", "DM4310", "DM4310", "DM4310", "DM4310"};
  std::string y = "tick_rate_hz: 1000\nbuses:\n  - {name: arm, uri: 'loopback:damiao_test', bitrate_bps: 1000000";
  if (fd) y += ", data_bitrate_bps: 5000000";
  y += "}\njoints:\n";
  for (int j = 0; j < joints; ++j) {
    std::string name = "j";  // (not "j" + ...: GCC 12's -Wrestrict false positive)
    name += std::to_string(j + 1);
    y += joint_yaml(name, j + 1, 0x11 + j, motors[j]);
  }
  return y;
}

// A state reply as a drive writes it, built from the formula.
CanFrame reply_frame(std::uint32_t id, std::uint8_t byte0, double p, double v, double t, const Published& m,
                     std::uint8_t mos, std::uint8_t rotor, bool fd = false) {
  const std::uint32_t pu = to_uint(p, -m.p, m.p, 16), vu = to_uint(v, -m.v, m.v, 12), tu = to_uint(t, -m.t, m.t, 12);
  CanFrame f;
  f.id = id;
  f.len = 8;
  f.fd = fd;
  f.data = {byte0,
            static_cast<std::uint8_t>(pu >> 8),
            static_cast<std::uint8_t>(pu & 0xFF),
            static_cast<std::uint8_t>(vu >> 4),
            static_cast<std::uint8_t>(((vu & 0xF) << 4) | (tu >> 8)),
            static_cast<std::uint8_t>(tu & 0xFF),
            mos,
            rotor};
  return f;
}

std::string error_of(const std::string& yaml) {
  try {
    parse_joint_map(yaml, "c.yaml");
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(DamiaoCodec, MotorTableIsThePublishedOne) {
  ASSERT_EQ(damiao::motor_types().size(), std::size(kPublished));
  for (const Published& m : kPublished) {
    const auto t = damiao::find_motor_type(m.name);
    ASSERT_TRUE(t) << m.name;
    EXPECT_EQ(t->pmax_rad, m.p) << m.name;
    EXPECT_EQ(t->vmax_rad_s, m.v) << m.name;
    EXPECT_EQ(t->tmax_Nm, m.t) << m.name;
  }
  EXPECT_FALSE(damiao::find_motor_type("DM4311"));
}

// Every motor type, torques across and beyond ±TMAX, kd 1.25: the bytes of
// the published layout (p 16, v 12, kp 12, kd 12, t 12 bits, big-endian).
TEST(DamiaoCodec, TorqueCommandPackingPerMotorType) {
  for (const Published& m : kPublished) {
    const MitRanges r = damiao::ranges_of(*damiao::find_motor_type(m.name));
    const DamiaoMotorProtocol proto(3, 0x13, r, {}, 1.25);
    for (const double tau : {-m.t * 2.0, -m.t, -0.37 * m.t, 0.0, 0.001, 0.5 * m.t, m.t, 3.0 * m.t}) {
      CanFrame f;
      const CommandStatus s = proto.encode_torque(tau, f);
      EXPECT_EQ(s, std::abs(tau) > m.t ? CommandStatus::kClamped : CommandStatus::kOk) << m.name << " " << tau;
      const std::uint32_t p = to_uint(0.0, -m.p, m.p, 16), v = to_uint(0.0, -m.v, m.v, 12);
      const std::uint32_t kp = 0, kd = to_uint(1.25, 0.0, 5.0, 12), t = to_uint(tau, -m.t, m.t, 12);
      const std::array<std::uint8_t, 8> want = {
          static_cast<std::uint8_t>(p >> 8), static_cast<std::uint8_t>(p & 0xFF), static_cast<std::uint8_t>(v >> 4),
          static_cast<std::uint8_t>(((v & 0xF) << 4) | (kp >> 8)), static_cast<std::uint8_t>(kp & 0xFF),
          static_cast<std::uint8_t>(kd >> 4), static_cast<std::uint8_t>(((kd & 0xF) << 4) | (t >> 8)),
          static_cast<std::uint8_t>(t & 0xFF)};
      EXPECT_EQ(f.id, 3u);
      ASSERT_EQ(f.len, 8);
      EXPECT_FALSE(f.fd);
      for (int i = 0; i < 8; ++i) EXPECT_EQ(f.data[i], want[i]) << m.name << " tau " << tau << " byte " << i;
    }
  }
}

// A DM4340 command with every field: 16 / 12-bit fields at the manual's places.
TEST(DamiaoCodec, FullCommandAndSpecialFrames) {
  const Published& m = kPublished[2];
  const MitRanges r = damiao::ranges_of(*damiao::find_motor_type(m.name));
  MitCommand c;
  c.position_rad = 1.5;
  c.velocity_rad_s = -2.0;
  c.kp_Nm_per_rad = 40.0;
  c.kd_Nm_s_per_rad = 0.8;
  c.torque_Nm = -7.5;
  CanFrame f;
  ASSERT_EQ(damiao::DamiaoCodec::encode_command(0x104, c, r, {true, true}, f), EncodeStatus::kOk);
  const std::uint32_t p = to_uint(1.5, -12.5, 12.5, 16), v = to_uint(-2.0, -10, 10, 12), kp = to_uint(40, 0, 500, 12),
                      kd = to_uint(0.8, 0, 5, 12), t = to_uint(-7.5, -28, 28, 12);
  EXPECT_EQ(f.id, 0x104u);
  EXPECT_TRUE(f.fd);
  EXPECT_EQ(f.fd_flags, kFdFlagBrs);
  EXPECT_EQ((f.data[0] << 8) | f.data[1], static_cast<int>(p));
  EXPECT_EQ((f.data[2] << 4) | (f.data[3] >> 4), static_cast<int>(v));
  EXPECT_EQ(((f.data[3] & 0xF) << 8) | f.data[4], static_cast<int>(kp));
  EXPECT_EQ((f.data[5] << 4) | (f.data[6] >> 4), static_cast<int>(kd));
  EXPECT_EQ(((f.data[6] & 0xF) << 8) | f.data[7], static_cast<int>(t));
  const DamiaoMotorProtocol proto(5, 0x15, r, {}, 0.0);
  std::array<CanFrame, 2> out{};
  ASSERT_EQ(proto.enable_frames(out, nullptr, 0), 1u);
  EXPECT_EQ(out[0].id, 5u);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(out[0].data[i], 0xFF);
  EXPECT_EQ(out[0].data[7], 0xFC);
  ASSERT_EQ(proto.disable_frames(out), 1u);
  EXPECT_EQ(out[0].data[7], 0xFD);
  ASSERT_EQ(proto.set_zero_frames(out), 1u);
  EXPECT_EQ(out[0].data[7], 0xFE);
}

// Every status nibble 0..F, both temperatures, the values of the formula.
TEST(DamiaoProtocol, ReplyWithEveryStatusCode) {
  JointBusMap map(parse_joint_map(openarm_map(true), "openarm.yaml"));
  const Published& m = kPublished[2];  // joint 3: DM4340, ESC 3, master 0x13
  const char* names[16] = {"disabled",       "enabled",        "unknown status",       "unknown status",
                           "unknown status", "unknown status", "unknown status",       "unknown status",
                           "over-voltage",   "under-voltage",  "over-current",         "MOS over-temperature",
                           "coil over-temperature", "communication lost", "overload", "unknown status"};
  for (std::uint8_t status = 0; status < 16; ++status) {
    const std::uint64_t tick = 10u + status;
    map.decode(reply_frame(0x13, static_cast<std::uint8_t>((status << 4) | 3), 0.75, -1.5, 4.0, m,
                           static_cast<std::uint8_t>(30 + status), static_cast<std::uint8_t>(50 + status)),
               tick);
    const JointFeedback& f = map.feedback(2);
    ASSERT_EQ(f.rx_tick, tick) << int(status);
    EXPECT_TRUE(f.has_status);
    EXPECT_EQ(f.status_word, status);
    EXPECT_EQ(f.operational, status == 1) << int(status);
    EXPECT_EQ(f.error_code, (status == 0 || status == 1) ? 0 : status) << int(status);
    EXPECT_EQ(map.drive_status_fault(2), status != 1) << int(status);
    EXPECT_EQ(map.protocol(2).status_name(f.error_code, f.status_word), names[status]);
    EXPECT_DOUBLE_EQ(f.temperature_C, 30.0 + status);
    EXPECT_TRUE(f.has_rotor_temperature);
    EXPECT_DOUBLE_EQ(f.rotor_temperature_C, 50.0 + status);
    EXPECT_DOUBLE_EQ(f.position_rad, to_real(to_uint(0.75, -12.5, 12.5, 16), -12.5, 12.5, 16));
    EXPECT_DOUBLE_EQ(f.velocity_rad_s, to_real(to_uint(-1.5, -10, 10, 12), -10, 10, 12));
    EXPECT_DOUBLE_EQ(f.torque_Nm, to_real(to_uint(4.0, -28, 28, 12), -28, 28, 12));
  }
  EXPECT_EQ(map.counters(2).drive_faults, 14u);  // all but 0 and 1
  EXPECT_DOUBLE_EQ(map.counters(2).max_temperature_C, 45.0);
  EXPECT_DOUBLE_EQ(map.counters(2).max_rotor_temperature_C, 65.0);
}

// The reply id routes; byte 0's low nibble (ESC id & 0xF) may say anything.
TEST(DamiaoProtocol, RoutedByReplyIdNotByByteZero) {
  JointBusMap map(parse_joint_map(openarm_map(false), "openarm.yaml"), BudgetPolicy::kWarnOnly);
  // From joint 6's master id 0x16, low nibble claiming ESC 2; status enabled.
  map.decode(reply_frame(0x16, 0x12, 0.1, 0.0, 0.0, kPublished[0], 25, 26), 1);
  EXPECT_TRUE(map.feedback(5).received);
  EXPECT_FALSE(map.feedback(1).received);
  EXPECT_DOUBLE_EQ(map.feedback(5).position_rad, to_real(to_uint(0.1, -12.5, 12.5, 16), -12.5, 12.5, 16));
  // The ESC id 0x02 is not a reply id: not feedback of anyone.
  map.decode(reply_frame(0x02, 0x12, 0.1, 0.0, 0.0, kPublished[0], 25, 26), 1);
  EXPECT_EQ(map.bus_counters(0).unknown_id, 1u);
  // A register reply from the master id is not a state reply.
  CanFrame reg;
  reg.id = 0x16;
  reg.len = 8;
  reg.data = {0x06, 0x00, 0x33, 21, 0, 0, 0x48, 0x41};
  map.decode(reg, 2);
  EXPECT_EQ(map.feedback(5).rx_tick, 1u);
  // Too short from the right id: wrong length on that joint.
  CanFrame shorty = reply_frame(0x16, 0x16, 0, 0, 0, kPublished[0], 0, 0);
  shorty.len = 6;
  map.decode(shorty, 3);
  EXPECT_EQ(map.counters(5).wrong_length, 1u);
}

// On an FD bus commands go FD with BRS; replies count whether FD or classical.
TEST(DamiaoProtocol, FdCommandsAndRepliesOfEitherKind) {
  JointBusMap map(parse_joint_map(openarm_map(true), "openarm.yaml"));
  std::array<double, 8> tau{};
  std::array<CanFrame, 16> out{};
  ASSERT_EQ(map.encode_torques(tau, out), 8u);
  for (int j = 0; j < 8; ++j) {
    EXPECT_TRUE(out[j].fd);
    EXPECT_EQ(out[j].fd_flags, kFdFlagBrs);
    EXPECT_EQ(out[j].id, static_cast<std::uint32_t>(j + 1));
  }
  map.decode(reply_frame(0x11, 0x11, 0, 0, 0, kPublished[6], 20, 21, true), 1);
  map.decode(reply_frame(0x12, 0x12, 0, 0, 0, kPublished[6], 20, 21, false), 1);
  EXPECT_TRUE(map.feedback(0).fd);
  EXPECT_FALSE(map.feedback(1).fd);
  EXPECT_EQ(map.counters(0).replies_fd, 1u);
  EXPECT_EQ(map.counters(1).replies_fd, 0u);
  EXPECT_EQ(map.counters(1).replies, 1u);
  // Classical bus: classical commands.
  JointBusMap classical(parse_joint_map(openarm_map(false, 3), "openarm.yaml"), BudgetPolicy::kWarnOnly);
  std::array<double, 3> t3{};
  ASSERT_EQ(classical.encode_torques(t3, out), 3u);
  EXPECT_FALSE(out[0].fd);
}

TEST(DamiaoProtocol, PerTickCallsDoNotAllocate) {
  JointBusMap map(parse_joint_map(openarm_map(true), "openarm.yaml"));
  std::array<double, 8> tau{1, 2, 3, 4, 1, 1, 1, 1};
  std::array<CanFrame, 16> out{};
  const CanFrame r = reply_frame(0x13, 0x13, 0.2, 0.1, 1.0, kPublished[2], 30, 31, true);
  stiffrt::test::AllocationCounter counter;
  for (std::uint64_t t = 0; t < 100; ++t) {
    map.encode_torques(tau, out);
    map.decode(r, t);
    map.update_freshness(t);
    (void)map.drive_status_fault(2);
  }
  EXPECT_EQ(counter.count(), 0u);
}

TEST(DamiaoRegisters, ReadWriteSaveRefreshFrames) {
  using damiao::DamiaoCodec;
  CanFrame f;
  DamiaoCodec::encode_register_read(0x0103, 23, f);
  EXPECT_EQ(f.id, 0x7FFu);
  EXPECT_FALSE(f.fd);
  const std::array<std::uint8_t, 8> read = {0x03, 0x01, 0x33, 23, 0, 0, 0, 0};
  for (int i = 0; i < 8; ++i) EXPECT_EQ(f.data[i], read[i]);
  // Float register (TMAX 28.0): IEEE bits little-endian in D4..D7.
  DamiaoCodec::encode_register_write(3, 23, 28.0, f);
  float v = 28.0f;
  std::uint8_t bits[4];
  std::memcpy(bits, &v, 4);
  EXPECT_EQ(f.data[2], 0x55);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(f.data[4 + i], bits[i]);
  // uint32 register (MST_ID 0x13).
  DamiaoCodec::encode_register_write(3, 7, 0x13, f);
  EXPECT_EQ(f.data[3], 7);
  EXPECT_EQ(f.data[4], 0x13);
  EXPECT_EQ(f.data[5] | f.data[6] | f.data[7], 0);
  DamiaoCodec::encode_save(3, f);
  EXPECT_EQ(f.data[0], 3);
  EXPECT_EQ(f.data[2], 0xAA);
  DamiaoCodec::encode_refresh(3, f);
  EXPECT_EQ(f.data[2], 0xCC);
  // Replies: a float and a uint32 register, decoded by the RID's type.
  CanFrame reply;
  reply.id = 0x13;
  reply.len = 8;
  reply.data = {0x03, 0x00, 0x33, 23, bits[0], bits[1], bits[2], bits[3]};
  damiao::RegisterFrame r;
  ASSERT_TRUE(DamiaoCodec::decode_register(reply, r));
  EXPECT_EQ(r.esc_id, 3);
  EXPECT_EQ(r.rid, 23);
  EXPECT_DOUBLE_EQ(r.value(), 28.0);
  reply.data = {0x03, 0x00, 0x33, 10, 1, 0, 0, 0};
  ASSERT_TRUE(DamiaoCodec::decode_register(reply, r));
  EXPECT_DOUBLE_EQ(r.value(), 1.0);  // CTRL_MODE 1 = MIT
  for (int rid = 0; rid < 82; ++rid) {
    const bool u32 = (rid >= 7 && rid <= 10) || (rid >= 13 && rid <= 16) || rid == 35 || rid == 36;
    EXPECT_EQ(damiao::rid_is_uint32(static_cast<std::uint8_t>(rid)), u32) << rid;
  }
  reply.data[2] = 0x44;
  EXPECT_FALSE(DamiaoCodec::decode_register(reply, r));
}

TEST(DamiaoJointMap, KeysAndErrors) {
  const std::string head = "buses:\n  - {name: arm, uri: 'loopback:x'}\njoints:\n";
  // ranges override the motor table, key by key.
  const JointMapConfig c = parse_joint_map(
      head + joint_yaml("a", 1, 0x11, "DM4340", ", ranges: {velocity_min_rad_s: -8, velocity_max_rad_s: 8}"), "c.yaml");
  EXPECT_EQ(c.joints[0].motor, "DM4340");
  EXPECT_EQ(c.joints[0].reply_id, 0x11u);
  EXPECT_EQ(c.joints[0].ranges.velocity_max_rad_s, 8.0);
  EXPECT_EQ(c.joints[0].ranges.torque_max_Nm, 28.0);
  EXPECT_EQ(c.joints[0].ranges.position_max_rad, 12.5);
  EXPECT_NE(error_of(head + joint_yaml("a", 1, 0x11, "DM4311")).find("joints[0].motor (joint 1): value 'DM4311'"),
            std::string::npos);
  EXPECT_NE(error_of(head + "  - {name: a, bus: arm, protocol: damiao, motor: DM4310, drive_id: 1}\n")
                .find("joints[0].reply_id"),
            std::string::npos);
  EXPECT_NE(error_of(head + "  - {name: a, bus: arm, protocol: damiao, reply_id: 17, drive_id: 1}\n")
                .find("joints[0].motor"),
            std::string::npos);
  EXPECT_NE(error_of(head + joint_yaml("a", 1, 1, "DM4310")).find("reply_id"), std::string::npos);
  EXPECT_NE(error_of(head + joint_yaml("a", 1, 0x11, "DM4310") + joint_yaml("b", 2, 0x11, "DM4310"))
                .find("joints[0].reply_id (joint 1): value '17': expected a reply id not used by another joint on bus arm "
                      "(joint 2 b has it)"),
            std::string::npos);
  EXPECT_NE(error_of(head + joint_yaml("a", 1, 0x11, "DM4310") + joint_yaml("b", 0x11, 0x12, "DM4310"))
                .find("no drive_id on bus arm"),
            std::string::npos);
  EXPECT_NE(error_of(head + joint_yaml("a", 1, 0x7FF, "DM4310")).find("0x7FF is the register id"), std::string::npos);
  EXPECT_NE(error_of(head + joint_yaml("a", 1, 0x11, "DM4310", ", reply_len: 6")).find("no such key for protocol damiao"),
            std::string::npos);
  EXPECT_NE(error_of(head + "  - {name: a, bus: arm, drive_id: 1, motor: DM4310}\n").find("damiao only"),
            std::string::npos);
  EXPECT_NE(error_of("buses:\n  - {name: arm, uri: 'loopback:x', data_bitrate_bps: 500000}\njoints:\n" +
                     joint_yaml("a", 1, 0x11, "DM4310"))
                .find("buses[0].data_bitrate_bps: value '500000'"),
            std::string::npos);
}
