// `stiffrt --trajectory-csv` as a user meets it: a lockstep run of the ready
// 4-link demo writes t_s,mode,q1..q4 every 10 ms of loop time, starting at
// the simulator's initial_q (from the config), through hold into active; the
// flag without --lockstep or --seconds is refused at start-up.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "subprocess.hpp"

namespace {

const std::string kDemo = std::string(STIFFRT_CONFIG_DIR) + "/demo_4link_sim.yaml";

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string c; std::getline(ss, c, ',');) out.push_back(c);
  return out;
}

// Property: rows every 10 ms (virtual time loses no tick) through the stop,
// none dropped, the first row (10 ms into hold) at the config's initial_q
// [0.3, 0.6, 0.6, 0.6] rad to within 1 mrad (the drive's 16-bit position
// field over ±12.5 rad is 0.38 mrad a step), the run passes hold and reaches active.
TEST(TrajectoryCsv, LockstepRunWritesQEveryTenMilliseconds) {
  const std::string csv = ::testing::TempDir() + "stiffrt_trajectory.csv";
  const auto r = stiffrt::test::run({STIFFRT_BIN, "--config", kDemo, "--lockstep", "--seconds", "1.5", "--lcm-url",
                                     "memq://", "--trajectory-csv", csv},
                                    "stiffrt_trajectory");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("trajectory: "), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find(" dropped\n", r.out.find("trajectory: ")), std::string::npos) << r.out;
  std::ifstream in(csv);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "t_s,mode,q1_rad,q2_rad,q3_rad,q4_rad");
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) rows.push_back(split(line));
  ASSERT_GE(rows.size(), 150u);
  bool hold = false, active = false;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), 6u) << i;
    EXPECT_NEAR(std::stod(rows[i][0]), 0.01 * static_cast<double>(i + 1), 1e-9) << i;
    hold |= rows[i][1] == "hold";
    active |= rows[i][1] == "active";
  }
  EXPECT_TRUE(hold);
  EXPECT_TRUE(active);
  const double q0[] = {0.3, 0.6, 0.6, 0.6};
  for (int j = 0; j < 4; ++j) EXPECT_NEAR(std::stod(rows[0][2 + j]), q0[j], 1e-3) << "joint " << j + 1;
}

TEST(TrajectoryCsv, NeedsLockstepAndSeconds) {
  const std::string csv = ::testing::TempDir() + "stiffrt_trajectory_bad.csv";
  auto r = stiffrt::test::run({STIFFRT_BIN, "--config", kDemo, "--seconds", "0.1", "--trajectory-csv", csv},
                              "stiffrt_trajectory_no_lockstep");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("--trajectory-csv needs --lockstep"), std::string::npos) << r.err;
  r = stiffrt::test::run({STIFFRT_BIN, "--config", kDemo, "--lockstep", "--trajectory-csv", csv},
                         "stiffrt_trajectory_no_seconds");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("--trajectory-csv needs --seconds"), std::string::npos) << r.err;
}

}  // namespace
