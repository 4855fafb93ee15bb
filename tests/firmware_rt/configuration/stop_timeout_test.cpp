// The systemd unit's stop timeout and the longest shutdown ramp a config may
// ask for, checked as a pair: systemd SIGKILLs the runtime TimeoutStopSec
// after SIGTERM, so a ramp longer than that would be cut half way (torque
// still commanded) with no summary written.
#include <gtest/gtest.h>

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <regex>
#include <string>

#include "stiffrt/error.hpp"
#include "stiffrt/firmware_rt/configuration/runtime_config.hpp"

namespace stiffrt::firmware_rt {
namespace {

const std::string kConfigDir = STIFFRT_CONFIG_DIR;
const std::string kUnit = kConfigDir + "/../scripts/systemd/stiffrt.service";
// Writing summary.json and closing the CAN record after the ramp: a few
// hundred kB at most; 5 s leaves room for a slow disk.
constexpr double kSummaryBudgetS = 5.0;

// TimeoutStopSec in seconds ("20", "20s"); -1 when absent or in another form.
double stop_timeout_s(const std::string& unit_path) {
  std::ifstream in(unit_path);
  std::string line;
  const std::regex key(R"(^TimeoutStopSec=([0-9]+)s?\s*$)");
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_match(line, m, key)) return std::stod(m[1].str());
  }
  return -1.0;
}

RuntimeConfig with_ramp(double ramp_s) {
  YAML::Node root = YAML::LoadFile(kConfigDir + "/demo_4link_sim.yaml");
  root["safety"]["shutdown_ramp_s"] = ramp_s;
  return parse_runtime_config(YAML::Dump(root), "demo_4link_sim.yaml (ramp edited)", kConfigDir);
}

// Property: the unit waits for the longest allowed ramp plus the summary.
TEST(StopTimeout, UnitCoversTheLongestRampAndTheSummary) {
  const double timeout_s = stop_timeout_s(kUnit);
  ASSERT_GT(timeout_s, 0.0) << kUnit << ": no TimeoutStopSec=<seconds> line";
  EXPECT_GE(timeout_s, kMaxShutdownRampS + kSummaryBudgetS) << kUnit;
}

// Property: kMaxShutdownRampS is the limit the config reader enforces.
TEST(StopTimeout, TheReaderAcceptsExactlyUpToTheLongestRamp) {
  EXPECT_DOUBLE_EQ(with_ramp(kMaxShutdownRampS).safety.shutdown_ramp_s, kMaxShutdownRampS);
  EXPECT_THROW(with_ramp(kMaxShutdownRampS * 1.01), stiffrt::Error);
}

}  // namespace
}  // namespace stiffrt::firmware_rt
