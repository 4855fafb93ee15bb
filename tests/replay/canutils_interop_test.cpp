// can-utils interoperability beyond candump_log_test.cpp (which checks that
// log2asc reads what we write):
//  - our reader and can-utils' own parser (log2long, which shares
//    parse_canframe() with canplayer) agree frame by frame on can-utils-style
//    sample logs — every kind: standard, extended, RTR, CAN FD, error frames;
//  - a log survives ours → log2asc → asc2log → ours (what ASC keeps);
//  - canplayer replays our lines (its stdout=IF hook), where the kernel has
//    AF_CAN; otherwise the test says so and checks canplayer's documented
//    line rules instead.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "stiffrt/drivers/logs/candump_log.hpp"

using namespace stiffrt::drivers;
namespace fs = std::filesystem;

namespace {

bool have(const char* tool) {
  return std::system((std::string("command -v ") + tool + " >/dev/null 2>&1").c_str()) == 0;
}

struct Cmd {
  int status = -1;
  std::string out;
};

Cmd run(const std::string& command) {
  Cmd c;
  FILE* p = ::popen(command.c_str(), "r");
  if (p == nullptr) return c;
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) c.out.append(buf, n);
  c.status = ::pclose(p);
  return c;
}

fs::path scratch_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("stiffrt_interop_" + name + "_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

// One frame as log2long prints it: "(ts)  if  ID  [len]  bytes ..." where ID
// carries the error flag (0x20000000) for error frames, "[NN]" (two digits)
// marks CAN FD and "remote request" an RTR frame.
struct LongFrame {
  std::string interface;
  std::uint32_t id_field = 0;
  bool extended_width = false;   // 8 hex digits
  bool fd = false;
  bool rtr = false;
  std::size_t len = 0;
  std::vector<std::uint8_t> data;
};

std::vector<LongFrame> parse_log2long(const std::string& text) {
  std::vector<LongFrame> frames;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string ts, id, len;
    LongFrame f;
    ls >> ts >> f.interface >> id >> len;
    f.id_field = static_cast<std::uint32_t>(std::stoul(id, nullptr, 16));
    f.extended_width = id.size() == 8;
    f.fd = len.size() == 4;  // "[12]" vs "[8]"
    f.len = std::stoul(len.substr(1, len.size() - 2));
    std::string tok;
    while (ls >> tok) {
      if (tok == "remote") f.rtr = true;
      if (tok.size() != 2 || !std::isxdigit(static_cast<unsigned char>(tok[0])) ||
          !std::isxdigit(static_cast<unsigned char>(tok[1])))
        break;
      f.data.push_back(static_cast<std::uint8_t>(std::stoul(tok, nullptr, 16)));
    }
    frames.push_back(std::move(f));
  }
  return frames;
}

// log2long (can-utils 2020.11) stops at a line that is not a frame, while
// canplayer skips them: feed it only the frame lines, as canplayer would see them.
std::string frame_lines_only(const std::string& path) {
  std::ifstream in(path);
  std::string line, out;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] == '(') out += line + "\n";
  }
  return out;
}

void expect_same_as_log2long(const std::string& path) {
  const auto ours = read_candump_file(path);
  const fs::path dir = scratch_dir("log2long");
  const fs::path frames = dir / "frames.log";
  std::ofstream(frames) << frame_lines_only(path);
  const Cmd c = run("log2long < " + frames.string());
  fs::remove_all(dir);
  ASSERT_EQ(c.status, 0) << c.out;
  const auto theirs = parse_log2long(c.out);
  ASSERT_EQ(theirs.size(), ours.size()) << path;
  for (std::size_t i = 0; i < ours.size(); ++i) {
    const CanFrame& f = ours[i].frame;
    const LongFrame& t = theirs[i];
    SCOPED_TRACE(path + " frame " + std::to_string(i));
    EXPECT_EQ(ours[i].interface, t.interface);
    EXPECT_EQ(f.error ? (0x20000000u | f.id) : f.id, t.id_field);
    EXPECT_EQ(f.extended || f.error, t.extended_width);
    EXPECT_EQ(f.fd, t.fd);
    EXPECT_EQ(f.rtr, t.rtr);
    EXPECT_EQ(f.len, t.len);
    if (!f.rtr) {
      ASSERT_EQ(t.data.size(), f.len);
      for (std::size_t k = 0; k < f.len; ++k) EXPECT_EQ(f.data[k], t.data[k]) << "byte " << k;
    }
  }
}

}  // namespace

// The hand-written robot session (MIT drives on can0 recorded with
// `candump -l -x can0`, plus a J1939-style extended frame, an RTR and its
// answer, a controller error frame and CAN FD frames on can1) holds what we
// annotated, and can-utils' parser reads every frame the same way.
TEST(CanUtilsInterop, RobotSessionSampleReadsAsAnnotated) {
  const auto r = read_candump_file(STIFFRT_SHARED_TEST_DATA "/canutils_robot_session.log");
  ASSERT_EQ(r.size(), 28u);
  std::size_t tx = 0, rx = 0, replies = 0, ext = 0, fd = 0, rtr = 0, err = 0;
  for (const auto& rec : r) {
    tx += rec.direction == Direction::kTx;
    rx += rec.direction == Direction::kRx;
    replies += !rec.frame.extended && !rec.frame.error && rec.frame.id == 0 && rec.frame.len == 6;
    ext += rec.frame.extended;
    fd += rec.frame.fd;
    rtr += rec.frame.rtr;
    err += rec.frame.error;
  }
  EXPECT_EQ(tx, 14u);
  EXPECT_EQ(rx, 13u);   // the error frame has no direction mark
  EXPECT_EQ(replies, 10u);
  EXPECT_EQ(ext, 2u);   // 18FEF100 and the FD frame 1ABCDE00
  EXPECT_EQ(fd, 2u);
  EXPECT_EQ(rtr, 1u);
  EXPECT_EQ(err, 1u);
  EXPECT_EQ(r[13].frame.id, 0x004u);          // CAN_ERR_CRTL
  EXPECT_EQ(r[13].frame.data[1], 0x04);       // CAN_ERR_CRTL_RX_WARNING
  EXPECT_EQ(r[23].frame.fd_flags, kFdFlagBrs | kFdFlagEsi);
  EXPECT_EQ(r[23].frame.len, 16);
  EXPECT_EQ(r[6].frame.timestamp_ns - r[0].frame.timestamp_ns, 1'398'000);
}

TEST(CanUtilsInterop, OurReaderAgreesWithCanUtilsParserOnSampleLogs) {
  if (!have("log2long")) GTEST_SKIP() << "log2long (can-utils) is not installed: apt-get install can-utils";
  expect_same_as_log2long(STIFFRT_SHARED_TEST_DATA "/canutils_robot_session.log");
  expect_same_as_log2long(STIFFRT_DRIVERS_TEST_DATA "/canutils_sample.log");
}

// ours → log2asc → asc2log → ours keeps every frame on the wire, the relative
// timing and the direction; ASC keeps only "ErrorFrame", so for error frames
// just that survives.
TEST(CanUtilsInterop, LogSurvivesAscRoundTripThroughCanUtils) {
  if (!have("log2asc") || !have("asc2log")) GTEST_SKIP() << "log2asc/asc2log (can-utils) are not installed";
  const std::string sample = STIFFRT_SHARED_TEST_DATA "/canutils_robot_session.log";
  const auto before = read_candump_file(sample);
  const fs::path dir = scratch_dir("asc");
  const fs::path ours = dir / "ours.log", asc = dir / "ours.asc", back = dir / "back.log";
  write_candump_file(ours.string(), before);  // written by our writer, not the hand-written text
  ASSERT_EQ(run("log2asc -I " + ours.string() + " -O " + asc.string() + " can0 can1").status, 0);
  ASSERT_EQ(run("asc2log -I " + asc.string() + " -O " + back.string() + " 2>/dev/null").status, 0);
  const auto after = read_candump_file(back.string());
  fs::remove_all(dir);
  ASSERT_EQ(after.size(), before.size());
  for (std::size_t i = 0; i < before.size(); ++i) {
    SCOPED_TRACE("frame " + std::to_string(i));
    const CanFrame& a = before[i].frame;
    const CanFrame& b = after[i].frame;
    EXPECT_EQ(after[i].interface, before[i].interface);
    EXPECT_EQ(b.timestamp_ns - after[0].frame.timestamp_ns, a.timestamp_ns - before[0].frame.timestamp_ns);
    if (a.error) {
      EXPECT_TRUE(b.error);
      continue;
    }
    EXPECT_TRUE(same_on_wire(a, b));
    // ASC has Tx/Rx only: an unmarked frame comes back as received.
    const Direction want = before[i].direction == Direction::kTx ? Direction::kTx : Direction::kRx;
    EXPECT_EQ(after[i].direction, want);
  }
}

// canplayer's stdout=IF hook prints each replayed line; it still opens a
// CAN_RAW socket first, so it needs a kernel with AF_CAN.
TEST(CanUtilsInterop, CanplayerReplaysOurLines) {
  if (!have("canplayer")) GTEST_SKIP() << "canplayer (can-utils) is not installed";
  const auto records = read_candump_file(STIFFRT_SHARED_TEST_DATA "/canutils_robot_session.log");
  const fs::path dir = scratch_dir("canplayer");
  const fs::path log = dir / "ours.log";
  write_candump_file(log.string(), records);
  // canplayer's documented input rules (canplayer -h): lines not starting with
  // '(' are ignored, frames are "(sec.usec) IF FRAME"; ours never write anything else.
  std::ifstream in(log);
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(in, line)) {
    ASSERT_EQ(line.rfind('(', 0), 0u) << line;
    const auto close = line.find(") ");
    ASSERT_NE(close, std::string::npos) << line;
    EXPECT_EQ(line[close - 7], '.') << "six microsecond digits: " << line;
    lines.push_back(line);
  }
  const Cmd c = run("canplayer -t -I " + log.string() + " stdout=can0 stdout=can1 2>&1");
  fs::remove_all(dir);
  if (c.out.find("Address family not supported") != std::string::npos) {
    GTEST_SKIP() << "canplayer needs AF_CAN, which this kernel lacks; the line rules were checked";
  }
  ASSERT_EQ(c.status, 0) << c.out;
  EXPECT_EQ(std::count(c.out.begin(), c.out.end(), '\n'), static_cast<long>(lines.size())) << c.out;
}
