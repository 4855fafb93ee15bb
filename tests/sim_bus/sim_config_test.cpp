// The strict simulator config loader: ready configs parse, every bad input
// names the file, the key, the value and what was expected.
#include <gtest/gtest.h>

#include <string>

#include "stiffrt/drivers/joint_map/joint_map_config.hpp"
#include "stiffrt/sim_bus/sim_config.hpp"
#include "stiffrt/sim_bus/simulator.hpp"

namespace stiffrt::sim_bus {
namespace {

const std::string kConfigDir = STIFFRT_CONFIG_DIR;
const std::string kDataDir = STIFFRT_SIM_TEST_DATA_DIR;

std::string error_of(const std::string& yaml) {
  try {
    parse_sim_config(yaml, "bad.yaml", "/cfg");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "<no error>";
}

const std::string kMinimal = "model: m.yaml\njoint_map: j.yaml\n";

TEST(SimConfig, MinimalConfigGetsTheDefaultsAndResolvesPaths) {
  const SimConfig c = parse_sim_config(kMinimal, "ok.yaml", "/cfg");
  EXPECT_EQ(c.model_path, "/cfg/m.yaml");
  EXPECT_EQ(c.joint_map_path, "/cfg/j.yaml");
  EXPECT_EQ(c.rate_hz, 1000.0);
  EXPECT_EQ(c.substeps, 10);
  EXPECT_EQ(c.environment.kind, EnvironmentKind::kNone);
  EXPECT_FALSE(c.faults.silent.window.enabled);
  EXPECT_FALSE(c.supported_until_enabled);
  EXPECT_TRUE(parse_sim_config(std::string(kMinimal) + "supported_until_enabled: true\n", "ok.yaml", "/cfg")
                  .supported_until_enabled);
}

TEST(SimConfig, FullConfigIsRead) {
  const SimConfig c = parse_sim_config(kMinimal + R"(
rate_hz: 500
substeps: 4
seed: 99
initial_q: [0.1, -0.2]
actuator: {time_constant_s: 0.001, armature_kgm2: [0.5, 0.25]}
sensors: {torque_noise_Nm: 0.1, velocity_noise_rad_s: 0.01, encoder_counts_per_rev: 4096}
end_stops: {stiffness_Nm_per_rad: 100, damping_Nm_s_per_rad: 1}
friction: {enabled: false}
drive: {watchdog_ticks: 7}
environment: {type: displacement, direction: [0, 0, 2], profile: sine, amplitude: 0.01, frequency_hz: 2,
              stiffness_N_per_m: 3000, damping_N_s_per_m: 4, anchor_m: [0.1, 0.2, 0.3]}
faults:
  drop: {rate: 0.1, burst: 3}
  late: {rate: 0.2, ticks: 4}
  corrupt: {rate: 0.05}
  silent: {joint: 2, start_tick: 100, duration_ticks: 50}
  stuck: {joint: 1, start_tick: 10}
  encoder_jump: {joint: 2, start_tick: 20, jump_rad: 0.5}
  torque_spike: {joint: 1, start_tick: 30, duration_ticks: 2, spike_Nm: 3}
  bus_down: {start_tick: 40, duration_ticks: 10}
)",
                                       "full.yaml");
  EXPECT_EQ(c.rate_hz, 500.0);
  EXPECT_EQ(c.substeps, 4);
  EXPECT_EQ(c.seed, 99u);
  EXPECT_EQ(c.initial_q, (std::vector<double>{0.1, -0.2}));
  EXPECT_EQ(c.actuator.armature_kgm2, (std::vector<double>{0.5, 0.25}));
  EXPECT_EQ(c.sensors.encoder_counts_per_rev, 4096u);
  EXPECT_FALSE(c.friction.enabled);
  EXPECT_EQ(c.drive.watchdog_ticks, 7u);
  EXPECT_EQ(c.environment.kind, EnvironmentKind::kDisplacement);
  EXPECT_EQ(c.environment.direction_W, Eigen::Vector3d::UnitZ());
  EXPECT_EQ(c.environment.profile.shape, ProfileShape::kSine);
  EXPECT_FALSE(c.environment.anchor_from_pose);
  EXPECT_EQ(c.faults.drop_burst, 3u);
  EXPECT_EQ(c.faults.late_ticks, 4u);
  EXPECT_EQ(c.faults.silent.joint, 1);  // 1-based in the file
  EXPECT_TRUE(c.faults.silent.window.active(149));
  EXPECT_FALSE(c.faults.silent.window.active(150));
  EXPECT_EQ(c.faults.encoder_jump.value, 0.5);
  EXPECT_EQ(c.faults.torque_spike.value, 3.0);
  EXPECT_TRUE(c.faults.bus_down.active(45));
}

struct BadCase {
  const char* yaml;
  const char* key;
  const char* value;
};

// Each bad config names the file, the key and the value.
TEST(SimConfig, BadInputNamesFileKeyAndValue) {
  const BadCase cases[] = {
      {"model: m\njoint_map: j\nsubsteps: 0\n", "substeps", "'0'"},
      {"model: m\njoint_map: j\nsubstep: 4\n", "substep", "'4'"},
      {"model: m\njoint_map: j\nrate_hz: fast\n", "rate_hz", "'fast'"},
      {"model: m\njoint_map: j\nseed: -1\n", "seed", "'-1'"},
      {"joint_map: j\n", "model", "<missing>"},
      {"model: m\n", "joint_map", "<missing>"},
      {"model: m\njoint_map: j\ninitial_q: [0, nan]\n", "initial_q[1]", "'nan'"},
      {"model: m\njoint_map: j\nsensors: {torque_noise_Nm: -1}\n", "sensors.torque_noise_Nm", "'-1'"},
      {"model: m\njoint_map: j\nactuator: {armature_kgm2: [0.1, -0.2]}\n", "actuator.armature_kgm2[1]", "'-0.2"},
      {"model: m\njoint_map: j\nactuator: {armature_kgm2: [0.1, x]}\n", "actuator.armature_kgm2[1]", "'x'"},
      {"model: m\njoint_map: j\nactuator: {armature_kgm2: 0.1}\n", "actuator.armature_kgm2", "'0.1'"},
      {"model: m\njoint_map: j\nfriction: {enabled: maybe}\n", "friction.enabled", "'maybe'"},
      {"model: m\njoint_map: j\nsupported_until_enabled: 2\n", "supported_until_enabled", "'2'"},
      {"model: m\njoint_map: j\nenvironment: {type: wall}\n", "environment.type", "'wall'"},
      {"model: m\njoint_map: j\nenvironment: {type: force, direction: [0, 0, 0], profile: constant}\n",
       "environment.direction", "[0, 0, 0]"},
      {"model: m\njoint_map: j\nenvironment: {type: force, direction: [1, 0], profile: constant}\n",
       "environment.direction", "<list>"},
      {"model: m\njoint_map: j\nenvironment: {type: force, direction: [1, 0, 0], profile: ramp, amplitude: 1}\n",
       "environment.rate", "<missing>"},
      {"model: m\njoint_map: j\nenvironment: {type: force, direction: [1, 0, 0], profile: square}\n",
       "environment.profile", "'square'"},
      {"model: m\njoint_map: j\nfaults: {drop: {rate: 1.5}}\n", "faults.drop.rate", "'1.5'"},
      {"model: m\njoint_map: j\nfaults: {drop: {rat: 0.1}}\n", "faults.drop.rat", "'0.1'"},
      {"model: m\njoint_map: j\nfaults: {silent: {joint: 0}}\n", "faults.silent.joint", "'0'"},
      {"model: m\njoint_map: j\nfaults: {stuck: {start_tick: 3}}\n", "faults.stuck.joint", "<missing>"},
      {"model: m\njoint_map: j\nfaults: {meteor: {}}\n", "faults.meteor", "<map>"},
      {"model: m\njoint_map: j\nfaults: {encoder_jump: {joint: 1, spike_Nm: 2}}\n", "faults.encoder_jump.spike_Nm", "'2'"},
      {"[1, 2]\n", "<document>", "<list>"},
      {"model: [unclosed\n", "line 2, column 1", "not valid YAML"},  // the shared strict loader's words
  };
  for (const BadCase& c : cases) {
    const std::string e = error_of(c.yaml);
    EXPECT_EQ(e.rfind("bad.yaml: ", 0), 0u) << e;
    EXPECT_NE(e.find(std::string(c.key) + ":"), std::string::npos) << c.yaml << " -> " << e;
    EXPECT_NE(e.find(c.value), std::string::npos) << c.yaml << " -> " << e;
    EXPECT_NE(e.find("expected"), std::string::npos) << e;
  }
}

TEST(SimConfig, MissingFileIsNamed) {
  try {
    load_sim_config("/nonexistent/sim.yaml");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/sim.yaml"), std::string::npos);
  }
}

struct ReadyConfig {
  const char* file;
  std::size_t joints;
};
const ReadyConfig kReady[] = {{"/sim/paper_4link.yaml", 4}, {"/sim/kuka_lwr4.yaml", 7}};

// The ready configs parse and their joint maps load with the drivers' parser,
// one joint per joint of the arm.
TEST(SimConfig, ReadyConfigsParseAndTheirJointMapsLoad) {
  for (const auto& r : kReady) {
    const SimConfig c = load_sim_config(kConfigDir + r.file);
    const drivers::JointMapConfig map = drivers::load_joint_map(c.joint_map_path);
    EXPECT_EQ(map.joints.size(), r.joints) << r.file;
    EXPECT_EQ(c.initial_q.size(), r.joints) << r.file;
    EXPECT_NE(c.model_path.find("config/robots/"), std::string::npos) << c.model_path;
  }
}

// With core's model loader in the build, the whole simulator is made from them.
TEST(SimConfig, ReadyConfigsMakeASimulator) {
  if (!model_loader_available()) {
    GTEST_SKIP() << "stiffrt::core::load_robot_model is not in this build (branch core-io not merged)";
  }
  for (const auto& r : kReady) {
    const auto sim = make_simulator(load_sim_config(kConfigDir + r.file));
    EXPECT_EQ(sim->joint_count(), r.joints) << r.file;
  }
}

// An armature list must have one value per joint of the model: the error
// names the key, the count and the joint count.
TEST(SimConfig, ArmatureOfTheWrongLengthIsRefused) {
  SimConfig c = load_sim_config(kDataDir + "/planar2.yaml");
  c.actuator.armature_kgm2 = {0.1, 0.1, 0.1};
  try {
    (void)make_simulator(c);
    FAIL() << "three armature values on a 2-joint arm accepted";
  } catch (const std::exception& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("actuator.armature_kgm2"), std::string::npos) << what;
    EXPECT_NE(what.find("3 values"), std::string::npos) << what;
    EXPECT_NE(what.find("expected 2"), std::string::npos) << what;
  }
}

TEST(SimConfig, BuiltinModelConfigMakesASimulator) {
  const auto sim = make_simulator(load_sim_config(kDataDir + "/planar2.yaml"));
  EXPECT_EQ(sim->joint_count(), 2u);
  EXPECT_EQ(sim->truth().q[1], 0.4);
  SimConfig c = load_sim_config(kDataDir + "/planar2.yaml");
  c.model_path = "builtin:nothing";
  try {
    make_simulator(c);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("builtin:nothing"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace stiffrt::sim_bus
