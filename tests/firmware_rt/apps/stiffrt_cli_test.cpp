// The `stiffrt` executable as a user meets it: every malformed config (the
// loader's set and the ones only the runtime can judge, where the model, the
// joint map and the simulation must agree) and every bad flag exits non-zero
// with the file, the key and the expectation on stderr; a lockstep run of a
// ready config writes the summary JSON the issue specifies.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "subprocess.hpp"

namespace {

namespace fs = std::filesystem;
const std::string kData = STIFFRT_TEST_DATA_DIR;

std::vector<std::string> yaml_files(const std::string& dir) {
  std::vector<std::string> paths;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == ".yaml") paths.push_back(entry.path().string());
  }
  std::sort(paths.begin(), paths.end());
  return paths;
}

// "# expect: <text>" on the first line; optionally "# names: <file> ..." on
// the second when the error is about another file the config names.
std::string header_value(const std::string& path, int line_index, const std::string& tag) {
  std::ifstream in(path);
  std::string line;
  for (int i = 0; i <= line_index; ++i) std::getline(in, line);
  return line.rfind(tag, 0) == 0 ? line.substr(tag.size()) : std::string();
}
std::string expected_error(const std::string& path) { return header_value(path, 0, "# expect: "); }
std::string named_file(const std::string& path) {
  const std::string names = header_value(path, 1, "# names: ");
  return names.empty() ? path : names.substr(0, names.find(' '));
}

std::string stem(const std::string& path) { return fs::path(path).stem().string(); }

void expect_refused(const std::string& config) {
  const std::string expected = expected_error(config);
  ASSERT_FALSE(expected.empty()) << config << " lacks its '# expect: ' first line";
  const auto r = stiffrt::test::run({STIFFRT_BIN, "--config", config, "--lockstep", "--seconds", "0.1"},
                                    "stiffrt_bad_" + stem(config));
  EXPECT_NE(r.exit_code, 0) << config << " was accepted";
  EXPECT_NE(r.err.find(named_file(config)), std::string::npos) << "stderr does not name the file: " << r.err;
  EXPECT_NE(r.err.find(expected), std::string::npos) << "expected: " << expected << "\n     got: " << r.err;
}

class RuntimeOnlyBadConfig : public ::testing::TestWithParam<std::string> {};

// Configs the loader accepts but the runtime cannot run: each is refused at start-up.
TEST_P(RuntimeOnlyBadConfig, IsRefusedAtStartUpWithItsError) { expect_refused(GetParam()); }

INSTANTIATE_TEST_SUITE_P(Files, RuntimeOnlyBadConfig, ::testing::ValuesIn(yaml_files(kData + "/bad_runtime_configs")),
                         [](const auto& info) { return stem(info.param); });

class LoaderBadConfig : public ::testing::TestWithParam<std::string> {};

// The loader's malformed set reaches the user through the executable unchanged.
TEST_P(LoaderBadConfig, IsRefusedByTheExecutableWithItsError) { expect_refused(GetParam()); }

INSTANTIATE_TEST_SUITE_P(Files, LoaderBadConfig, ::testing::ValuesIn(yaml_files(kData + "/bad_configs")),
                         [](const auto& info) { return stem(info.param); });

// Bad flags: non-zero exit, and stderr says what is wrong with which flag.
TEST(StiffrtCli, BadFlagsAreRefusedNamingTheFlag) {
  const std::string cfg = std::string(STIFFRT_CONFIG_DIR) + "/demo_4link_sim.yaml";
  struct Case {
    std::vector<std::string> args;
    std::string mentions;
  };
  const std::vector<Case> cases = {
      {{}, "--config"},
      {{"--config"}, "--config"},
      {{"--config", cfg, "--bogus"}, "--bogus"},
      {{"--config", cfg, "--seconds", "abc"}, "--seconds"},
      {{"--config", cfg, "--seconds", "-1"}, "--seconds"},
      {{"--config", cfg, "--seconds"}, "--seconds"},
      {{"--config", "/nonexistent/stiffrt.yaml"}, "/nonexistent/stiffrt.yaml"},
      {{"--config", cfg, "--lockstep", "--seconds", "0.1", "--record-can", "/nonexistent/dir/run.log"},
       "/nonexistent/dir/run.log"},
      {{"--config", cfg, "--lockstep", "--seconds", "0.1", "--summary-json", "/nonexistent/dir/s.json"},
       "/nonexistent/dir/s.json"},
  };
  int i = 0;
  for (const auto& c : cases) {
    std::vector<std::string> argv{STIFFRT_BIN};
    argv.insert(argv.end(), c.args.begin(), c.args.end());
    const auto r = stiffrt::test::run(argv, "stiffrt_flags_" + std::to_string(i++));
    std::string shown;
    for (const auto& a : c.args) shown += a + " ";
    EXPECT_NE(r.exit_code, 0) << "accepted: " << shown;
    EXPECT_NE(r.exit_code, 139) << "crashed: " << shown;
    EXPECT_NE(r.err.find(c.mentions), std::string::npos) << shown << "→ stderr: " << r.err;
    // Refused at start-up: no loop ran whose results the bad flag would then lose.
    EXPECT_EQ(r.out.find("== stiffrt summary"), std::string::npos) << shown << "ran before failing";
  }
}

// An LCM URL that cannot work: the ready config allows running without
// telemetry, so the run goes on (exit 0) after a warning that names the URL.
TEST(StiffrtCli, BadLcmUrlWarnsAndRunsOnWhereTheConfigAllowsIt) {
  const auto r = stiffrt::test::run({STIFFRT_BIN, "--config", std::string(STIFFRT_CONFIG_DIR) + "/demo_4link_sim.yaml",
                                     "--lockstep", "--seconds", "0.1", "--lcm-url", "bogus://x"},
                                    "stiffrt_bad_url");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("warning"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("bogus://x"), std::string::npos) << r.err;
}

// A lockstep run of the ready 4-link config: exit 0, and the summary JSON has
// every key of the issue, ticks = seconds × loop rate plus the stop (virtual
// time loses no tick), no fault, and a complete --record-can log.
TEST(StiffrtCli, LockstepRunWritesTheSummaryJson) {
  const std::string json_path = ::testing::TempDir() + "stiffrt_cli_summary.json";
  const std::string log_path = ::testing::TempDir() + "stiffrt_cli_run.log";
  const auto r = stiffrt::test::run({STIFFRT_BIN, "--config", std::string(STIFFRT_CONFIG_DIR) + "/demo_4link_sim.yaml",
                                     "--lockstep", "--seconds", "2", "--lcm-url", "memq://", "--summary-json", json_path,
                                     "--record-can", log_path},
                                    "stiffrt_cli_run");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(stiffrt::test::read_file(json_path));
  for (const char* key : {"ticks", "deadline_misses", "faults", "final_mode", "timing", "telemetry", "feasibility",
                          "ee_error_max_m"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  for (const char* part : {"wake_latency_us", "step_us"}) {
    for (const char* p : {"p50", "p99", "max"}) EXPECT_TRUE(j["timing"][part].contains(p)) << part << "." << p;
  }
  for (const char* key : {"published", "dropped"}) EXPECT_TRUE(j["telemetry"].contains(key)) << key;
  for (const char* key : {"sigma_initial_m", "sigma_final_m", "sfr_margin_initial_m", "sfr_margin_final_m"}) {
    EXPECT_TRUE(j["feasibility"].contains(key)) << key;
  }
  // 2 s at the ready config's 1 kHz, plus the ticks of the stop (ramp, disable).
  EXPECT_GE(j["ticks"].get<std::int64_t>(), 2000);
  EXPECT_LE(j["ticks"].get<std::int64_t>(), 2000 + 1000);
  EXPECT_EQ(j["deadline_misses"].get<std::int64_t>(), 0) << "virtual time misses no deadline";
  // final_mode is the mode when the stop began (the ready config reaches
  // active and stays there); the run itself ends in shutdown.
  EXPECT_EQ(j["final_mode"].get<std::string>(), "active");
  if (j.contains("end_mode")) {
    EXPECT_EQ(j["end_mode"].get<std::string>(), "shutdown");
  }
  EXPECT_TRUE(j["faults"].empty()) << j["faults"].dump();
  // --record-can wrote every frame both ways: at least one command and one
  // reply per joint (4) per tick of the 2 s — lockstep runs far faster than
  // real time, so a recorder that drops when it falls behind fails here.
  std::ifstream log(log_path);
  std::size_t sent = 0, received = 0;
  for (std::string line; std::getline(log, line);) {
    if (line.size() > 2 && line.compare(line.size() - 2, 2, " T") == 0) ++sent;
    if (line.size() > 2 && line.compare(line.size() - 2, 2, " R") == 0) ++received;
  }
  EXPECT_GE(sent, 4u * 2000u);
  EXPECT_GE(received, 4u * 1990u);
}

}  // namespace
