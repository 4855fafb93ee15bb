// The ready demos of the four arms (config/demo_<arm>_sim.yaml) and the
// paper's LWR experiment (config/paper_lwr4_experiment_sim.yaml) as a user
// runs them: `stiffrt --lockstep` against the in-process simulated robot,
// for the demo's 20 s. Each ends in the active mode without a fault, and σ
// along the push at the end exceeds σ at the first active tick with a push
// direction (both from the run summary JSON). The Gen3's continuous joints are reported as
// such and never trip a position-limit fault.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "demo_config.hpp"
#include "subprocess.hpp"

namespace {

using stiffrt::test_support::replace_all;

struct ArmDemo {
  const char* arm;                     // the test's name
  const char* config;                  // under config/
  std::vector<int> continuous_joints;  // 1-based, from the model file
};

void PrintTo(const ArmDemo& d, std::ostream* os) { *os << d.arm; }

// `stiffrt --config CONFIG --lockstep --seconds S` with in-process LCM, and
// the summary JSON to json_path when one is given.
stiffrt::test::Finished run_lockstep(const std::string& config, const char* seconds, const std::string& tag,
                                     const std::string& json_path = "") {
  std::vector<std::string> argv = {STIFFRT_BIN, "--config", config, "--lockstep", "--seconds", seconds,
                                   "--lcm-url", "memq://"};
  if (!json_path.empty()) argv.insert(argv.end(), {"--summary-json", json_path});
  return stiffrt::test::run(argv, tag);
}

nlohmann::json run_demo(const std::string& arm, const std::string& config, const char* seconds) {
  const std::string json_path = ::testing::TempDir() + "stiffrt_demo_" + arm + ".json";
  const auto r = run_lockstep(std::string(STIFFRT_CONFIG_DIR) + "/" + config, seconds, "stiffrt_demo_" + arm, json_path);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return nlohmann::json::parse(stiffrt::test::read_file(json_path));
}

// config/NAME as text with its model and joint map paths made absolute, so
// that a modified copy can live in the test's temp dir.
std::string shipped_config_text(const std::string& name) {
  const std::string dir = std::string(STIFFRT_CONFIG_DIR) + "/";
  std::string text = stiffrt::test::read_file(dir + name);
  text = replace_all(text, " robots/", " " + dir + "robots/");
  return replace_all(text, " sim/", " " + dir + "sim/");
}

// Writes text to <TempDir>/name and returns the path.
std::string temp_config(const std::string& name, const std::string& text) {
  const std::string config = ::testing::TempDir() + name;
  std::ofstream(config) << text;
  return config;
}

class ArmDemoRun : public ::testing::TestWithParam<ArmDemo> {};

// Property: the demo's 20 s (the push starts at 2 s; about 2 s of CPU in
// lockstep) are fault-free, still active when the stop begins, and the
// nullspace has grown σ along the push. (The iiwa's and the Gen3's σ first
// dip while the push bends the arm; they end above the start only after
// about 12 s.)
TEST_P(ArmDemoRun, RunsFaultFreeAndSigmaGrows) {
  const ArmDemo& d = GetParam();
  const nlohmann::json j = run_demo(d.arm, d.config, "20");
  EXPECT_TRUE(j["faults"].empty()) << j["faults"].dump();
  EXPECT_EQ(j["final_mode"].get<std::string>(), "active");
  EXPECT_EQ(j["deadline_misses"].get<std::int64_t>(), 0);
  const double s0 = j["feasibility"]["sigma_initial_m"].get<double>();
  const double s1 = j["feasibility"]["sigma_final_m"].get<double>();
  EXPECT_GT(s0, 0.0);
  EXPECT_GT(s1, 1.02 * s0) << "sigma " << s0 << " -> " << s1 << " m";
  EXPECT_EQ(j["continuous_joints"].get<std::vector<int>>(), d.continuous_joints);
}

INSTANTIATE_TEST_SUITE_P(Arms, ArmDemoRun,
                         ::testing::Values(ArmDemo{"franka_panda", "demo_franka_panda_sim.yaml", {}},
                                           ArmDemo{"kuka_iiwa14", "demo_kuka_iiwa14_sim.yaml", {}},
                                           ArmDemo{"kinova_gen3", "demo_kinova_gen3_sim.yaml", {1, 3, 5, 7}},
                                           ArmDemo{"ur5e", "demo_ur5e_sim.yaml", {}},
                                           ArmDemo{"openarm_v1", "demo_openarm_sim.yaml", {}},
                                           // The paper's LWR experiment (Fig. 11): Kc 3 kN/m, 0.3 kN·m/rad.
                                           ArmDemo{"paper_lwr4_experiment", "paper_lwr4_experiment_sim.yaml", {}}),
                         [](const ::testing::TestParamInfo<ArmDemo>& info) { return std::string(info.param.arm); });

// Property: the Gen3 demo started with its continuous joints 1 and 3 one turn
// up and joint 7 one turn down (the same physical pose, far outside any ±π
// range) runs 4 s without a fault: no position-limit check on them, and the
// summary lists them as continuous.
TEST(ArmDemos, Gen3ContinuousJointsBeyondOneTurnRunWithoutPositionFault) {
  const std::string text = shipped_config_text("demo_kinova_gen3_sim.yaml");
  const std::string q0 = "initial_q: [-1.7523, 0.8639, 2.0089, 1.8867, -1.3718, 1.4085, -1.0455]";
  ASSERT_NE(text.find(q0), std::string::npos) << "the demo's initial_q changed; update this test";
  // The demo's pose with joints 1 and 3 one turn up and joint 7 one turn down.
  const std::string config = temp_config(
      "stiffrt_gen3_turns.yaml",
      replace_all(text, q0, "initial_q: [4.5309, 0.8639, 8.2921, 1.8867, -1.3718, 1.4085, -7.3287]"));
  const std::string json_path = ::testing::TempDir() + "stiffrt_gen3_turns.json";
  const auto r = run_lockstep(config, "4", "stiffrt_gen3_turns", json_path);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(stiffrt::test::read_file(json_path));
  EXPECT_TRUE(j["faults"].empty()) << j["faults"].dump();
  EXPECT_EQ(j["final_mode"].get<std::string>(), "active");
  EXPECT_EQ(j["continuous_joints"].get<std::vector<int>>(), (std::vector<int>{1, 3, 5, 7}));
  const auto q = j["q_final_rad"].get<std::vector<double>>();
  ASSERT_EQ(q.size(), 7u);
  EXPECT_GT(q[0], 4.0);
  EXPECT_GT(q[2], 7.5);
  EXPECT_LT(q[6], -6.5);
}

// Property: the OpenArm demo with its simulated motors set up wrongly (joint
// 3 a DM4310 where the map says DM4340, joint 7 silent) never starts: the
// start-up verification refuses (exit 2) naming the joint, the register, the
// motor's value, the config's and the likely motor type, and the silent one.
TEST(ArmDemos, OpenArmStartupVerificationRefusesAMisconfiguredArm) {
  const std::string text = shipped_config_text("demo_openarm_sim.yaml");
  const std::string drive = "drive: {watchdog_ticks: 20}";
  ASSERT_NE(text.find(drive), std::string::npos) << "the demo's drive section changed; update this test";
  const std::string config = temp_config(
      "stiffrt_openarm_wrong.yaml",
      replace_all(text, drive, "drive: {watchdog_ticks: 20, damiao: [{joint: 3, motor: DM4310}, {joint: 7, silent: true}]}"));
  const auto r = run_lockstep(config, "2", "stiffrt_openarm_wrong");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("refusing to start"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("joint 3 joint3 (DM4340): VMAX 30 rad/s on the motor, 10 rad/s in the config; TMAX 10 N·m "
                       "on the motor, 28 N·m in the config (motor: DM4310?)"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("joint 7 joint7 (DM4310): no answer from ESC id 0x07"), std::string::npos) << r.err;
}

}  // namespace
