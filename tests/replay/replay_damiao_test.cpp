// A record of the OpenArm demo (Damiao motors, CAN FD frames) replays
// through the runtime bit for bit, and its commands are checked as commands:
// the replay reads a Damiao command or disable frame, classical or FD, as it
// reads an MIT one, so the recorded shutdown is found and a torque above a
// joint's limit fails the safety check. Before, every FD frame read as
// "unknown": 0 torque commands checked and the stop not found.
#include <gtest/gtest.h>

#include "replay_tool.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {

using Cmd = stiffrt::test::ToolRun;

Cmd run(const std::string& args) { return stiffrt::test::run_tool(args); }

const std::string kDemo = STIFFRT_CONFIG_DIR "/demo_openarm_sim.yaml";

fs::path recorded(const std::string& name) {
  const fs::path log = fs::temp_directory_path() / ("stiffrt_damiao_" + std::to_string(::getpid()) + "_" + name);
  const Cmd rec = run("--config " + kDemo + " --lockstep --seconds 0.4 --record-can " + log.string());
  if (rec.exit_code != 0) ADD_FAILURE() << "recording failed: " << rec.out;
  return log;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Command frames of the log counted here from the text: host-sent (T) FD
// frames to the ESC ids 1-7 that are not the enable/disable/zero frames.
int torque_commands_in(const std::string& text) {
  static const std::regex command(R"(^\(\S+\) can0 00[1-7]##[0-9A-F]([0-9A-F]{16}) T$)");
  int count = 0;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_match(line, m, command) && m[1].str().rfind("FFFFFFFFFFFFFF", 0) != 0) ++count;
  }
  return count;
}

int reported_commands(const std::string& out, const std::string& which) {
  const std::regex r("safety \\(" + which + "\\): (\\d+) torque commands");
  std::smatch m;
  return std::regex_search(out, m, r) ? std::stoi(m[1].str()) : -1;
}

TEST(ReplayDamiao, FdRecordReplaysBitExactWithEveryCommandChecked) {
  const fs::path log = recorded("ok.candump");
  const std::string text = slurp(log);
  const int commands = torque_commands_in(text);
  ASSERT_GT(commands, 7 * 300) << "the demo sends one FD command per joint per tick";
  const Cmd c = run("replay --config " + kDemo + " --log " + log.string() + " --compare");
  fs::remove(log);
  EXPECT_EQ(c.exit_code, 0) << c.out;
  EXPECT_NE(c.out.find("compare: bit-exact"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("inferred from the recorded shutdown"), std::string::npos) << c.out;
  EXPECT_EQ(reported_commands(c.out, "recorded"), commands) << c.out;
}

// 005##5 7FFF 7FF 000 000 FFF: the MIT torque code 0xFFF to joint 5, a
// DM4310 (±10 N·m range): +10 N·m, above the joint's 7 N·m limit, sent as a
// second sender's (R) CAN FD frame with BRS in the middle of the record.
TEST(ReplayDamiao, AnFdTorqueAboveTheLimitFailsTheSafetyCheck) {
  const fs::path log = recorded("over.candump");
  std::istringstream in(slurp(log));
  std::string out, line;
  int frames = 0;
  while (std::getline(in, line)) {
    out += line + "\n";
    if (line.rfind('(', 0) == 0 && ++frames == 1500) {
      out += line.substr(0, line.find(')') + 1) + " can0 005##17FFF7FF000000FFF R\n";
    }
  }
  std::ofstream(log) << out;
  const Cmd c = run("replay --config " + kDemo + " --log " + log.string() + " --compare");
  fs::remove(log);
  EXPECT_EQ(c.exit_code, 1) << c.out;
  EXPECT_NE(c.out.find("above the limit 7 N·m"), std::string::npos) << c.out;
}

// A capture by another process (candump -L: no direction marks) holds the
// start-up verification's register reads before the loop's first tick: a
// read of each survey register on 0x7FF and each motor's answer from its
// master id. They are counted and not fed; the loop's ticks line up as in
// its own record (before: tick 0 was a register read, "frame count:
// recorded 2 frames, produced 7").
TEST(ReplayDamiao, AnOutsideCaptureWithTheStartUpRegisterReadsReplaysBitExact) {
  const fs::path log = recorded("outside.candump");
  std::istringstream in(slurp(log));
  std::string body, line;
  std::string first_stamp;
  // Stamps moved 100 s on (the lockstep record starts at 0), " T" / " R"
  // dropped: an outside capture has no marks.
  const auto later = [](const std::string& stamp) {
    char text[32];
    std::snprintf(text, sizeof text, "(%.6f)", std::stod(stamp) + 100.0);
    return std::string(text);
  };
  while (std::getline(in, line)) {
    if (line.rfind('(', 0) != 0) continue;
    const std::size_t close = line.find(')');
    const std::string stamp = line.substr(1, close - 1);
    if (first_stamp.empty()) first_stamp = stamp;
    body += later(stamp) + line.substr(close + 1, line.size() - close - 3) + "\n";
  }
  ASSERT_FALSE(first_stamp.empty());
  const double t0 = std::stod(first_stamp) + 100.0 - 0.05;
  std::string start_up;
  const char* rids[] = {"0A", "15", "16", "17", "08", "07", "0E"};  // CTRL_MODE PMAX VMAX TMAX ESC_ID MST_ID sw_ver
  int n = 0;
  for (int esc = 1; esc <= 7; ++esc) {
    for (const char* rid : rids) {
      char stamp[32];
      std::snprintf(stamp, sizeof stamp, "(%.6f)", t0 + 1e-4 * n++);
      start_up += std::string(stamp) + " can0 7FF#0" + std::to_string(esc) + "0033" + rid + "00000000\n";
      start_up += std::string(stamp) + " can0 01" + std::to_string(esc) + "#0" + std::to_string(esc) + "0033" + rid +
                  "01000000\n";
    }
  }
  std::ofstream(log) << start_up << body;
  const Cmd c = run("replay --config " + kDemo + " --log " + log.string() + " --compare");
  fs::remove(log);
  EXPECT_EQ(c.exit_code, 0) << c.out;
  EXPECT_NE(c.out.find("compare: bit-exact"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("98 Damiao register frames of the start-up not fed"), std::string::npos) << c.out;
}

}  // namespace
