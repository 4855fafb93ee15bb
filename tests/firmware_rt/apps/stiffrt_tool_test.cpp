// The stiffrt executable as a process: a short lockstep run against the
// simulated 4-link arm writes a summary JSON with the documented keys and
// no faults; bad flags and bad configs exit 2 with one line on stderr.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace {

const std::string kTool = STIFFRT_TOOL;
const std::string kConfigDir = STIFFRT_CONFIG_DIR;
const std::string kData = STIFFRT_TEST_DATA_DIR;

struct Result {
  int exit_code = -1;
  std::string out, err;
};

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

Result run(const std::string& args, const std::string& tag) {
  // pid in the name: another suite running at once must not share the files
  const std::string out = ::testing::TempDir() + "stiffrt_" + tag + "." + std::to_string(::getpid()) + ".out";
  const std::string err = ::testing::TempDir() + "stiffrt_" + tag + "." + std::to_string(::getpid()) + ".err";
  const int status = std::system((kTool + " " + args + " >" + out + " 2>" + err).c_str());
  Result r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

TEST(StiffrtTool, LockstepRunWritesTheSummaryJsonWithEveryKeyAndNoFault) {
  const std::string json_path = ::testing::TempDir() + "stiffrt_summary.json";
  const std::string can_path = ::testing::TempDir() + "stiffrt_run.log";
  const Result r = run("--config " + kConfigDir + "/demo_4link_sim.yaml --lockstep --seconds 2 --lcm-url memq:// " +
                           "--summary-json " + json_path + " --record-can " + can_path,
                       "smoke");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(slurp(json_path));
  for (const char* key : {"ticks", "deadline_misses", "faults", "final_mode", "timing", "telemetry", "feasibility",
                          "ee_error_max_m", "q_initial_rad", "q_final_rad"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  for (const char* key : {"wake_latency_us", "step_us"}) {
    for (const char* p : {"p50", "p99", "max"}) EXPECT_TRUE(j["timing"][key].contains(p)) << key << "." << p;
  }
  for (const char* key : {"published", "dropped"}) EXPECT_TRUE(j["telemetry"].contains(key)) << key;
  for (const char* key : {"sigma_initial_m", "sigma_final_m", "sfr_margin_initial_m", "sfr_margin_final_m"}) {
    EXPECT_TRUE(j["feasibility"].contains(key)) << key;
  }
  EXPECT_EQ(j["final_mode"], "active");
  EXPECT_EQ(j["end_mode"], "shutdown");
  EXPECT_TRUE(j["faults"].empty()) << j["faults"].dump();
  // 2 s at 1 kHz, plus the stop ramp (0.2 s) and the disable ticks.
  EXPECT_GE(j["ticks"].get<int>(), 2000);
  EXPECT_LE(j["ticks"].get<int>(), 2000 + 200 + 10);
  EXPECT_EQ(j["q_initial_rad"].size(), 4u);
  // Lockstep: virtual time, no deadline can be missed.
  EXPECT_EQ(j["deadline_misses"], 0);
  // The CAN log holds commands (T) and replies (R) on both buses' names.
  const std::string log = slurp(can_path);
  EXPECT_NE(log.find(") a "), std::string::npos);
  EXPECT_NE(log.find(") b "), std::string::npos);
  EXPECT_NE(log.find(" T\n"), std::string::npos);
  EXPECT_NE(log.find(" R\n"), std::string::npos);
  EXPECT_EQ(j["can_record"]["dropped"], 0);
}

TEST(StiffrtTool, UnknownFlagExits2WithOneLine) {
  const Result r = run("--config " + kConfigDir + "/demo_4link_sim.yaml --bogus", "bogus");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown flag '--bogus'"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(StiffrtTool, MissingConfigFlagExits2) {
  const Result r = run("--lockstep", "noconfig");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--config"), std::string::npos) << r.err;
}

TEST(StiffrtTool, BadSecondsValueExits2) {
  const Result r = run("--config " + kConfigDir + "/demo_4link_sim.yaml --seconds -3", "seconds");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--seconds"), std::string::npos) << r.err;
}

TEST(StiffrtTool, BadConfigExits2WithTheLoadersLine) {
  const std::string bad = kData + "/bad_configs/unknown_top_level_key.yaml";
  const Result r = run("--config " + bad + " --lockstep --seconds 1", "badconfig");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown_top_level_key.yaml"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(StiffrtTool, LockstepWithoutASimulatedRobotExits2) {
  const Result r = run("--config " + kData + "/minimal_config.yaml --lockstep --seconds 1", "lockstep_hw");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--lockstep needs a config with a `simulation` section"), std::string::npos) << r.err;
}

// A real-time run reports the kernel at start-up; whether it says PREEMPT_RT
// is checked against /sys/kernel/realtime read here.
TEST(StiffrtTool, RealTimeRunReportsTheKernelAtStartUp) {
  const Result r = run("--config " + kConfigDir + "/demo_4link_sim.yaml --seconds 0.05 --lcm-url memq://", "kernel");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const bool rt = slurp("/sys/kernel/realtime").rfind("1", 0) == 0;
  EXPECT_NE(r.out.find(rt ? "stiffrt: kernel: PREEMPT_RT (" : "stiffrt: kernel: not PREEMPT_RT ("), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("stiffrt: isolated cpus: "), std::string::npos) << r.out;
  // Lockstep never sleeps, so it does not report the kernel.
  const Result l = run("--config " + kConfigDir + "/demo_4link_sim.yaml --lockstep --seconds 0.05 --lcm-url memq://",
                       "kernel_lockstep");
  ASSERT_EQ(l.exit_code, 0) << l.err;
  EXPECT_EQ(l.out.find("stiffrt: kernel:"), std::string::npos) << l.out;
}

TEST(StiffrtTool, UnknownSubcommandExits2) {
  const Result r = run("frobnicate", "subcommand");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown subcommand 'frobnicate'"), std::string::npos) << r.err;
}

}  // namespace
