// Splitting an overloaded bus: the suggested split fits the budget (checked
// by applying it and asking check_bus_budget again), has the fewest buses
// the closed form allows, and the start-up refusal says it.
#include <gtest/gtest.h>

#include <string>

#include "stiffrt/drivers/joint_map/bus_budget.hpp"
#include "stiffrt/drivers/joint_map/bus_split.hpp"
#include "stiffrt/drivers/joint_map/joint_bus_map.hpp"
#include "stiffrt/drivers/joint_map/joint_map_config.hpp"

using namespace stiffrt::drivers;

namespace {
// n MIT joints (6-byte replies) on bus "a", optionally 2 more on a light bus "b".
JointMapConfig arm(int n, std::uint32_t bitrate = 1'000'000, bool with_light_bus = false) {
  std::string yaml = "buses:\n  - {name: a, uri: \"socketcan:can0\", bitrate_bps: " + std::to_string(bitrate) + "}\n";
  if (with_light_bus) yaml += "  - {name: b, uri: \"socketcan:can1\"}\n  - {name: a_2, uri: \"socketcan:can2\"}\n";
  yaml += "joints:\n";
  for (int j = 1; j <= n; ++j) yaml += "  - {name: j" + std::to_string(j) + ", bus: a, drive_id: " + std::to_string(j) + "}\n";
  if (with_light_bus) yaml += "  - {name: wrist, bus: b, drive_id: 1}\n";
  return parse_joint_map(yaml, "arm.yaml");
}
}  // namespace

// An MIT joint costs 135 + 115 = 250 bit-times per tick (BusBudget tests in joint_bus_map_test.cpp), the
// bus has 1000 at 1 Mbit/s and 1 kHz: 3 joints per bus with 25 % headroom, 4
// at 100 %. 7 joints: ceil(7/3) = 3 buses (3 + 3 + 1), at least ceil(7/4) = 2.
TEST(BusSplit, SevenJointsOnOneBusSplitIntoThreeThatFit) {
  const JointMapConfig cfg = arm(7);
  ASSERT_TRUE(check_bus_budget(cfg).refused());
  const BusSplitSuggestion s = suggest_bus_split(cfg);
  ASSERT_EQ(s.splits.size(), 1u);
  const BusSplit& split = s.splits[0];
  EXPECT_FALSE(split.impossible);
  EXPECT_EQ(split.minimum_buses, 2u);
  ASSERT_EQ(split.joints.size(), 3u);
  EXPECT_EQ(split.joints[0], (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_EQ(split.joints[1], (std::vector<std::size_t>{3, 4, 5}));
  EXPECT_EQ(split.joints[2], (std::vector<std::size_t>{6}));
  EXPECT_EQ(split.new_bus_names, (std::vector<std::string>{"a", "a_2", "a_3"}));
  EXPECT_NE(s.message.find("split it into 3 buses"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("a_2 = joints 4 j4, 5 j5, 6 j6"), std::string::npos) << s.message;

  const JointMapConfig fixed = apply_bus_split(cfg, s);
  const BudgetReport after = check_bus_budget(fixed);
  ASSERT_EQ(after.buses.size(), 3u);
  for (const auto& b : after.buses) EXPECT_EQ(b.verdict, BudgetVerdict::kOk) << b.message;
  EXPECT_NO_THROW(JointBusMap{fixed});
}

// Only the overloaded bus is split, and new names avoid the existing ones.
TEST(BusSplit, OnlyRefusedBusesAreSplitWithUnusedNames) {
  const JointMapConfig cfg = arm(5, 1'000'000, true);
  const BusSplitSuggestion s = suggest_bus_split(cfg);
  ASSERT_EQ(s.splits.size(), 1u);
  EXPECT_EQ(s.splits[0].bus, "a");
  EXPECT_EQ(s.splits[0].new_bus_names, (std::vector<std::string>{"a", "a_3"}));  // a_2 exists
  const JointMapConfig fixed = apply_bus_split(cfg, s);
  EXPECT_FALSE(check_bus_budget(fixed).refused());
  EXPECT_EQ(fixed.joints.at(5).bus, "b");  // the wrist stays where it was
}

TEST(BusSplit, FittingMapNeedsNoSplit) {
  const BusSplitSuggestion s = suggest_bus_split(arm(4));  // 100 %: a warning, not a refusal
  EXPECT_TRUE(s.splits.empty());
  EXPECT_TRUE(s.message.empty());
}

// At 200 kbit/s one MIT joint needs 250 of 200 bit-times: no split helps.
TEST(BusSplit, JointTooLargeForItsBusIsReportedNotSplit) {
  const JointMapConfig cfg = arm(2, 200'000);
  const BusSplitSuggestion s = suggest_bus_split(cfg);
  ASSERT_EQ(s.splits.size(), 1u);
  EXPECT_TRUE(s.splits[0].impossible);
  EXPECT_NE(s.message.find("raise bitrate_bps"), std::string::npos) << s.message;
  EXPECT_THROW(apply_bus_split(cfg, s), std::invalid_argument);
}

// The start-up refusal (JointBusMap with the default policy) carries the split.
TEST(BusSplit, StartupRefusalSaysHowToSplit) {
  try {
    JointBusMap map(arm(7));
    FAIL() << "a 7-joint arm on one 1 Mbit/s bus must be refused";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("arm.yaml: bus budget exceeded"), std::string::npos) << msg;
    EXPECT_NE(msg.find("REFUSED"), std::string::npos) << msg;
    EXPECT_NE(msg.find("split it into 3 buses"), std::string::npos) << msg;
  }
}
