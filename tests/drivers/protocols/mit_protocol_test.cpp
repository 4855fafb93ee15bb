// MIT motor-mode codec: golden bytes from docs/can-and-drivers.md annotated by hand,
// properties of the float/uint packing, clamping and the collision cap.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "alloc_counter.hpp"
#include "stiffrt/drivers/protocols/mit/mit_protocol.hpp"

using namespace stiffrt::drivers;

namespace {
CanFrame frame_of(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
  CanFrame f;
  f.id = id;
  f.len = static_cast<std::uint8_t>(bytes.size());
  std::size_t i = 0;
  for (auto b : bytes) f.data[i++] = b;
  return f;
}
const MitRanges kCheetah{};  // defaults are the Mini Cheetah ranges
}  // namespace

// All-zero command, Mini Cheetah ranges: p = 0 -> (12.5 * 65535 / 25) = 32767.5
// truncated to 0x7FFF; v = 0 -> 2047.5 -> 0x7FF; kp = kd = 0 -> 0x000;
// t = 0 -> 0x7FF.  Bytes: 7F FF | 7F | F0 (v low nibble F, kp high 0) | 00 | 00 | 07 (kd low 0, t high 7) | FF.
TEST(MitCodec, AllZeroCommandMatchesTheReferenceBytes) {
  CanFrame f;
  EXPECT_EQ(MitCodec::encode_command(MitCommand{1, 0, 0, 0, 0, 0}, kCheetah, f), EncodeStatus::kOk);
  const std::uint8_t expected[8] = {0x7F, 0xFF, 0x7F, 0xF0, 0x00, 0x00, 0x07, 0xFF};
  EXPECT_EQ(f.id, 1u);
  ASSERT_EQ(f.len, 8);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(f.data[static_cast<std::size_t>(i)], expected[i]) << "byte " << i;
  EXPECT_FALSE(f.extended);
}

// Every field at its maximum -> p 0xFFFF, v 0xFFF, kp 0xFFF, kd 0xFFF, t 0xFFF.
// That would read FF FF FF FF FF FF FF FF; t is capped at 0xFFB -> last byte FB.
TEST(MitCodec, AllMaximumCommandCapsTheTorqueCodeBelowTheSpecialFrames) {
  CanFrame f;
  MitCommand c{5, 12.5, 65.0, 500.0, 5.0, 18.0};
  MitCodec::encode_command(c, kCheetah, f);
  const std::uint8_t expected[8] = {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFB};
  for (int i = 0; i < 8; ++i) EXPECT_EQ(f.data[static_cast<std::size_t>(i)], expected[i]) << "byte " << i;
  EXPECT_FALSE(MitCodec::special_kind(f).has_value());
  // With one field below maximum the torque code is not capped.
  c.kd_Nm_s_per_rad = 4.0;
  MitCodec::encode_command(c, kCheetah, f);
  EXPECT_EQ(((f.data[6] & 0xF) << 8) | f.data[7], 0xFFF);
}

// Hand-built command: p = -12.5 (0x0000), v = +65 (0xFFF), kp = 0 (0x000),
// kd = 5 (0xFFF), t = -18 (0x000): 00 00 | FF | F0 | 00 | FF | F0 | 00.
TEST(MitCodec, FieldsLandInTheDocumentedBitPositions) {
  CanFrame f;
  MitCodec::encode_command(MitCommand{3, -12.5, 65.0, 0.0, 5.0, -18.0}, kCheetah, f);
  const std::uint8_t expected[8] = {0x00, 0x00, 0xFF, 0xF0, 0x00, 0xFF, 0xF0, 0x00};
  for (int i = 0; i < 8; ++i) EXPECT_EQ(f.data[static_cast<std::size_t>(i)], expected[i]) << "byte " << i;
}

// Reply 01 7F FF 7F F7 FF: id 1, p 0x7FFF, v 0x7FF, i 0x7FF.
// p = 32767 * 25 / 65535 - 12.5 = -1.9074e-4; v = 2047 * 130 / 4095 - 65 = -0.015873;
// t = 2047 * 36 / 4095 - 18 = -0.0043956.
TEST(MitCodec, ReferenceReplyDecodesToTheDocumentedValues) {
  MitReply r;
  ASSERT_EQ(MitCodec::decode_reply(frame_of(0, {0x01, 0x7F, 0xFF, 0x7F, 0xF7, 0xFF}), kCheetah, r), DecodeStatus::kOk);
  EXPECT_EQ(r.drive_id, 1);
  EXPECT_NEAR(r.position_rad, -1.907e-4, 1e-7);
  EXPECT_NEAR(r.velocity_rad_s, -0.015873, 1e-6);
  EXPECT_NEAR(r.torque_Nm, -0.0043956, 1e-7);
  EXPECT_FALSE(r.has_status);
}

// CubeMars 8-byte reply: byte 6 temperature, byte 7 error code (2 = over-current).
TEST(MitCodec, EightByteReplyCarriesTemperatureAndErrorCode) {
  MitRanges r = kCheetah;
  r.temperature_offset_C = -40.0;
  MitReply y;
  ASSERT_EQ(MitCodec::decode_reply(frame_of(0, {0x02, 0x00, 0x00, 0x00, 0x00, 0x00, 100, 2}), r, y), DecodeStatus::kOk);
  EXPECT_EQ(y.drive_id, 2);
  EXPECT_TRUE(y.has_status);
  EXPECT_DOUBLE_EQ(y.temperature_C, 60.0);
  EXPECT_EQ(y.fault, MitFault::kOverCurrent);
  EXPECT_DOUBLE_EQ(y.position_rad, -12.5);
  EXPECT_DOUBLE_EQ(y.torque_Nm, -18.0);
  ASSERT_EQ(MitCodec::decode_reply(frame_of(0, {0x02, 0, 0, 0, 0, 0, 0, 9}), r, y), DecodeStatus::kOk);
  EXPECT_EQ(y.fault, MitFault::kUnknown);
}

// Current bgkatz motorcontrol (Core/Src/can.c pack_reply) sends 7 bytes:
// bytes 0..5 as ever, byte 6 = float_to_uint(vb, VB_MIN 0, VB_MAX 40, 8),
// truncating: (int)(vb * 255 / 40). Vectors worked by hand from that packing,
// with the Mini Cheetah ranges for p, v, t.
TEST(MitCodec, SevenByteReplyCarriesTheBusVoltageAsBgkatzPacksIt) {
  MitReply y;
  // The reference reply plus vb = 24 V: 24 * 255 / 40 = 153.0 -> 0x99.
  ASSERT_EQ(MitCodec::decode_reply(frame_of(0, {0x01, 0x7F, 0xFF, 0x7F, 0xF7, 0xFF, 0x99}), kCheetah, y),
            DecodeStatus::kOk);
  EXPECT_EQ(y.drive_id, 1);
  EXPECT_NEAR(y.position_rad, 32767.0 * 25.0 / 65535.0 - 12.5, 1e-12);
  EXPECT_NEAR(y.velocity_rad_s, 2047.0 * 130.0 / 4095.0 - 65.0, 1e-12);
  EXPECT_NEAR(y.torque_Nm, 2047.0 * 36.0 / 4095.0 - 18.0, 1e-12);
  EXPECT_TRUE(y.has_bus_voltage);
  EXPECT_DOUBLE_EQ(y.bus_voltage_V, 24.0);
  EXPECT_FALSE(y.has_status);
  EXPECT_EQ(y.fault, MitFault::kNone);
  // 12 V: 12 * 255 / 40 = 76.5 -> 76 = 0x4C -> 76 * 40 / 255 V.
  ASSERT_EQ(MitCodec::decode_reply(frame_of(0, {0x01, 0x7F, 0xFF, 0x7F, 0xF7, 0xFF, 0x4C}), kCheetah, y),
            DecodeStatus::kOk);
  EXPECT_DOUBLE_EQ(y.bus_voltage_V, 76.0 * 40.0 / 255.0);
  // The range ends: 0x00 = 0 V, 0xFF = 40 V.
  ASSERT_EQ(MitCodec::decode_reply(frame_of(0, {0x01, 0, 0, 0, 0, 0, 0xFF}), kCheetah, y), DecodeStatus::kOk);
  EXPECT_DOUBLE_EQ(y.bus_voltage_V, 40.0);
  // The encoder (the simulated drive) packs the same bytes.
  MitReply r;
  r.drive_id = 1;
  r.position_rad = 32767.0 * 25.0 / 65535.0 - 12.5;
  r.velocity_rad_s = 2047.0 * 130.0 / 4095.0 - 65.0;
  r.torque_Nm = 2047.0 * 36.0 / 4095.0 - 18.0;
  r.bus_voltage_V = 12.0;
  CanFrame f;
  ASSERT_EQ(MitCodec::encode_reply(r, kCheetah, 0, 7, f), EncodeStatus::kOk);
  ASSERT_EQ(f.len, 7);
  EXPECT_EQ(f.data[6], 0x4C);
  // A 6- or 8-byte reply has no bus voltage.
  ASSERT_EQ(MitCodec::decode_reply(frame_of(0, {0x01, 0x7F, 0xFF, 0x7F, 0xF7, 0xFF}), kCheetah, y), DecodeStatus::kOk);
  EXPECT_FALSE(y.has_bus_voltage);
  ASSERT_EQ(MitCodec::decode_reply(frame_of(0, {0x01, 0x7F, 0xFF, 0x7F, 0xF7, 0xFF, 0x99, 0}), kCheetah, y),
            DecodeStatus::kOk);
  EXPECT_FALSE(y.has_bus_voltage);
  EXPECT_TRUE(y.has_status);
  // Another voltage range from config (a 48 V drive build).
  MitRanges hv = kCheetah;
  hv.bus_voltage_max_V = 60.0;
  ASSERT_EQ(MitCodec::decode_reply(frame_of(0, {0x01, 0, 0, 0, 0, 0, 0x88}), hv, y), DecodeStatus::kOk);
  EXPECT_DOUBLE_EQ(y.bus_voltage_V, 136.0 * 60.0 / 255.0);
}

TEST(MitCodec, WrongLengthsAndKindsAreRejected) {
  MitReply y;
  for (std::uint8_t len : {0, 1, 5}) {
    CanFrame f;
    f.len = len;
    EXPECT_EQ(MitCodec::decode_reply(f, kCheetah, y), DecodeStatus::kWrongLength) << int(len);
  }
  CanFrame f = frame_of(0, {1, 2, 3, 4, 5, 6});
  f.extended = true;
  EXPECT_EQ(MitCodec::decode_reply(f, kCheetah, y), DecodeStatus::kWrongKind);
  f.extended = false;
  f.rtr = true;
  EXPECT_EQ(MitCodec::decode_reply(f, kCheetah, y), DecodeStatus::kWrongKind);
  MitCommand c;
  EXPECT_EQ(MitCodec::decode_command(frame_of(1, {1, 2, 3}), kCheetah, c), DecodeStatus::kWrongLength);
}

TEST(MitCodec, SpecialFramesHaveTheDocumentedBytes) {
  const std::pair<MitSpecial, std::uint8_t> cases[] = {
      {MitSpecial::kEnterMotorMode, 0xFC}, {MitSpecial::kExitMotorMode, 0xFD}, {MitSpecial::kSetZero, 0xFE}};
  for (auto [kind, tail] : cases) {
    CanFrame f;
    MitCodec::encode_special(7, kind, f);
    EXPECT_EQ(f.id, 7u);
    ASSERT_EQ(f.len, 8);
    for (int i = 0; i < 7; ++i) EXPECT_EQ(f.data[static_cast<std::size_t>(i)], 0xFF);
    EXPECT_EQ(f.data[7], tail);
    ASSERT_TRUE(MitCodec::special_kind(f).has_value());
    EXPECT_EQ(*MitCodec::special_kind(f), kind);
    MitCommand c;
    EXPECT_EQ(MitCodec::decode_command(f, kCheetah, c), DecodeStatus::kSpecial);
  }
}

// Property: encode -> decode returns each field within one quantisation step
// (span / (2^bits - 1)), for random in-range values and other motor ranges.
TEST(MitCodec, CommandRoundTripIsWithinOneQuantisationStep) {
  std::mt19937 rng(42);
  MitRanges ak70;
  ak70.velocity_min_rad_s = -50;
  ak70.velocity_max_rad_s = 50;
  ak70.torque_min_Nm = -25;
  ak70.torque_max_Nm = 25;
  for (const MitRanges& r : {kCheetah, ak70}) {
    auto uni = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
    for (int k = 0; k < 2000; ++k) {
      MitCommand c{9, uni(r.position_min_rad, r.position_max_rad), uni(r.velocity_min_rad_s, r.velocity_max_rad_s),
                   uni(r.kp_min_Nm_per_rad, r.kp_max_Nm_per_rad), uni(r.kd_min_Nm_s_per_rad, r.kd_max_Nm_s_per_rad),
                   uni(r.torque_min_Nm, r.torque_max_Nm)};
      CanFrame f;
      ASSERT_EQ(MitCodec::encode_command(c, r, f), EncodeStatus::kOk);
      MitCommand d;
      ASSERT_EQ(MitCodec::decode_command(f, r, d), DecodeStatus::kOk);
      EXPECT_EQ(d.drive_id, 9);
      EXPECT_NEAR(d.position_rad, c.position_rad, (r.position_max_rad - r.position_min_rad) / 65535.0);
      EXPECT_NEAR(d.velocity_rad_s, c.velocity_rad_s, (r.velocity_max_rad_s - r.velocity_min_rad_s) / 4095.0);
      EXPECT_NEAR(d.kp_Nm_per_rad, c.kp_Nm_per_rad, (r.kp_max_Nm_per_rad - r.kp_min_Nm_per_rad) / 4095.0);
      EXPECT_NEAR(d.kd_Nm_s_per_rad, c.kd_Nm_s_per_rad, (r.kd_max_Nm_s_per_rad - r.kd_min_Nm_s_per_rad) / 4095.0);
      EXPECT_NEAR(d.torque_Nm, c.torque_Nm, (r.torque_max_Nm - r.torque_min_Nm) / 4095.0);
      // Truncation: the decoded value never exceeds the commanded one.
      EXPECT_LE(d.torque_Nm, c.torque_Nm + 1e-12);
    }
  }
}

TEST(MitCodec, ReplyRoundTripIsWithinOneQuantisationStep) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> p(-12.5, 12.5), v(-65, 65), t(-18, 18);
  for (int k = 0; k < 2000; ++k) {
    MitReply y;
    y.drive_id = 4;
    y.position_rad = p(rng);
    y.velocity_rad_s = v(rng);
    y.torque_Nm = t(rng);
    y.temperature_C = 37;
    y.error_code = 3;
    CanFrame f;
    ASSERT_EQ(MitCodec::encode_reply(y, kCheetah, 0, k % 2 == 0 ? 8 : 6, f), EncodeStatus::kOk);
    MitReply d;
    ASSERT_EQ(MitCodec::decode_reply(f, kCheetah, d), DecodeStatus::kOk);
    EXPECT_EQ(d.drive_id, 4);
    EXPECT_NEAR(d.position_rad, y.position_rad, 25.0 / 65535.0);
    EXPECT_NEAR(d.velocity_rad_s, y.velocity_rad_s, 130.0 / 4095.0);
    EXPECT_NEAR(d.torque_Nm, y.torque_Nm, 36.0 / 4095.0);
    if (k % 2 == 0) {
      EXPECT_DOUBLE_EQ(d.temperature_C, 37.0);
      EXPECT_EQ(d.fault, MitFault::kOverVoltage);
    }
  }
}

// Out-of-range values clamp to the range ends (drives do not clamp).
TEST(MitCodec, OutOfRangeCommandsClampToTheRangeEnds) {
  CanFrame f;
  EXPECT_EQ(MitCodec::encode_command(MitCommand{1, 100.0, -1000.0, 900.0, -1.0, 50.0}, kCheetah, f),
            EncodeStatus::kClamped);
  MitCommand d;
  ASSERT_EQ(MitCodec::decode_command(f, kCheetah, d), DecodeStatus::kOk);
  EXPECT_DOUBLE_EQ(d.position_rad, 12.5);
  EXPECT_DOUBLE_EQ(d.velocity_rad_s, -65.0);
  EXPECT_DOUBLE_EQ(d.kp_Nm_per_rad, 500.0);
  EXPECT_DOUBLE_EQ(d.kd_Nm_s_per_rad, 0.0);
  EXPECT_DOUBLE_EQ(d.torque_Nm, 18.0);
}

// NaN anywhere: the safe reaction is a limp command (zero gains, ~zero torque).
TEST(MitCodec, NonFiniteCommandBecomesALimpCommand) {
  CanFrame f;
  EXPECT_EQ(MitCodec::encode_command(MitCommand{1, 0.0, 0.0, 10.0, 1.0, std::nan("")}, kCheetah, f),
            EncodeStatus::kNonFinite);
  MitCommand d;
  ASSERT_EQ(MitCodec::decode_command(f, kCheetah, d), DecodeStatus::kOk);
  EXPECT_DOUBLE_EQ(d.kp_Nm_per_rad, 0.0);
  EXPECT_DOUBLE_EQ(d.kd_Nm_s_per_rad, 0.0);
  EXPECT_NEAR(d.torque_Nm, 0.0, 36.0 / 4095.0);
}

TEST(MitCodec, RangeCheckNamesTheBadRange) {
  MitRanges r;
  EXPECT_TRUE(check_ranges(r).empty());
  r.torque_min_Nm = 5;
  r.torque_max_Nm = 5;
  EXPECT_NE(check_ranges(r).find("torque"), std::string_view::npos);
  r = MitRanges{};
  r.kp_max_Nm_per_rad = std::nan("");
  EXPECT_NE(check_ranges(r).find("kp"), std::string_view::npos);
}

TEST(MitCodec, EncodeAndDecodeDoNotAllocate) {
  CanFrame f;
  MitReply y;
  MitCommand c;
  stiffrt::test::AllocationCounter counter;
  for (int k = 0; k < 100; ++k) {
    MitCodec::encode_command(MitCommand{1, 0.1 * k, 1, 2, 0.1, 0.5}, kCheetah, f);
    MitCodec::decode_command(f, kCheetah, c);
    MitCodec::encode_reply(y, kCheetah, 0, 8, f);
    MitCodec::decode_reply(f, kCheetah, y);
  }
  EXPECT_EQ(counter.count(), 0u);
}
