// safety.position_limit_margin_rad: an arm whose model limits are its
// mechanical stops (OpenArm: joint 4's 0 rad is where the elbow stops)
// rests on a stop a little beyond the limit when unpowered. Started there,
// the loop faults at once without a margin, holds the arm with one that
// covers it, and still faults on a joint beyond limit + margin.
#include <gtest/gtest.h>

#include <string>

#include "lockstep_harness.hpp"

namespace stiffrt::firmware_rt {
namespace {

using test::LockstepRun;
using test::ready_config;

// The OpenArm demo started with joint 4 at `q4` (its range is [0, 2.443] rad).
RuntimeConfig openarm_with_joint4_at(const std::string& q4, double margin_rad) {
  RuntimeConfig c = load_runtime_config(ready_config("demo_openarm_sim.yaml"));
  const std::string from = "  - 1.0472\n";  // the section as emitted: one list item a line
  const auto at = c.simulation_yaml.find(from);
  EXPECT_NE(at, std::string::npos) << c.simulation_yaml;
  if (at != std::string::npos) c.simulation_yaml.replace(at, from.size(), "  - " + q4 + "\n");
  // A soft simulated stop (1 N·m/rad, under the elbow's own weight) lets the
  // joint rest where it was put, as on a stop that gives a little.
  c.simulation_yaml += "\nend_stops: {stiffness_Nm_per_rad: 1.0, damping_Nm_s_per_rad: 0.5}\n";
  c.safety.position_limit_margin_rad = margin_rad;
  c.loop.activate_after_s = -1.0;  // hold only: the straight elbow is near a singular pose
  return c;
}

std::string first_fault(const RuntimeConfig& c, int ticks) {
  LockstepRun run(c);
  run.run_ticks(static_cast<std::uint64_t>(ticks));
  const auto s = run.runtime().summary();
  return s.faults.empty() ? std::string() : s.faults.front().reason;
}

TEST(PositionLimitMargin, WithoutItAJointOnItsStopFaultsAtOnce) {
  const std::string why = first_fault(openarm_with_joint4_at("-0.02", 0.0), 200);
  EXPECT_NE(why.find("joint 4 position -0.0"), std::string::npos) << why;
  EXPECT_NE(why.find("outside its limits [0, 2.443461] rad"), std::string::npos) << why;
}

TEST(PositionLimitMargin, AMarginThatCoversTheStopHoldsTheArm) {
  EXPECT_EQ(first_fault(openarm_with_joint4_at("-0.02", 0.03), 500), "");
}

TEST(PositionLimitMargin, BeyondLimitPlusMarginStillFaults) {
  const std::string why = first_fault(openarm_with_joint4_at("-0.05", 0.03), 200);
  EXPECT_NE(why.find("joint 4 position -0.0"), std::string::npos) << why;
  EXPECT_NE(why.find("outside its limits [-0.03, 2.473461] rad"), std::string::npos) << why;
}

}  // namespace
}  // namespace stiffrt::firmware_rt
