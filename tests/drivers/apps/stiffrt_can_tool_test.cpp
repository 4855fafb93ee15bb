// The stiffrt-can tool, run as a person would: a recorded log in, CSV of
// joint values out, checked against values worked out by hand.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "stiffrt/drivers/logs/candump_log.hpp"
#include "stiffrt/drivers/joint_map/joint_bus_map.hpp"

#ifdef STIFFRT_CAN_TOOL
using namespace stiffrt::drivers;

namespace {
const std::string kArm7 = STIFFRT_TEST_DATA_DIR "/arm7_three_buses.yaml";

struct ToolRun {
  int status;
  std::string out;
};

ToolRun run(const std::string& args) {
  const std::string cmd = std::string(STIFFRT_CAN_TOOL) + " " + args + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (const std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  const int status = ::pclose(p);
  return {WEXITSTATUS(status), out};
}

std::vector<std::vector<std::string>> csv_rows(const std::string& out) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("time_s,", 0) == 0 || line.rfind("stiffrt-can:", 0) == 0) continue;
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream ls(line);
    while (std::getline(ls, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    rows.push_back(cells);
  }
  return rows;
}

std::string temp_file(const std::string& name) {
  return (std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_" + name)).string();
}
}  // namespace

TEST(StiffrtCanTool, DecodePrintsJointValuesOverTime) {
  JointBusMap map(load_joint_map(kArm7));
  std::vector<LogRecord> log;
  // 1) enter motor mode on joint 1 (bus a)
  std::array<CanFrame, 16> frames;
  map.enable_frames(frames);
  log.push_back({frames[0], "a", Direction::kTx});
  log.back().frame.timestamp_ns = 1'000'000'000;
  // 2) torque command of 1 N m on joint 1
  std::array<double, 7> tau = {1.0, 0, 0, 0, 0, 0, 0};
  map.encode_torques(tau, frames);
  log.push_back({frames[0], "a", Direction::kTx});
  log.back().frame.timestamp_ns = 1'001'000'000;
  // 3) reply from wrist_roll (bus c, drive 2): p 0xFFFF, v 0xFFF, t 0x000
  CanFrame reply;
  reply.len = 6;
  reply.data = {0x02, 0xFF, 0xFF, 0xFF, 0xF0, 0x00};
  reply.timestamp_ns = 1'001'500'000;
  log.push_back({reply, "c", Direction::kRx});
  // 4) a frame on an interface the config does not know
  log.push_back({reply, "can9", Direction::kRx});
  const std::string log_path = temp_file("tool.log");
  write_candump_file(log_path, log);

  const ToolRun r = run("decode " + log_path + " --config " + kArm7);
  std::filesystem::remove(log_path);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto rows = csv_rows(r.out);
  ASSERT_EQ(rows.size(), 3u) << r.out;
  EXPECT_EQ(rows[0][0], "1.000000");
  EXPECT_EQ(rows[0][2], "1");
  EXPECT_EQ(rows[0][4], "enter_motor_mode");
  EXPECT_EQ(rows[1][4], "command");
  // torque code floor((1 + 18) * 4095 / 36) = 2161 -> 2161 * 36 / 4095 - 18
  EXPECT_NEAR(std::stod(rows[1][7]), 2161.0 * 36.0 / 4095.0 - 18.0, 1e-5);
  EXPECT_EQ(rows[2][2], "7");
  EXPECT_EQ(rows[2][3], "wrist_roll");
  EXPECT_EQ(rows[2][4], "feedback");
  // direction -1, gear 2, zero offset -1: q = -(12.5 + 1) / 2, qd = -65 / 2, tau = 36
  EXPECT_DOUBLE_EQ(std::stod(rows[2][5]), -6.75);
  EXPECT_DOUBLE_EQ(std::stod(rows[2][6]), -32.5);
  EXPECT_DOUBLE_EQ(std::stod(rows[2][7]), 36.0);
  EXPECT_NE(r.out.find("1 on interfaces not in"), std::string::npos) << r.out;
}

// A log recorded by Debian 12's candump (FD lines with FDF in the nibble)
// decodes; a CAN XL line stops it at that line.
TEST(StiffrtCanTool, DecodeReadsDebian12FdLinesAndRefusesCanXl) {
  const std::string log_path = temp_file("debian12.log");
  {
    std::FILE* f = std::fopen(log_path.c_str(), "w");
    // reply of wrist_roll (bus c, drive 2) as above, then FD frames nobody maps
    std::fputs("(1797458661.353000) c 000#02FFFFFFF000\n"
               "(1797458661.353500) c 000#02FFFFFFF00099\n"  // current bgkatz: + 24 V (0x99)
               "(1797458661.353860) c 124##5112233\n"
               "(1797458661.353870) c 124##7112233\n",
               f);
    std::fclose(f);
  }
  ToolRun r = run("decode " + log_path + " --config " + kArm7);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto rows = csv_rows(r.out);
  ASSERT_EQ(rows.size(), 2u) << r.out;
  EXPECT_EQ(rows[0][3], "wrist_roll");
  EXPECT_DOUBLE_EQ(std::stod(rows[0][5]), -6.75);
  EXPECT_EQ(rows[0][12], "");  // 6-byte reply: no bus voltage
  EXPECT_DOUBLE_EQ(std::stod(rows[1][5]), -6.75);
  EXPECT_DOUBLE_EQ(std::stod(rows[1][12]), 24.0);
  {
    std::FILE* f = std::fopen(log_path.c_str(), "a");
    std::fputs("(1797458661.353900) c 124###8000112233\n", f);
    std::fclose(f);
  }
  r = run("decode " + log_path + " --config " + kArm7);
  std::filesystem::remove(log_path);
  EXPECT_EQ(r.status, 2);  // bad input exits 2, like every tool
  EXPECT_NE(r.out.find(log_path + ":5: CAN XL frame"), std::string::npos) << r.out;
}

TEST(StiffrtCanTool, BadInputsGiveClearErrorsAndNonZeroExit) {
  ToolRun r = run("decode");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("decode needs a LOG file"), std::string::npos) << r.out;
  r = run("decode x.log");
  EXPECT_NE(r.out.find("needs --config"), std::string::npos) << r.out;
  r = run("frobnicate --config " + kArm7);
  EXPECT_EQ(r.status, 2);
  r = run("decode /nonexistent.log --config " + kArm7);
  EXPECT_EQ(r.status, 2);  // bad input exits 2, like every tool
  EXPECT_NE(r.out.find("/nonexistent.log: cannot open"), std::string::npos) << r.out;
  const std::string bad = temp_file("bad.log");
  {
    std::FILE* f = std::fopen(bad.c_str(), "w");
    std::fputs("(1.000000) a 001#00\n(1.0000) a 001#00\n", f);
    std::fclose(f);
  }
  r = run("decode " + bad + " --config " + kArm7);
  std::filesystem::remove(bad);
  EXPECT_EQ(r.status, 2);  // bad input exits 2, like every tool
  EXPECT_NE(r.out.find(bad + ":2: timestamp needs exactly 6 digits"), std::string::npos) << r.out;
}

TEST(StiffrtCanTool, BudgetPrintsEveryBus) {
  const ToolRun r = run("budget --config " + kArm7);
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("bus a: 3 joints need 750 of 1000 bit-times"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("bus c:"), std::string::npos) << r.out;
}
#endif
