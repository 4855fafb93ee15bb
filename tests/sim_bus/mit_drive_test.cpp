// The emulated MIT drive against the drive law written out here, and its
// motor-mode, reply and watchdog behaviour.
#include <gtest/gtest.h>

#include <cmath>

#include "stiffrt/drivers/protocols/mit/mit_protocol.hpp"
#include "stiffrt/sim_bus/mit_drive.hpp"

namespace stiffrt::sim_bus {
namespace {

using drivers::CanFrame;
using drivers::MitCodec;
using drivers::MitSpecial;

drivers::JointConfig geared_joint() {
  drivers::JointConfig j;
  j.drive_id = 3;
  j.direction = -1;
  j.gear_ratio = 2.0;
  j.zero_offset_rad = 0.3;
  return j;
}

CanFrame special(std::uint8_t id, MitSpecial kind) {
  CanFrame f;
  MitCodec::encode_special(id, kind, f);
  return f;
}

// τ_joint = d·g·clamp(kp (p_des − p_m) + kd (v_des − v_m) + τ_ff) with
// p_m = d·g·q + offset and v_m = d·g·q̇, using the command as it arrives on
// the wire (decoded here with the protocol's own uint_to_float).
TEST(MitDrive, LawMatchesTheMitFormulaInMotorSpace) {
  const drivers::JointConfig jc = geared_joint();
  MitDrive drive(jc, 0, 10);
  CanFrame reply;
  drive.handle(special(3, MitSpecial::kEnterMotorMode), {}, reply);
  ASSERT_TRUE(drive.motor_mode());
  drivers::MitCommand cmd{3, 1.1, -0.7, 40.0, 1.5, 2.0};
  CanFrame frame;
  MitCodec::encode_command(cmd, jc.ranges, frame);
  drive.handle(frame, {}, reply);
  // Decode the wire fields by hand from the docs/can-and-drivers.md bit layout.
  const auto& d = frame.data;
  const std::uint32_t p = (d[0] << 8) | d[1];
  const std::uint32_t v = (d[2] << 4) | (d[3] >> 4);
  const std::uint32_t kp = ((d[3] & 0xF) << 8) | d[4];
  const std::uint32_t kd = (d[5] << 4) | (d[6] >> 4);
  const std::uint32_t t = ((d[6] & 0xF) << 8) | d[7];
  const auto& r = jc.ranges;
  const double p_des = p * (r.position_max_rad - r.position_min_rad) / 65535.0 + r.position_min_rad;
  const double v_des = v * (r.velocity_max_rad_s - r.velocity_min_rad_s) / 4095.0 + r.velocity_min_rad_s;
  const double kp_v = kp * (r.kp_max_Nm_per_rad - r.kp_min_Nm_per_rad) / 4095.0 + r.kp_min_Nm_per_rad;
  const double kd_v = kd * (r.kd_max_Nm_s_per_rad - r.kd_min_Nm_s_per_rad) / 4095.0 + r.kd_min_Nm_s_per_rad;
  const double t_ff = t * (r.torque_max_Nm - r.torque_min_Nm) / 4095.0 + r.torque_min_Nm;
  for (double q : {-0.4, 0.0, 0.25}) {
    for (double qd : {-1.0, 0.0, 0.6}) {
      const double pm = -2.0 * q + 0.3, vm = -2.0 * qd;
      const double tau_m = std::clamp(kp_v * (p_des - pm) + kd_v * (v_des - vm) + t_ff, -18.0, 18.0);
      EXPECT_NEAR(drive.joint_torque_Nm(q, qd), -2.0 * tau_m, 1e-9) << q << " " << qd;
    }
  }
  EXPECT_NEAR(p_des, 1.1, 25.0 / 65535.0);
}

TEST(MitDrive, NoTorqueOutsideMotorModeAndExitZeroesTheCommand) {
  const drivers::JointConfig jc = geared_joint();
  MitDrive drive(jc, 0, 10);
  CanFrame frame, reply;
  MitCodec::encode_command({3, 0.0, 0.0, 0.0, 0.0, 5.0}, jc.ranges, frame);
  drive.handle(frame, {}, reply);
  EXPECT_EQ(drive.joint_torque_Nm(0.0, 0.0), 0.0);
  EXPECT_EQ(drive.counters().ignored_commands, 1u);
  drive.handle(special(3, MitSpecial::kEnterMotorMode), {}, reply);
  drive.handle(frame, {}, reply);
  EXPECT_NEAR(drive.joint_torque_Nm(0.0, 0.0), -2.0 * 5.0, 36.0 / 4095.0);
  drive.handle(special(3, MitSpecial::kExitMotorMode), {}, reply);
  EXPECT_EQ(drive.joint_torque_Nm(0.0, 0.0), 0.0);
  EXPECT_FALSE(drive.motor_mode());
}

// The drive clips its own output at its torque range.
TEST(MitDrive, OutputClippedAtTheDriveTorqueRange) {
  drivers::JointConfig jc = geared_joint();
  MitDrive drive(jc, 0, 10);
  CanFrame frame, reply;
  drive.handle(special(3, MitSpecial::kEnterMotorMode), {}, reply);
  MitCodec::encode_command({3, 10.0, 0.0, 500.0, 0.0, 18.0}, jc.ranges, frame);
  drive.handle(frame, {}, reply);
  EXPECT_DOUBLE_EQ(drive.motor_torque_Nm(-10.0, 0.0), 18.0);
  EXPECT_DOUBLE_EQ(drive.joint_torque_Nm(0.0, 0.0), -36.0);
}

// Every frame is answered with position/velocity/torque in motor space; the
// host's decoder (drivers) gets back the joint measurement to codec resolution.
TEST(MitDrive, ReplyCarriesTheMeasurementInMotorSpace) {
  drivers::JointConfig jc = geared_joint();
  jc.reply_len = 8;
  MitDrive drive(jc, 0x10, 10);
  CanFrame reply;
  const JointMeasurement m{0.5, -0.8, 3.0};
  drive.handle(special(3, MitSpecial::kEnterMotorMode), m, reply);
  EXPECT_EQ(reply.id, 0x10u);
  EXPECT_EQ(reply.len, 8);
  drivers::MitReply r;
  ASSERT_EQ(MitCodec::decode_reply(reply, jc.ranges, r), drivers::DecodeStatus::kOk);
  EXPECT_EQ(r.drive_id, 3);
  EXPECT_NEAR(r.position_rad, -2.0 * 0.5 + 0.3, 25.0 / 65535.0);
  EXPECT_NEAR(r.velocity_rad_s, -2.0 * -0.8, 130.0 / 4095.0);
  EXPECT_NEAR(r.torque_Nm, -3.0 / 2.0, 36.0 / 4095.0);
  EXPECT_EQ(drive.counters().replies, 1u);
}

// Set zero: the current position reads as zero afterwards.
TEST(MitDrive, SetZeroMakesTheCurrentPositionZero) {
  drivers::JointConfig jc = geared_joint();
  MitDrive drive(jc, 0, 10);
  CanFrame reply;
  drive.handle(special(3, MitSpecial::kSetZero), {0.4, 0.0, 0.0}, reply);
  EXPECT_NEAR(drive.to_motor_position(0.4), 0.0, 1e-15);
}

// The watchdog zeroes the command after exactly watchdog_ticks ticks with no
// command, and a new command restores it.
TEST(MitDrive, WatchdogZeroesAfterTheConfiguredMisses) {
  drivers::JointConfig jc = geared_joint();
  MitDrive drive(jc, 0, 4);
  CanFrame frame, reply;
  drive.handle(special(3, MitSpecial::kEnterMotorMode), {}, reply);
  MitCodec::encode_command({3, 0.0, 0.0, 0.0, 0.0, 4.0}, jc.ranges, frame);
  drive.handle(frame, {}, reply);
  drive.end_tick();  // tick with a command
  for (int miss = 1; miss <= 3; ++miss) {
    drive.end_tick();
    EXPECT_NE(drive.joint_torque_Nm(0, 0), 0.0) << "after " << miss << " misses";
  }
  drive.end_tick();  // 4th miss
  EXPECT_EQ(drive.joint_torque_Nm(0, 0), 0.0);
  EXPECT_EQ(drive.counters().watchdog_trips, 1u);
  EXPECT_TRUE(drive.motor_mode());  // still enabled, just limp
  drive.handle(frame, {}, reply);
  drive.end_tick();
  EXPECT_NE(drive.joint_torque_Nm(0, 0), 0.0);
}

// A frame for this drive that is not a command (wrong length) is answered
// but changes nothing; frames for other ids are not addressed to it.
TEST(MitDrive, MalformedFrameIsAnsweredAndIgnored) {
  drivers::JointConfig jc = geared_joint();
  MitDrive drive(jc, 0, 4);
  CanFrame bad;
  bad.id = 3;
  bad.len = 5;
  EXPECT_TRUE(drive.addressed(bad));
  CanFrame reply;
  drive.handle(bad, {}, reply);
  EXPECT_EQ(drive.counters().malformed, 1u);
  EXPECT_EQ(drive.counters().replies, 1u);
  CanFrame other = bad;
  other.id = 4;
  EXPECT_FALSE(drive.addressed(other));
  other.id = 3;
  other.extended = true;
  EXPECT_FALSE(drive.addressed(other));
}

}  // namespace
}  // namespace stiffrt::sim_bus
