// The replay runner and the `stiffrt replay` command on the golden 4-link
// session: the unchanged config reproduces the recorded commands bit for bit;
// a changed stiffness diverges, and only once the loop is active (hold does
// not use the stiffness), which the recorded stream itself tells; bad input
// exits 2 naming the file (and line).
#include <gtest/gtest.h>

#include "replay_tool.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "stiffrt/drivers/logs/candump_log.hpp"
#include "stiffrt/replay/replay.hpp"
#include "stiffrt/firmware_rt/tick/runtime.hpp"

using namespace stiffrt;
using namespace stiffrt::firmware_rt;
namespace fs = std::filesystem;

namespace {

const std::string kGolden = STIFFRT_SHARED_TEST_DATA "/golden";

struct Loaded {
  RuntimeConfig config;
  std::optional<drivers::JointBusMap> map;
  TickedLog log;
};

Loaded load(const std::string& name) {
  Loaded l;
  l.config = load_runtime_config(kGolden + "/" + name + ".yaml");
  l.map.emplace(load_joint_map_config(l.config));
  const auto records = drivers::read_candump_file(kGolden + "/" + name + ".candump");
  l.log = split_into_ticks(records, *l.map, l.config.loop.period_ns(), name);
  return l;
}

using Cmd = stiffrt::test::ToolRun;

Cmd run(const std::string& args) { return stiffrt::test::run_tool(args); }

}  // namespace

TEST(ReplayRun, UnchangedConfigReproducesTheGoldenSessionBitForBit) {
  const Loaded l = load("paper_4link_push");
  const ReplayRun r = replay_through_runtime(l.config, l.log, {});
  EXPECT_EQ(r.stop_tick, 1500);  // --seconds 1.5 at 1 kHz
  EXPECT_TRUE(r.summary.faults.empty());
  const CompareResult c = compare_host_frames(recorded_host_frames(l.log), r.produced, *l.map, 0.0);
  EXPECT_TRUE(c.bit_exact) << (c.first ? "tick " + std::to_string(c.first->tick) + " " + c.first->field : "");
}

// The first tick the loop is active is the first tick the recorded stream
// carries something else than hold torque: find it from the replayed modes of
// the unchanged run, then change Kc — nothing may differ before it.
TEST(ReplayRun, ChangedStiffnessDivergesOnlyOnceActive) {
  Loaded l = load("paper_4link_push");
  const ReplayRun same = replay_through_runtime(l.config, l.log, {});
  std::int64_t first_active = -1;
  for (std::size_t k = 0; k < same.mode_after_tick.size() && first_active < 0; ++k) {
    if (same.mode_after_tick[k] == Mode::kActive) first_active = static_cast<std::int64_t>(k);
  }
  ASSERT_GT(first_active, 0);
  l.config.controller.stiffness(0, 0) *= 1.1;
  const ReplayRun changed = replay_through_runtime(l.config, l.log, {});
  const CompareResult c = compare_host_frames(recorded_host_frames(l.log), changed.produced, *l.map, 0.0);
  ASSERT_FALSE(c.bit_exact);
  ASSERT_TRUE(c.first.has_value());
  EXPECT_GE(c.first->tick, first_active);
  EXPECT_EQ(c.first->field, "torque_Nm");
  EXPECT_FALSE(c.within_tolerance);
  EXPECT_TRUE(compare_host_frames(recorded_host_frames(l.log), changed.produced, *l.map, 1.0).within_tolerance);
}

// A silent joint: the replayed loop faults within the gap budget, as the recording did.
TEST(ReplayRun, SilentJointFaultsWithinTheGapBudget) {
  const Loaded l = load("kuka_lwr4_silent_joint");
  const ReplayRun r = replay_through_runtime(l.config, l.log, {});
  const auto lim = safety_limits_of(l.config, l.map->config(), r.torque_limits_Nm);
  const SafetyResult s = check_safety(r.produced, feedback_per_tick(l.log, *l.map), *l.map, lim);
  ASSERT_EQ(s.gaps.size(), 1u);
  EXPECT_EQ(s.gaps[0].joint, 3u);             // joint 4
  EXPECT_EQ(s.gaps[0].first_tick, 701);        // silent from simulator tick 700: no reply at 701
  EXPECT_TRUE(s.gaps[0].needs_reaction);
  EXPECT_TRUE(check_fault_reaction(s.gaps, r.mode_after_tick).empty());
  EXPECT_TRUE(s.violations.empty());
  ASSERT_FALSE(r.summary.faults.empty());
  EXPECT_LE(r.summary.faults[0].tick, s.gaps[0].reaction_tick);
  EXPECT_NE(r.summary.faults[0].reason.find("stale"), std::string::npos) << r.summary.faults[0].reason;
}

TEST(ReplayCli, GoldenSessionPassesAndWritesAReplayableLog) {
  const fs::path out = fs::temp_directory_path() / ("stiffrt_replay_out_" + std::to_string(::getpid()) + ".candump");
  const std::string cfg = kGolden + "/paper_4link_dropped_frames.yaml";
  const Cmd c = run("replay --config " + cfg + " --log " + kGolden + "/paper_4link_dropped_frames.candump --compare --out " +
                    out.string());
  EXPECT_EQ(c.exit_code, 0) << c.out;
  EXPECT_NE(c.out.find("compare: bit-exact"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("result: PASS"), std::string::npos) << c.out;
  // The --out log is a session of its own: it replays bit-exact again.
  const Cmd again = run("replay --config " + cfg + " --log " + out.string() + " --compare");
  fs::remove(out);
  EXPECT_EQ(again.exit_code, 0) << again.out;
}

// A golden session with FD frames as Debian 12's candump writes them (FDF in
// the flags nibble) on an interface outside the joint map still replays
// bit-exact; a CAN XL line is refused at its line.
TEST(ReplayCli, Debian12FdLinesAreReadAndCanXlIsRefused) {
  const std::string cfg = kGolden + "/paper_4link_dropped_frames.yaml";
  std::ifstream in(kGolden + "/paper_4link_dropped_frames.candump");
  std::stringstream text;
  text << in.rdbuf();
  const fs::path log = fs::temp_directory_path() / ("stiffrt_replay_fd_" + std::to_string(::getpid()) + ".candump");
  std::ofstream(log) << text.str() << "(0.000500) vcan9 124##5112233 R\n(0.000600) vcan9 124##4 R\n";
  Cmd c = run("replay --config " + cfg + " --log " + log.string() + " --compare");
  EXPECT_EQ(c.exit_code, 0) << c.out;
  EXPECT_NE(c.out.find("compare: bit-exact"), std::string::npos) << c.out;
  std::ofstream(log, std::ios::app) << "(0.000700) vcan9 124###8000112233 R\n";
  c = run("replay --config " + cfg + " --log " + log.string());
  fs::remove(log);
  EXPECT_EQ(c.exit_code, 2) << c.out;
  EXPECT_NE(c.out.find("CAN XL frame"), std::string::npos) << c.out;
}

TEST(ReplayCli, DivergenceAboveTheToleranceExitsOne) {
  // The same session against a config with another stiffness.
  std::ifstream in(kGolden + "/paper_4link_push.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::string from = "stiffness: [[1000, 0], [0, 1000]]";
  yaml.replace(yaml.find(from), from.size(), "stiffness: [[1100, 0], [0, 1000]]");
  const fs::path cfg = fs::path(kGolden) / ("changed_" + std::to_string(::getpid()) + ".yaml.tmp");
  std::ofstream(cfg) << yaml;
  const Cmd c = run("replay --config " + cfg.string() + " --log " + kGolden + "/paper_4link_push.candump --compare");
  const Cmd tolerated = run("replay --config " + cfg.string() + " --log " + kGolden +
                            "/paper_4link_push.candump --compare --torque-tolerance-Nm 1");
  fs::remove(cfg);
  EXPECT_EQ(c.exit_code, 1) << c.out;
  EXPECT_NE(c.out.find("compare: first divergence at tick"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("torque_Nm: recorded"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("result: FAIL"), std::string::npos) << c.out;
  EXPECT_EQ(tolerated.exit_code, 0) << tolerated.out;
  EXPECT_NE(tolerated.out.find("within tolerance"), std::string::npos) << tolerated.out;
}

TEST(ReplayCli, BadInputExitsTwoNamingTheProblem) {
  const std::string cfg = kGolden + "/paper_4link_push.yaml";
  const fs::path bad = fs::temp_directory_path() / ("stiffrt_replay_bad_" + std::to_string(::getpid()) + ".candump");
  std::ofstream(bad) << "(0.001000) a 001#FFFFFFFFFFFFFFFC T\n(0.001000) a 002#FFFFFFFFFFFFFFF T\n";
  const struct {
    std::string args, message;
  } cases[] = {
      {"replay --log x.candump", "missing required flag --config"},
      {"replay --config " + cfg, "missing required flag --log"},
      {"replay --config " + cfg + " --log /nonexistent.candump", "/nonexistent.candump: cannot open candump log: file not found"},
      {"replay --config " + cfg + " --log " + bad.string(), bad.string() + ":2:"},
      {"replay --config /nonexistent.yaml --log " + bad.string(), "/nonexistent.yaml"},
      {"replay --config " + cfg + " --log " + bad.string() + " --bogus", "--bogus"},
      {"replay --config " + cfg + " --log " + bad.string() + " --stop-tick -3", "--stop-tick"},
      {"replay --config " + cfg + " --log " + bad.string() + " --torque-tolerance-Nm 1", "needs --compare"},
      {"replay --config " + cfg + " --log " + bad.string() + " --stop-tick 3 --no-stop", "exclude each other"},
      {"replay --config " + cfg + " --log " + bad.string() + " --torque-tolerance-ticks 1", "needs --compare"},
      {"replay --config " + cfg + " --log " + bad.string() + " --compare --torque-tolerance-ticks 1 --torque-tolerance-Nm 1",
       "--torque-tolerance-ticks and --torque-tolerance-Nm exclude each other"},
      {"replay --config " + cfg + " --log " + bad.string() + " --compare --torque-tolerance-ticks 0",
       "--torque-tolerance-ticks: '0' is not a number of ticks (an integer in [1, 1000])"},
      {"replay --config " + cfg + " --log " + bad.string() + " --compare --torque-tolerance-ticks 1.5",
       "--torque-tolerance-ticks: '1.5' is not a number of ticks"},
  };
  for (const auto& k : cases) {
    const Cmd c = run(k.args);
    EXPECT_EQ(c.exit_code, 2) << k.args << "\n" << c.out;
    EXPECT_NE(c.out.find("stiffrt replay: error: "), std::string::npos) << c.out;
    EXPECT_NE(c.out.find(k.message), std::string::npos) << k.args << "\n" << c.out;
  }
  fs::remove(bad);
}
