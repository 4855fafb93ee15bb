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

#include "subprocess.hpp"

namespace {

struct ArmDemo {
  const char* arm;                     // the test's name
  const char* config;                  // under config/
  std::vector<int> continuous_joints;  // 1-based, from the model file
};

void PrintTo(const ArmDemo& d, std::ostream* os) { *os << d.arm; }

nlohmann::json run_demo(const std::string& arm, const std::string& config, const char* seconds) {
  const std::string json_path = ::testing::TempDir() + "stiffrt_demo_" + arm + ".json";
  const auto r = stiffrt::test::run({STIFFRT_BIN, "--config", std::string(STIFFRT_CONFIG_DIR) + "/" + config,
                                     "--lockstep", "--seconds", seconds, "--lcm-url", "memq://", "--summary-json", json_path},
                                    "stiffrt_demo_" + arm);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return nlohmann::json::parse(stiffrt::test::read_file(json_path));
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
                                           // The paper's LWR experiment (Fig. 11): Kc 3 kN/m, 0.3 kN·m/rad.
                                           ArmDemo{"paper_lwr4_experiment", "paper_lwr4_experiment_sim.yaml", {}}),
                         [](const ::testing::TestParamInfo<ArmDemo>& info) { return std::string(info.param.arm); });

// Property: the Gen3 demo started with its continuous joints 1 and 3 one turn
// up and joint 7 one turn down (the same physical pose, far outside any ±π
// range) runs 4 s without a fault: no position-limit check on them, and the
// summary lists them as continuous.
TEST(ArmDemos, Gen3ContinuousJointsBeyondOneTurnRunWithoutPositionFault) {
  std::string text = stiffrt::test::read_file(std::string(STIFFRT_CONFIG_DIR) + "/demo_kinova_gen3_sim.yaml");
  const auto replace = [&text](const std::string& from, const std::string& to) {
    for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
      text.replace(at, from.size(), to);
    }
  };
  const std::string dir = std::string(STIFFRT_CONFIG_DIR) + "/";
  replace(" robots/", " " + dir + "robots/");
  replace(" sim/", " " + dir + "sim/");
  const std::string q0 = "initial_q: [-1.7523, 0.8639, 2.0089, 1.8867, -1.3718, 1.4085, -1.0455]";
  ASSERT_NE(text.find(q0), std::string::npos) << "the demo's initial_q changed; update this test";
  // The demo's pose with joints 1 and 3 one turn up and joint 7 one turn down.
  replace(q0, "initial_q: [4.5309, 0.8639, 8.2921, 1.8867, -1.3718, 1.4085, -7.3287]");
  const std::string config = ::testing::TempDir() + "stiffrt_gen3_turns.yaml";
  std::ofstream(config) << text;
  const std::string json_path = ::testing::TempDir() + "stiffrt_gen3_turns.json";
  const auto r = stiffrt::test::run({STIFFRT_BIN, "--config", config, "--lockstep", "--seconds", "4", "--lcm-url",
                                     "memq://", "--summary-json", json_path},
                                    "stiffrt_gen3_turns");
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

}  // namespace
