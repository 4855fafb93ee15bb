#include "stiffrt/firmware_rt/configuration/runtime_config.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace stiffrt::firmware_rt {
namespace {

namespace fs = std::filesystem;
const std::string kData = STIFFRT_TEST_DATA_DIR;

std::vector<std::string> bad_config_names() {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(kData + "/bad_configs")) {
    if (entry.path().extension() == ".yaml") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

// The expected error text is the file's first line: "# expect: <text>".
std::string expected_error(const std::string& path) {
  std::ifstream in(path);
  std::string first;
  std::getline(in, first);
  const std::string tag = "# expect: ";
  return first.rfind(tag, 0) == 0 ? first.substr(tag.size()) : std::string();
}

class BadConfig : public ::testing::TestWithParam<std::string> {};

// Each malformed file is refused with an error naming the file, the key and the expectation.
TEST_P(BadConfig, GivesItsExpectedError) {
  const std::string path = kData + "/bad_configs/" + GetParam() + ".yaml";
  const std::string expected = expected_error(path);
  ASSERT_FALSE(expected.empty()) << path << " lacks its '# expect: ' first line";
  try {
    load_runtime_config(path);
    FAIL() << path << " was accepted";
  } catch (const ConfigError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << "message does not start with the file: " << message;
    EXPECT_NE(message.find(expected), std::string::npos) << "expected: " << expected << "\n     got: " << message;
  }
}

INSTANTIATE_TEST_SUITE_P(Files, BadConfig, ::testing::ValuesIn(bad_config_names()),
                         [](const auto& info) { return info.param; });

// The suite covers at least the 15 malformed files the issue asks for.
TEST(BadConfigSet, HasAtLeastFifteenFiles) { EXPECT_GE(bad_config_names().size(), 15u); }

// A complete config: every value lands in the struct, relative paths are resolved.
TEST(RuntimeConfig, GoodConfigLoadsEveryValue) {
  const auto c = load_runtime_config(kData + "/good_config.yaml");
  EXPECT_EQ(c.robot_model_path, fs::path(kData + "/models/planar_2link.urdf").lexically_normal().string());
  EXPECT_TRUE(c.joint_bus_map_path.empty());
  EXPECT_NE(c.joint_bus_map_yaml.find("loopback"), std::string::npos);
  ASSERT_EQ(c.controller.task_dim(), 2);
  EXPECT_EQ(c.controller.stiffness(0, 0), 800.0);
  EXPECT_EQ(c.controller.stiffness(0, 1), 100.0);
  EXPECT_EQ(c.controller.stiffness(1, 0), 100.0);
  EXPECT_EQ(c.controller.stiffness(1, 1), 600.0);
  EXPECT_EQ(c.controller.damping_ratio, 0.9);
  EXPECT_EQ(c.controller.nullspace.gain, 2.5);
  EXPECT_EQ(c.controller.nullspace.damping_Nms_rad, 0.3);
  EXPECT_EQ(c.controller.nullspace.axis_weights, (std::vector<double>{1.0, 0.5}));
  EXPECT_EQ(c.controller.nullspace.joint_limit_zone_rad, 0.15);
  EXPECT_EQ(c.controller.nullspace.joint_limit_frequency_Hz, 4.0);
  EXPECT_EQ(c.controller.torque_loop.k_tau, (std::vector<double>{0.5, 0.4}));
  EXPECT_EQ(c.controller.torque_loop.k_tau_dot_s, (std::vector<double>{0.002}));
  EXPECT_EQ(c.controller.torque_loop.derivative_filter_hz, 150.0);
  EXPECT_EQ(c.limits.torque_rate_Nm_s, 800.0);
  EXPECT_EQ(c.limits.stiffness.translational_max_N_m, 2000.0);
  EXPECT_EQ(c.limits.stiffness.rotational_max_Nm_rad, 200.0);
  EXPECT_EQ(c.safety.stale_feedback_ticks, 3);
  EXPECT_EQ(c.safety.missed_deadline_burst, 20);
  EXPECT_EQ(c.safety.fault.action, FaultAction::kZeroTorque);
  EXPECT_EQ(c.safety.fault.damping_Nms_rad, 1.5);
  EXPECT_EQ(c.safety.fault.torque_fraction, 0.25);
  EXPECT_EQ(c.rt.policy, RtPolicy::kEnforce);
  EXPECT_EQ(c.rt.priority, 90);
  EXPECT_EQ(c.rt.cpu, 1);
  EXPECT_EQ(c.rt.prefault_stack_bytes, 262144u);
  EXPECT_FALSE(c.rt.lock_memory);
  EXPECT_EQ(c.loop.rate_hz, 500.0);
  EXPECT_EQ(c.loop.period_ns(), 2'000'000);
  EXPECT_EQ(c.lcm.url, "memq://");
  EXPECT_EQ(c.lcm.channel_prefix, "ARM1_");
  EXPECT_EQ(c.lcm.joint_state_decimation, 2);
  EXPECT_EQ(c.lcm.cartesian_state_decimation, 5);
  EXPECT_EQ(c.lcm.timing_period_ticks, 250);
  EXPECT_TRUE(c.lcm.command_channel_enabled);
  EXPECT_TRUE(c.lcm.allow_without_telemetry);
  EXPECT_NE(c.simulation_yaml.find("disturbance"), std::string::npos);
}

// Only the required keys: every optional key takes the default docs/configuration.md documents.
TEST(RuntimeConfig, MinimalConfigTakesDocumentedDefaults) {
  const auto c = load_runtime_config(kData + "/minimal_config.yaml");
  EXPECT_FALSE(c.joint_bus_map_path.empty());
  ASSERT_EQ(c.controller.task_dim(), 3);
  EXPECT_EQ(c.controller.stiffness(1, 1), 500.0);
  EXPECT_EQ(c.controller.stiffness(0, 1), 0.0);
  EXPECT_EQ(c.controller.damping_ratio, 0.7);
  EXPECT_EQ(c.controller.nullspace.gain, 1.0);
  EXPECT_EQ(c.controller.nullspace.axis_weights, (std::vector<double>{1.0}));  // only the disturbance term
  EXPECT_EQ(c.controller.nullspace.joint_limit_zone_rad, 0.2);
  EXPECT_EQ(c.controller.nullspace.joint_limit_frequency_Hz, 3.0);
  EXPECT_EQ(c.controller.torque_loop.k_tau, (std::vector<double>{0.0}));
  EXPECT_EQ(c.controller.torque_loop.derivative_filter_hz, 100.0);
  EXPECT_EQ(c.limits.torque_rate_Nm_s, 500.0);
  EXPECT_EQ(c.safety.stale_feedback_ticks, 5);
  EXPECT_EQ(c.safety.missed_deadline_burst, 10);
  EXPECT_EQ(c.safety.fault.action, FaultAction::kDampingOnly);
  EXPECT_EQ(c.rt.policy, RtPolicy::kBestEffort);
  EXPECT_EQ(c.rt.priority, 80);
  EXPECT_EQ(c.rt.cpu, -1);
  EXPECT_EQ(c.loop.rate_hz, 1000.0);
  EXPECT_EQ(c.loop.period_ns(), 1'000'000);
  EXPECT_EQ(c.lcm.url, "udpm://239.255.76.67:7667?ttl=0");
  EXPECT_EQ(c.lcm.channel_prefix, "STIFFRT_");
  EXPECT_EQ(c.lcm.joint_state_decimation, 1);
  EXPECT_FALSE(c.lcm.command_channel_enabled);
  EXPECT_FALSE(c.lcm.allow_without_telemetry);
  EXPECT_TRUE(c.simulation_yaml.empty());
}

// A file that does not exist is named in the error.
TEST(RuntimeConfig, MissingFileIsNamed) {
  try {
    load_runtime_config("/nonexistent/stiffrt.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/stiffrt.yaml: cannot open config file"), std::string::npos);
  }
}

// Kc rules are the same for config and commands: an SPD, bounded matrix passes.
TEST(StiffnessCheck, AcceptsSpdWithinBoundsAndRejectsOtherwise) {
  StiffnessBounds bounds{1000.0, 100.0};
  StiffnessMatrix k = StiffnessMatrix::Identity(6, 6) * 50.0;
  k(0, 0) = 900.0;
  k(0, 1) = k(1, 0) = 10.0;
  EXPECT_FALSE(stiffness_problem(k, bounds));
  k(3, 3) = 150.0;  // rotational bound 100
  ASSERT_TRUE(stiffness_problem(k, bounds));
  EXPECT_NE(stiffness_problem(k, bounds)->find("(4,4) = 150 N·m/rad exceeds the bound 100"), std::string::npos);
  StiffnessMatrix semi = StiffnessMatrix::Zero(2, 2);
  semi(0, 0) = 100.0;  // positive semi-definite only
  ASSERT_TRUE(stiffness_problem(semi, bounds));
  EXPECT_NE(stiffness_problem(semi, bounds)->find("not positive definite"), std::string::npos);
}

}  // namespace
// robot.base_link / robot.tip_link land in the struct as given; absent, they
// stay empty (the model file's own choice).
TEST(RuntimeConfig, RobotBaseAndTipLinkAreRead) {
  const std::string text =
      "robot: {model: models/planar_2link.urdf, base_link: base, tip_link: tool}\n"
      "joint_bus_map: models/planar_2link.urdf\n"
      "controller: {stiffness: [500, 500, 500]}\n";
  const auto c = parse_runtime_config(text, "inline.yaml", kData);
  EXPECT_EQ(c.robot_base_link, "base");
  EXPECT_EQ(c.robot_tip_link, "tool");
  const auto d = load_runtime_config(kData + "/minimal_config.yaml");
  EXPECT_TRUE(d.robot_base_link.empty());
  EXPECT_TRUE(d.robot_tip_link.empty());
}

}  // namespace stiffrt::firmware_rt
