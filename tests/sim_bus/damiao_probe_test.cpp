// The Damiao commissioning probe and the start-up verification against the
// simulated OpenArm (its 7 Damiao motors emulated, in lockstep on a loopback
// FD bus): healthy, a wrong motor type, swapped ids, a silent motor, classical
// replies to FD frames, another control mode. Also that the probe is
// read-only (no enable, no register write, no save) and bounded.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "stiffrt/core/model/model_loader.hpp"
#include "stiffrt/drivers/buses/bus_set.hpp"
#include "stiffrt/drivers/buses/loopback_bus.hpp"
#include "stiffrt/drivers/protocols/damiao/damiao_motor_protocol.hpp"
#include "stiffrt/drivers/protocols/damiao/damiao_probe.hpp"
#include "stiffrt/error.hpp"
#include "stiffrt/sim_bus/damiao_drive.hpp"
#include "stiffrt/sim_bus/simulator.hpp"

namespace stiffrt::sim_bus {
namespace {

using drivers::damiao::ProblemKind;

std::vector<drivers::damiao::Problem> of_kind(const std::vector<drivers::damiao::Problem>& ps, ProblemKind k) {
  std::vector<drivers::damiao::Problem> out;
  for (const auto& p : ps) {
    if (p.kind == k) out.push_back(p);
  }
  return out;
}

struct OpenArmBench {
  explicit OpenArmBench(std::vector<DamiaoSetup> setups = {})
      : network(drivers::LoopbackNetwork::create("damiao_probe")),
        sim_node(network->open_node()),
        map(drivers::load_joint_map(STIFFRT_CONFIG_DIR "/sim/openarm_v1_joints.yaml")),
        buses(host_buses()) {
    SimConfig c;
    c.source = "<probe test>";
    c.drive.damiao = std::move(setups);
    sim = std::make_unique<Simulator>(core::load_robot_model(STIFFRT_CONFIG_DIR "/robots/openarm_v1_right.yaml"), map,
                                      c);
    sim->attach(*sim_node);
  }
  drivers::BusSet host_buses() {
    std::vector<std::unique_ptr<drivers::CanBus>> b;
    b.push_back(network->open_node());
    return drivers::BusSet(std::move(b));
  }
  std::function<void()> pump() {
    return [this] {
      ++pumps;
      sim->on_tick();
      network->advance_tick();
    };
  }
  drivers::damiao::ProbeReport probe() { return drivers::damiao::probe_damiao_motors(map, buses, pump()); }

  std::shared_ptr<drivers::LoopbackNetwork> network;
  std::unique_ptr<drivers::LoopbackBus> sim_node;
  drivers::JointMapConfig map;
  drivers::BusSet buses;
  std::unique_ptr<Simulator> sim;
  int pumps = 0;
};

DamiaoSetup setup(int joint) {
  DamiaoSetup s;
  s.joint = joint - 1;
  return s;
}

TEST(DamiaoProbe, HealthyArmAnswersEverythingAndNothingMoves) {
  OpenArmBench bench;
  const auto r = bench.probe();
  EXPECT_EQ(r.exit_code, 0) << r.table << r.findings;
  EXPECT_EQ(r.findings, "no problems found\n");
  ASSERT_EQ(r.survey.size(), 7u);
  for (const auto& s : r.survey) {
    EXPECT_TRUE(s.answered);
    EXPECT_EQ(s.classical_replies, 7u) << "register replies answer the classical reads";
    EXPECT_EQ(s.fd_replies, 1u) << "the state reply answers the FD refresh";
    ASSERT_EQ(s.reply_ids_seen.size(), 1u);
    EXPECT_EQ(s.reply_ids_seen[0], 0x11u + s.joint);
    EXPECT_TRUE(s.has_state);
    EXPECT_EQ(s.state.status, 0);  // disabled: the probe never enables
    EXPECT_DOUBLE_EQ(s.reading(23).value, bench.map.joints[s.joint].ranges.torque_max_Nm);
    EXPECT_DOUBLE_EQ(s.reading(10).value, 1.0);
  }
  // The table: a header and one row per joint, with its limits motor/config.
  EXPECT_NE(r.table.find("3     joint3       DM4340     0x03  0x13:0x13   yes       FD"), std::string::npos) << r.table;
  EXPECT_NE(r.table.find("28/28"), std::string::npos);
  // Read-only: no enable, no write, no save reached any motor.
  for (std::size_t j = 0; j < 7; ++j) {
    const DriveCounters& c = bench.sim->drive(j).counters();
    EXPECT_EQ(c.specials, 0u);
    EXPECT_EQ(c.register_writes, 0u);
    EXPECT_EQ(c.register_saves, 0u);
    EXPECT_EQ(c.register_reads, 7u);
    EXPECT_FALSE(bench.sim->drive(j).motor_mode());
  }
  EXPECT_LE(bench.pumps, 7 * 2) << "every motor answers within a round or two";
}

TEST(DamiaoProbe, WrongMotorTypeIsNamedWithTheLikelyType) {
  DamiaoSetup s = setup(3);
  s.motor = "DM4310";  // the config says DM4340
  OpenArmBench bench({s});
  const auto r = bench.probe();
  EXPECT_EQ(r.exit_code, 1);
  const auto limits = of_kind(r.problems, ProblemKind::kLimits);
  ASSERT_EQ(limits.size(), 1u) << r.findings;
  EXPECT_EQ(limits[0].joint, 2u);
  EXPECT_EQ(limits[0].what,
            "joint 3 joint3 (DM4340): VMAX 30 rad/s on the motor, 10 rad/s in the config; TMAX 10 N·m on the motor, "
            "28 N·m in the config (motor: DM4310?)");
  EXPECT_NE(limits[0].fix.find("set motor: DM4310 for joint 3"), std::string::npos) << limits[0].fix;
  EXPECT_NE(r.findings.find("problem: joint 3 joint3 (DM4340): VMAX 30"), std::string::npos);
  EXPECT_NE(r.table.find("10/28"), std::string::npos);
}

// The motors of joints 4 (DM4340) and 5 (DM4310) carry each other's ids.
TEST(DamiaoProbe, SwappedIdsAreFoundAsAPair) {
  DamiaoSetup a = setup(4), b = setup(5);
  a.esc_id = 5;
  a.mst_id = 0x15;
  b.esc_id = 4;
  b.mst_id = 0x14;
  OpenArmBench bench({a, b});
  const auto r = bench.probe();
  EXPECT_EQ(r.exit_code, 1);
  const auto swapped = of_kind(r.problems, ProblemKind::kIdsSwapped);
  ASSERT_EQ(swapped.size(), 1u) << r.findings;
  EXPECT_NE(swapped[0].what.find("joint 4 joint4 (DM4340) and joint 5 joint5 (DM4310): each answers as the other's"),
            std::string::npos)
      << swapped[0].what;
  EXPECT_NE(swapped[0].fix.find("swap drive_id and reply_id of joints 4 and 5"), std::string::npos);
  EXPECT_EQ(of_kind(r.problems, ProblemKind::kLimits).size(), 2u);
}

// Joint 3 a DM4310 too: three joints could pair with joint 5's DM4340, so no
// pair is named (each keeps its limits problem with the likely type).
TEST(DamiaoProbe, AmbiguousSwapIsNotGuessed) {
  DamiaoSetup wrong = setup(3), a = setup(4), b = setup(5);
  wrong.motor = "DM4310";
  a.esc_id = 5;
  a.mst_id = 0x15;
  b.esc_id = 4;
  b.mst_id = 0x14;
  OpenArmBench bench({wrong, a, b});
  const auto r = bench.probe();
  EXPECT_TRUE(of_kind(r.problems, ProblemKind::kIdsSwapped).empty()) << r.findings;
  EXPECT_EQ(of_kind(r.problems, ProblemKind::kLimits).size(), 3u) << r.findings;
}

TEST(DamiaoProbe, SilentMotorTimesOutWithItsNameInBoundedTime) {
  DamiaoSetup s = setup(7);
  s.silent = true;
  OpenArmBench bench({s});
  const drivers::damiao::SurveyOptions options;
  const auto r = bench.probe();
  EXPECT_EQ(r.exit_code, 1);
  const auto silent = of_kind(r.problems, ProblemKind::kSilent);
  ASSERT_EQ(silent.size(), 1u) << r.findings;
  EXPECT_EQ(silent[0].joint, 6u);
  EXPECT_NE(silent[0].what.find("joint 7 joint7 (DM4310): no answer from ESC id 0x07 to 7 register reads in 3 tries"),
            std::string::npos)
      << silent[0].what;
  EXPECT_NE(silent[0].fix.find("bit rate"), std::string::npos);
  EXPECT_NE(r.table.find("NO"), std::string::npos);
  // Bounded: the silent motor costs tries x rounds pumps, the others a round or two.
  EXPECT_EQ(r.survey[6].tries, options.tries);
  EXPECT_LE(bench.pumps, options.tries * options.rounds_per_try + 6 * 2);
}

TEST(DamiaoProbe, ClassicalRepliesToFdFramesAreAWarningWithTheBudget) {
  DamiaoSetup s = setup(2);
  s.classical_replies = true;
  OpenArmBench bench({s});
  const auto r = bench.probe();
  EXPECT_EQ(r.exit_code, 1);
  const auto classical = of_kind(r.problems, ProblemKind::kClassicalReplies);
  ASSERT_EQ(classical.size(), 1u) << r.findings;
  EXPECT_FALSE(classical[0].error);
  // FD command 55.8 + classical reply 135 bit-times: 5 such joints fit 1000.
  EXPECT_NE(classical[0].what.find("190.8 bit-times a joint: 5 such joints fit"), std::string::npos) << classical[0].what;
  EXPECT_NE(r.findings.find("warning: joint 2 joint2 (DM8009): answers CAN FD frames with classical ones"),
            std::string::npos);
  EXPECT_NE(r.table.find("classical"), std::string::npos);
}

TEST(DamiaoProbe, OtherControlModeAndMasterId) {
  DamiaoSetup a = setup(6), b = setup(1);
  a.ctrl_mode = 2;
  b.mst_id = 0x21;
  OpenArmBench bench({a, b});
  const auto r = bench.probe();
  const auto mode = of_kind(r.problems, ProblemKind::kControlMode);
  ASSERT_EQ(mode.size(), 1u) << r.findings;
  EXPECT_NE(mode[0].what.find("joint 6 joint6 (DM4310): CTRL_MODE 2 (POS_VEL) on the motor, 1 (MIT) needed"),
            std::string::npos);
  const auto mst = of_kind(r.problems, ProblemKind::kMasterId);
  ASSERT_EQ(mst.size(), 1u) << r.findings;
  EXPECT_NE(mst[0].what.find("MST_ID 0x21 on the motor (replies from 0x21), reply_id 0x11 in the config"),
            std::string::npos)
      << mst[0].what;
}

// The runtime's start-up verification: refuses naming joint, register, both
// values and the likely motor; a silent motor by its name; healthy passes.
TEST(DamiaoStartupVerification, RefusesEachMismatchNamingIt) {
  {
    OpenArmBench bench;
    EXPECT_TRUE(drivers::damiao::verify_damiao_motors(bench.map, bench.buses, bench.pump()).empty());
  }
  DamiaoSetup wrong = setup(3), silent = setup(7);
  wrong.motor = "DM4310";
  silent.silent = true;
  OpenArmBench bench({wrong, silent});
  try {
    drivers::damiao::verify_damiao_motors(bench.map, bench.buses, bench.pump());
    FAIL() << "expected a refusal";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("refusing to start"), std::string::npos) << m;
    EXPECT_NE(m.find("joint 3 joint3 (DM4340): VMAX 30 rad/s on the motor, 10 rad/s in the config; TMAX 10 N·m on "
                     "the motor, 28 N·m in the config (motor: DM4310?)"),
              std::string::npos)
        << m;
    EXPECT_NE(m.find("joint 7 joint7 (DM4310): no answer"), std::string::npos) << m;
  }
}

// The emulated drive itself: a torque command (FD frame) applies only once
// enabled, the reply carries status 1 and the motor-type packing.
TEST(DamiaoDrive, EnableCommandAndReply) {
  const drivers::JointMapConfig map = drivers::load_joint_map(STIFFRT_CONFIG_DIR "/sim/openarm_v1_joints.yaml");
  DamiaoDrive drive(map.joints[4], setup(5), 20);
  drivers::DamiaoMotorProtocol proto(5, 0x15, map.joints[4].ranges, {true, true});
  drivers::CanFrame cmd, reply;
  ASSERT_EQ(proto.encode_torque(2.0, cmd), drivers::CommandStatus::kOk);
  ASSERT_TRUE(drive.addressed(cmd));
  JointMeasurement m;
  m.position_rad = 0.5;
  ASSERT_TRUE(drive.handle(cmd, m, reply));
  EXPECT_EQ(drive.counters().ignored_commands, 1u);
  EXPECT_DOUBLE_EQ(drive.joint_torque_Nm(0.0, 0.0), 0.0);
  drivers::CanFrame enable;
  proto.enable_frames(std::span<drivers::CanFrame>(&enable, 1), nullptr, 0);
  ASSERT_TRUE(drive.handle(enable, m, reply));
  EXPECT_TRUE(drive.motor_mode());
  ASSERT_TRUE(drive.handle(cmd, m, reply));
  // τ = 2.0 N·m through the 12-bit packing over ±10 N·m.
  const double step = 20.0 / 4095.0;
  EXPECT_NEAR(drive.joint_torque_Nm(0.0, 0.0), 2.0, step);
  EXPECT_EQ(reply.id, 0x15u);
  EXPECT_TRUE(reply.fd);
  EXPECT_EQ(reply.data[0], 0x15);  // status 1, ESC 5
  drivers::DriveFeedback fb;
  ASSERT_EQ(proto.decode_feedback(reply, fb), drivers::FeedbackStatus::kOk);
  EXPECT_NEAR(fb.position_rad, 0.5, 25.0 / 65535.0);
  EXPECT_TRUE(fb.operational);
}

}  // namespace
}  // namespace stiffrt::sim_bus
