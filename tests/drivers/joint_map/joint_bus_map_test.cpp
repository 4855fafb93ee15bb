// Joint bus map: config parsing and its errors, joint <-> drive conversion,
// routing of replies, counters for everything unexpected, freshness, the bus
// budget, and allocation-free per-tick calls.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "alloc_counter.hpp"
#include "stiffrt/drivers/joint_map/bus_budget.hpp"
#include "stiffrt/drivers/joint_map/joint_bus_map.hpp"

using namespace stiffrt::drivers;

namespace {
const std::string kArm7 = STIFFRT_TEST_DATA_DIR "/arm7_three_buses.yaml";

CanFrame bytes(std::uint32_t id, std::initializer_list<std::uint8_t> b, std::uint8_t bus) {
  CanFrame f;
  f.id = id;
  f.bus = bus;
  f.len = static_cast<std::uint8_t>(b.size());
  std::size_t i = 0;
  for (auto x : b) f.data[i++] = x;
  return f;
}

std::string minimal(const std::string& joint_extra, const std::string& bus_extra = "") {
  return "buses:\n  - {name: a, uri: \"loopback:x\"" + bus_extra + "}\njoints:\n  - {bus: a, drive_id: 1" +
         joint_extra + "}\n";
}

std::string error_of(const std::string& yaml) {
  try {
    parse_joint_map(yaml, "arm.yaml");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(JointMapConfig, LoadsTheSevenJointExample) {
  const JointMapConfig c = load_joint_map(kArm7);
  ASSERT_EQ(c.buses.size(), 3u);
  ASSERT_EQ(c.joints.size(), 7u);
  EXPECT_EQ(c.joints[3].name, "elbow");
  EXPECT_EQ(c.joints[3].bus_index, 1u);
  EXPECT_EQ(c.joints[3].reply_len, 8);
  EXPECT_DOUBLE_EQ(c.joints[3].ranges.torque_max_Nm, 25.0);
  EXPECT_DOUBLE_EQ(c.joints[3].ranges.position_max_rad, 12.5);  // default kept
  EXPECT_EQ(c.joints[1].direction, -1);
  EXPECT_EQ(c.joints[6].bus_index, 2u);
  EXPECT_EQ(c.stale_after_ticks, 3u);
}

// Each broken config names the file, the key, the value and the expectation.
TEST(JointMapConfig, ErrorsNameFileKeyValueAndExpectation) {
  struct Case {
    std::string yaml;
    std::vector<std::string> must_contain;
  };
  const std::vector<Case> cases = {
      {minimal(", direction: 2"), {"arm.yaml", "joints[0].direction (joint 1)", "'2'", "+1 or -1"}},
      {minimal(", gear_ratio: 0"), {"joints[0].gear_ratio", "'0'", "> 0"}},
      {minimal(", gear_ratio: abc"), {"joints[0].gear_ratio", "'abc'", "finite number"}},
      {minimal(", zero_offset_rad: .nan"), {"joints[0].zero_offset_rad", "finite"}},
      {minimal(", protocol: canopen"), {"joints[0].protocol", "'canopen'", "mit"}},
      {minimal(", reply_len: 9"), {"joints[0].reply_len", "'9'", "6 (older bgkatz, SPIne), 7 (current bgkatz"}},
      {minimal(", reply_len: 5"), {"joints[0].reply_len", "'5'", "8 (CubeMars"}},
      {minimal(", ranges: {bus_voltage_min_V: 40, bus_voltage_max_V: 0}"), {"ranges.bus_voltage_min_V", "min < max"}},
      {minimal(", ranges: {torque_min_Nm: 5, torque_max_Nm: -5}"), {"joints[0].ranges.torque_min_Nm", "min < max"}},
      {minimal(", ranges: {torque_max: 5}"), {"joints[0].ranges.torque_max", "known key"}},
      {minimal(", colour: red"), {"joints[0].colour", "'red'", "known key"}},
      {minimal("", ", bitrate_bps: 12"), {"buses[0].bitrate_bps", "'12'", "bitrate"}},
      {minimal("", ", host_id: 1"), {"joints[0].drive_id", "host_id"}},
      {"buses:\n  - {name: a, uri: \"loopback:x\"}\njoints:\n  - {bus: b, drive_id: 1}\n",
       {"joints[0].bus", "'b'", "one of the buses (a)"}},
      {"buses:\n  - {name: a, uri: \"loopback:x\"}\njoints:\n  - {bus: a, drive_id: 200}\n",
       {"joints[0].drive_id", "'200'", "1..127"}},
      {"buses:\n  - {name: a, uri: \"loopback:x\"}\njoints:\n  - {bus: a, drive_id: 1}\n  - {bus: a, drive_id: 1}\n",
       {"joints[1].drive_id (joint 2)", "'1'", "not used by another joint"}},
      {"buses:\n  - {name: a}\njoints:\n  - {bus: a, drive_id: 1}\n", {"buses[0].uri", "<missing>", "URI"}},
      {"joints:\n  - {bus: a, drive_id: 1}\n", {"buses", "<missing>", "non-empty list"}},
      {"buses: [\n", {"arm.yaml", "not valid YAML"}},
      {"tick_rate_hz: -1\n" + minimal(""), {"tick_rate_hz", "'-1'", "> 0"}},
      {"stale_after_ticks: 0\n" + minimal(""), {"stale_after_ticks", "'0'", "1..1000000"}},
  };
  for (const Case& c : cases) {
    const std::string msg = error_of(c.yaml);
    ASSERT_FALSE(msg.empty()) << "no error for:\n" << c.yaml;
    for (const auto& s : c.must_contain) EXPECT_NE(msg.find(s), std::string::npos) << "'" << s << "' not in: " << msg;
  }
  EXPECT_NE(error_of(minimal("")), "x");  // sanity: the minimal config itself is fine
  EXPECT_TRUE(error_of(minimal("")).empty());
}

TEST(JointMapConfig, MissingFileIsAClearError) {
  try {
    load_joint_map("/nonexistent/arm.yaml");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/arm.yaml: cannot open"), std::string::npos);
  }
}

// Reply with p = 0xFFFF (12.5 rad), v = 0xFFF (65 rad/s), t = 0x000 (-18 N m) to
// wrist_roll (direction -1, gear 2, zero offset -1): q = -(12.5 + 1) / 2 = -6.75,
// qd = -65 / 2 = -32.5, tau = -(-18) * 2 = 36.
TEST(JointBusMap, ReplyBecomesJointValuesWithDirectionOffsetAndGear) {
  JointBusMap map(load_joint_map(kArm7));
  CanFrame f = bytes(0, {0x02, 0xFF, 0xFF, 0xFF, 0xF0, 0x00}, 2);
  f.timestamp_ns = 12345;
  map.decode(f, 10);
  const JointFeedback& j = map.feedback(6);
  EXPECT_TRUE(j.received);
  EXPECT_DOUBLE_EQ(j.position_rad, -6.75);
  EXPECT_DOUBLE_EQ(j.velocity_rad_s, -32.5);
  EXPECT_DOUBLE_EQ(j.torque_Nm, 36.0);
  EXPECT_EQ(j.rx_tick, 10u);
  EXPECT_EQ(j.timestamp_ns, 12345);
  EXPECT_EQ(map.counters(6).replies, 1u);
  // The same drive id on bus c's neighbour joint is untouched.
  EXPECT_FALSE(map.feedback(5).received);
  EXPECT_FALSE(map.feedback(1).received);  // drive 2 on bus a is another joint
}

// 8-byte reply on the elbow (AK70-10-like ranges, temperature offset -40).
TEST(JointBusMap, EightByteReplyCarriesTemperatureAndCountsDriveFaults) {
  JointBusMap map(load_joint_map(kArm7));
  map.decode(bytes(0, {0x01, 0x80, 0x00, 0x80, 0x08, 0x00, 90, 1}, 1), 0);
  const JointFeedback& j = map.feedback(3);
  ASSERT_TRUE(j.received);
  EXPECT_TRUE(j.has_status);
  EXPECT_DOUBLE_EQ(j.temperature_C, 50.0);
  EXPECT_EQ(j.error_code, 1);
  EXPECT_EQ(map.counters(3).drive_faults, 1u);
  // p code 0x8000: 32768 * 25 / 65535 - 12.5; v code 0x800: 2048 * 100 / 4095 - 50.
  EXPECT_DOUBLE_EQ(j.position_rad, 32768.0 * 25.0 / 65535.0 - 12.5);
  EXPECT_DOUBLE_EQ(j.velocity_rad_s, 2048.0 * 100.0 / 4095.0 - 50.0);
  EXPECT_DOUBLE_EQ(j.torque_Nm, 2048.0 * 50.0 / 4095.0 - 25.0);
}

// A joint of current bgkatz firmware: reply_len 7 loads, the budget counts a
// 7-byte reply, and its byte 6 reaches the joint as the bus voltage.
TEST(JointBusMap, SevenByteReplyCarriesTheBusVoltage) {
  JointMapConfig c = parse_joint_map(minimal(", reply_len: 7"), "arm.yaml");
  ASSERT_EQ(c.joints[0].reply_len, 7);
  JointBusMap map(std::move(c));
  std::array<MotorProtocol::WireFrame, 4> wire{};
  ASSERT_EQ(map.protocol(0).frames_per_tick(wire), 2u);
  EXPECT_EQ(wire[1].len, 7);
  // 0x99 = 153: 153 * 40 / 255 = 24 V exactly.
  map.decode(bytes(0, {0x01, 0x7F, 0xFF, 0x7F, 0xF7, 0xFF, 0x99}, 0), 0);
  const JointFeedback& j = map.feedback(0);
  ASSERT_TRUE(j.received);
  EXPECT_TRUE(j.has_bus_voltage);
  EXPECT_DOUBLE_EQ(j.bus_voltage_V, 24.0);
  EXPECT_FALSE(j.has_status);
  EXPECT_EQ(map.counters(0).wrong_length, 0u);
}

TEST(JointBusMap, UnexpectedFramesAreCountedAndNeverMarkAJointFresh) {
  JointBusMap map(load_joint_map(kArm7));
  map.decode(bytes(0x55, {1, 2, 3, 4, 5, 6}, 0), 0);            // nobody's id
  map.decode(bytes(0, {0x09, 0, 0, 0, 0, 0}, 0), 0);            // drive 9 not on bus a
  map.decode(bytes(0, {0x03, 0, 0, 0, 0, 0}, 1), 0);            // drive 3 is on bus a, not b
  map.decode(bytes(0, {0x01, 0, 0}, 0), 0);                     // drive 1, 3 bytes
  map.decode(bytes(0, {0x01, 0, 0, 0, 0}, 0), 0);               // drive 1, 5 bytes (7 is current bgkatz)
  map.decode(bytes(0, {}, 0), 0);                               // too short to name a drive
  CanFrame err = bytes(0x040, {0, 0, 0, 0, 0, 0, 0, 0}, 0);
  err.error = true;
  map.decode(err, 0);
  map.decode(bytes(0, {0x01, 0, 0, 0, 0, 0}, 9), 0);            // no bus 9
  CanFrame ext = bytes(0, {0x01, 0, 0, 0, 0, 0}, 0);
  ext.extended = true;
  map.decode(ext, 0);                                           // extended id 0 is not the host id
  EXPECT_EQ(map.bus_counters(0).unknown_id, 2u);
  EXPECT_EQ(map.bus_counters(0).unexpected_drive_id, 1u);
  EXPECT_EQ(map.bus_counters(1).unexpected_drive_id, 1u);
  EXPECT_EQ(map.counters(0).wrong_length, 2u);
  EXPECT_EQ(map.bus_counters(0).unattributed_wrong_length, 1u);
  EXPECT_EQ(map.bus_counters(0).error_frames, 1u);
  EXPECT_EQ(map.bus_counters(0).bad_bus_index, 1u);
  for (std::size_t j = 0; j < map.joint_count(); ++j) {
    EXPECT_FALSE(map.feedback(j).received) << j;
    EXPECT_FALSE(map.fresh(j, 0)) << j;
  }
}

TEST(JointBusMap, FreshnessAgesInTicksAndStaleTicksAreCounted) {
  JointBusMap map(load_joint_map(kArm7));
  EXPECT_EQ(map.age_ticks(0, 5), kNeverReceived);
  EXPECT_FALSE(map.fresh(0, 5));
  map.decode(bytes(0, {0x01, 0x7F, 0xFF, 0x7F, 0xF7, 0xFF}, 0), 100);
  EXPECT_EQ(map.age_ticks(0, 100), 0u);
  EXPECT_EQ(map.age_ticks(0, 103), 3u);
  EXPECT_TRUE(map.fresh(0, 103));  // stale_after_ticks = 3
  EXPECT_FALSE(map.fresh(0, 104));
  EXPECT_FALSE(map.all_fresh(100));  // the other joints never answered
  for (std::uint64_t t = 100; t < 110; ++t) map.update_freshness(t);
  EXPECT_EQ(map.counters(0).stale_ticks, 6u);   // ticks 104..109
  EXPECT_EQ(map.counters(1).stale_ticks, 10u);  // never received
  // A bad frame later does not refresh it.
  map.decode(bytes(0, {0x01, 0, 0}, 0), 200);
  EXPECT_FALSE(map.fresh(0, 200));
}

TEST(JointBusMap, AllJointsFreshAfterEveryDriveAnswered) {
  JointBusMap map(load_joint_map(kArm7));
  const auto& c = map.config();
  for (std::size_t j = 0; j < c.joints.size(); ++j) {
    map.decode(bytes(0, {c.joints[j].drive_id, 0x7F, 0xFF, 0x7F, 0xF7, 0xFF}, static_cast<std::uint8_t>(c.joints[j].bus_index)), 7);
  }
  EXPECT_TRUE(map.all_fresh(7));
  EXPECT_TRUE(map.all_fresh(10));
  EXPECT_FALSE(map.all_fresh(11));
}

// Joint torque -> drive torque = direction * tau / gear, then the MIT command;
// decoding the command back gives it within one torque quantisation step.
TEST(JointBusMap, TorqueCommandsGoToTheRightBusAndDrive) {
  JointBusMap map(load_joint_map(kArm7));
  const std::array<double, 7> tau = {1.0, 2.0, -3.0, 4.0, -5.0, 6.0, 7.0};
  std::array<CanFrame, 7> out;
  ASSERT_EQ(map.encode_torques(tau, out), 7u);
  const auto& c = map.config();
  for (std::size_t j = 0; j < 7; ++j) {
    EXPECT_EQ(out[j].bus, c.joints[j].bus_index) << j;
    EXPECT_EQ(out[j].id, c.joints[j].drive_id) << j;
    MitCommand cmd;
    ASSERT_EQ(MitCodec::decode_command(out[j], c.joints[j].ranges, cmd), DecodeStatus::kOk);
    const double expected = c.joints[j].direction * tau[j] / c.joints[j].gear_ratio;
    const auto& r = c.joints[j].ranges;
    EXPECT_NEAR(cmd.torque_Nm, expected, (r.torque_max_Nm - r.torque_min_Nm) / 4095.0) << j;
    EXPECT_DOUBLE_EQ(cmd.kp_Nm_per_rad, 0.0);
  }
  EXPECT_EQ(map.counters(0).commands, 1u);
}

TEST(JointBusMap, BadTorqueInputsAreCountedAndMadeSafe) {
  JointBusMap map(load_joint_map(kArm7));
  std::array<double, 7> tau{};
  tau[0] = std::nan("");
  tau[1] = 1000.0;
  std::array<CanFrame, 7> out;
  ASSERT_EQ(map.encode_torques(tau, out), 7u);
  EXPECT_EQ(map.counters(0).commands_nonfinite, 1u);
  EXPECT_EQ(map.counters(1).commands_clamped, 1u);
  MitCommand cmd;
  MitCodec::decode_command(out[1], map.config().joints[1].ranges, cmd);
  EXPECT_DOUBLE_EQ(cmd.torque_Nm, -18.0);  // direction -1: +1000 N m joint -> -18 N m drive, clamped
  // Wrong sizes write nothing.
  std::array<double, 3> short_tau{};
  EXPECT_EQ(map.encode_torques(short_tau, out), 0u);
  std::array<CanFrame, 2> small;
  EXPECT_EQ(map.encode_torques(tau, small), 0u);
}

TEST(JointBusMap, EnableAndDisableFramesAreTheMitSpecialFrames) {
  JointBusMap map(load_joint_map(kArm7));
  std::array<CanFrame, 16> out;
  ASSERT_EQ(map.enable_frames(out), 7u);
  EXPECT_EQ(MitCodec::special_kind(out[4]), MitSpecial::kEnterMotorMode);
  EXPECT_EQ(out[4].bus, 1);
  ASSERT_EQ(map.disable_frames(out), 7u);
  EXPECT_EQ(MitCodec::special_kind(out[0]), MitSpecial::kExitMotorMode);
}

TEST(JointBusMap, DecodeEncodeAndFreshnessDoNotAllocate) {
  JointBusMap map(load_joint_map(kArm7));
  std::array<double, 7> tau = {1, 2, 3, 4, 5, 6, 7};
  std::array<CanFrame, 7> out;
  const std::array<CanFrame, 4> rx = {bytes(0, {0x01, 0x7F, 0xFF, 0x7F, 0xF7, 0xFF}, 0),
                                      bytes(0, {0x01, 0x7F, 0xFF, 0x7F, 0xF7, 0xFF, 20, 0}, 1),
                                      bytes(0x77, {1}, 2), bytes(0, {0x09, 1, 2, 3, 4, 5}, 2)};
  stiffrt::test::AllocationCounter counter;
  for (std::uint64_t t = 0; t < 100; ++t) {
    map.encode_torques(tau, out);
    map.decode(rx, t);
    map.update_freshness(t);
  }
  EXPECT_EQ(counter.count(), 0u);
}

// docs/can-and-drivers.md: 135 bits for 8 bytes, 115 for 6 (11-bit ids, worst-case stuffing).
TEST(BusBudget, WorstCaseFrameBitsFollowTheFormula) {
  EXPECT_EQ(worst_case_frame_bits(8, false), 135u);
  EXPECT_EQ(worst_case_frame_bits(6, false), 115u);
  EXPECT_EQ(worst_case_frame_bits(0, false), 47u + 8u);
  // 29-bit: 8n + 67 + floor((54 + 8n - 1) / 4); n = 8: 64 + 67 + 29 = 160.
  EXPECT_EQ(worst_case_frame_bits(8, true), 160u);
}

namespace {
JointMapConfig joints_on_one_bus(int n, std::uint32_t bitrate = 1'000'000) {
  std::string yaml = "buses:\n  - {name: a, uri: \"loopback:x\", bitrate_bps: " + std::to_string(bitrate) + "}\njoints:\n";
  for (int j = 1; j <= n; ++j) yaml += "  - {bus: a, drive_id: " + std::to_string(j) + "}\n";
  return parse_joint_map(yaml, "budget.yaml");
}
}  // namespace

// 250 bits per MIT joint (135 + 115) against 1000 bit-times per tick at
// 1 Mbit/s and 1 kHz: 3 joints = 75 % (ok), 4 = 100 % (warn), 5 = 125 % (refuse).
TEST(BusBudget, ThreeFitFourWarnFiveAreRefused) {
  auto r3 = check_bus_budget(joints_on_one_bus(3));
  EXPECT_EQ(r3.buses[0].bits_per_tick, 750u);
  EXPECT_EQ(r3.buses[0].verdict, BudgetVerdict::kOk);
  auto r4 = check_bus_budget(joints_on_one_bus(4));
  EXPECT_EQ(r4.buses[0].verdict, BudgetVerdict::kWarn);
  EXPECT_FALSE(r4.refused());
  auto r5 = check_bus_budget(joints_on_one_bus(5));
  EXPECT_EQ(r5.buses[0].verdict, BudgetVerdict::kRefuse);
  EXPECT_TRUE(r5.refused());
  EXPECT_EQ(r5.buses[0].joints_fit, 4u);
  EXPECT_EQ(r5.buses[0].joints_fit_headroom, 3u);
  EXPECT_NE(r5.buses[0].message.find("4 joints fit, 3 with 25 % headroom"), std::string::npos) << r5.buses[0].message;
  EXPECT_NE(r5.buses[0].message.find("125.0 %"), std::string::npos) << r5.buses[0].message;
  EXPECT_THROW(JointBusMap(joints_on_one_bus(5)), std::runtime_error);
  EXPECT_NO_THROW(JointBusMap(joints_on_one_bus(5), BudgetPolicy::kWarnOnly));
  // At 500 kbit/s only 2 fit.
  EXPECT_EQ(check_bus_budget(joints_on_one_bus(1, 500'000)).buses[0].joints_fit, 2u);
}

TEST(BusBudget, SevenJointsOnThreeBusesFit) {
  const auto r = check_bus_budget(load_joint_map(kArm7));
  ASSERT_EQ(r.buses.size(), 3u);
  EXPECT_EQ(r.buses[0].bits_per_tick, 750u);
  EXPECT_EQ(r.buses[1].bits_per_tick, (135u + 135u) + 250u);  // elbow replies with 8 bytes (135 bits)
  EXPECT_FALSE(r.refused());
  for (const auto& b : r.buses) EXPECT_EQ(b.verdict, BudgetVerdict::kOk);
}
