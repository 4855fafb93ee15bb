// Lost output (issue 21, bug 7 and the smaller ones): every executable's
// stdout and every file it was asked to write, sent to /dev/full, a pipe
// whose reader is gone, a FIFO (with a reader, without one, with one that
// leaves), and a file system that fills up (RLIMIT_FSIZE via prlimit: the
// write fails part way with EFBIG, as a full disk fails with ENOSPC). Each
// must end in exit 3 naming "stdout" or the path, and never leave a partly
// written file that looks complete. Mechanism: common/checked_stdout.hpp and
// common/output_file.hpp, used by every tool; the CAN recorder's writer.
#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "demo_config.hpp"
#include "process_table.hpp"
#include "scratch_files.hpp"
#include "subprocess.hpp"

namespace {

namespace fs = std::filesystem;
using stiffrt::test::Child;
using stiffrt::test::SpawnOptions;
const std::string kConfigDir = STIFFRT_CONFIG_DIR;

std::string dir() {
  static const std::string d = stiffrt::test_support::scratch_dir("hostile_output_");
  return d;
}

using stiffrt::test_support::slurp;

struct Ran {
  int exit_code = -1;
  std::string out, err;
};

// argv with its stdout on fd (kept open by the caller), under `timeout 60`.
Ran run_with_stdout(std::vector<std::string> argv, int fd, const std::string& tag) {
  argv.insert(argv.begin(), {"/usr/bin/timeout", "60"});
  SpawnOptions o;
  o.stdout_fd = fd;
  const Child c = stiffrt::test::spawn(argv, tag, o);
  Ran r;
  r.exit_code = stiffrt::test::wait_exit(c);
  r.err = stiffrt::test::read_file(c.err_path);
  return r;
}
Ran run(std::vector<std::string> argv, const std::string& tag) {
  argv.insert(argv.begin(), {"/usr/bin/timeout", "60"});
  const auto f = stiffrt::test::run(argv, tag);
  return {f.exit_code, f.out, f.err};
}

// A pipe's write end whose read end is already closed: every write is EPIPE.
int closed_pipe() {
  int p[2];
  if (::pipe2(p, O_CLOEXEC) != 0) throw std::runtime_error("pipe2");
  ::close(p[0]);
  return p[1];
}

std::string fifo(const std::string& name) { return stiffrt::test_support::make_fifo(dir(), name); }

// Reads a FIFO opened before the writer started to its end (the writer's
// close), without a clock: poll blocks until the writer writes or goes.
std::string read_fifo_to_end(int fd) {
  std::string got;
  char buf[4096];
  for (;;) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, -1) < 0) continue;
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n == 0) break;
    if (n < 0) continue;  // EAGAIN: nothing yet
    got.append(buf, static_cast<std::size_t>(n));
  }
  return got;
}

// Files in dir() whose names start with "." and hold ".tmp.": temporaries left behind.
int temporaries_left() {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir())) {
    const std::string name = e.path().filename().string();
    n += name.starts_with(".") && name.find(".tmp.") != std::string::npos;
  }
  return n;
}

std::string recorded_log() {
  static const std::string path = stiffrt::test_support::record_demo_run(dir() + "/recorded.log", "0.2", "out_record");
  return path;
}

// ---- stdout of every command: /dev/full and a closed pipe

struct StdoutRow {
  std::string name;
  std::function<std::vector<std::string>()> argv;
};
void PrintTo(const StdoutRow& row, std::ostream* os) { *os << row.name; }


std::vector<StdoutRow> stdout_rows() {
  const std::string two_link = kConfigDir + "/paper_2link.yaml";
  const std::string four_link = kConfigDir + "/paper_4link.yaml";
  const std::string joints = kConfigDir + "/sim/paper_4link_joints.yaml";
  return {
      {"AnalyzeModel", [=] { return std::vector<std::string>{STIFFRT_ANALYZE_BIN, "model", "--config", kConfigDir + "/robots/paper_2link.yaml", "--q-deg", "30,60"}; }},
      {"AnalyzeModelJson",
       [=] { return std::vector<std::string>{STIFFRT_ANALYZE_BIN, "model", "--config", kConfigDir + "/robots/paper_2link.yaml", "--q-deg", "30,60", "--json"}; }},
      {"AnalyzeRegion", [=] { return std::vector<std::string>{STIFFRT_ANALYZE_BIN, "region", "--config", two_link, "--pose", "A"}; }},
      {"AnalyzeRegionJson",
       [=] { return std::vector<std::string>{STIFFRT_ANALYZE_BIN, "region", "--config", two_link, "--pose", "A", "--json"}; }},
      {"AnalyzeOptimizeJson",
       [=] {
         return std::vector<std::string>{STIFFRT_ANALYZE_BIN, "optimize", "--config", four_link, "--pose", "A",
                                         "--direction", "1,0", "--iterations", "2", "--json"};
       }},
      {"AnalyzeSweep", [=] { return std::vector<std::string>{STIFFRT_ANALYZE_BIN, "sweep", "--config", two_link, "--poses", "A,B"}; }},
      {"AnalyzeHelp", [=] { return std::vector<std::string>{STIFFRT_ANALYZE_BIN, "--help"}; }},
      {"CanDecode", [=] { return std::vector<std::string>{STIFFRT_CAN_BIN, "decode", recorded_log(), "--config", joints}; }},
      {"CanBudget", [=] { return std::vector<std::string>{STIFFRT_CAN_BIN, "budget", "--config", joints}; }},
      {"ReplayReport",
       [=] {
         return std::vector<std::string>{STIFFRT_BIN, "replay", "--config", kConfigDir + "/demo_4link_sim.yaml", "--log",
                                         recorded_log(), "--compare"};
       }},
      {"RunSummary",
       [=] {
         return std::vector<std::string>{STIFFRT_BIN, "--config", kConfigDir + "/demo_4link_sim.yaml", "--lockstep",
                                         "--seconds", "0.05"};
       }},
  };
}

class LostStdout : public ::testing::TestWithParam<StdoutRow> {};

TEST_P(LostStdout, DevFullIsExit3NamingStdout) {
  const int full = ::open("/dev/full", O_WRONLY | O_CLOEXEC);
  ASSERT_GE(full, 0);
  const Ran r = run_with_stdout(GetParam().argv(), full, "full_" + GetParam().name);
  ::close(full);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("stdout: write failed: No space left on device"), std::string::npos) << r.err;
}

TEST_P(LostStdout, ClosedPipeIsExit3NotSigpipe) {
  const int w = closed_pipe();
  const Ran r = run_with_stdout(GetParam().argv(), w, "pipe_" + GetParam().name);
  ::close(w);
  EXPECT_EQ(r.exit_code, 3) << r.err;  // 141 = killed by SIGPIPE
  EXPECT_NE(r.err.find("stdout: write failed: Broken pipe"), std::string::npos) << r.err;
}

INSTANTIATE_TEST_SUITE_P(EveryTool, LostStdout, ::testing::ValuesIn(stdout_rows()),
                         [](const auto& info) { return info.param.name; });

// The neighbour that must keep working: a FIFO with a reader gets all of
// stdout, and the exit code stays 0.
TEST(LostStdout, AFifoWithAReaderGetsEverything) {
  const std::string f = fifo("stdout.fifo");
  const int rd = ::open(f.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  ASSERT_GE(rd, 0);
  const int wr = ::open(f.c_str(), O_WRONLY | O_CLOEXEC);
  ASSERT_GE(wr, 0);
  SpawnOptions o;
  o.stdout_fd = wr;
  const Child c = stiffrt::test::spawn({STIFFRT_CAN_BIN, "decode", recorded_log(), "--config",
                                        kConfigDir + "/sim/paper_4link_joints.yaml"},
                                       "fifo_decode", o);
  ::close(wr);
  const std::string got = read_fifo_to_end(rd);
  ::close(rd);
  EXPECT_EQ(stiffrt::test::wait_exit(c), 0);
  const auto plain = run({STIFFRT_CAN_BIN, "decode", recorded_log(), "--config", kConfigDir + "/sim/paper_4link_joints.yaml"},
                         "plain_decode");
  EXPECT_EQ(got, plain.out);
  EXPECT_GT(got.size(), 65536u);  // more than a pipe holds: the reader was waited for
}

// ---- files: --svg, replay --out, --summary-json, --trajectory-csv

std::vector<std::string> region_svg(const std::string& path) {
  return {STIFFRT_ANALYZE_BIN, "region", "--config", kConfigDir + "/paper_2link.yaml", "--pose", "A", "--svg", path};
}
std::vector<std::string> replay_out(const std::string& path) {
  return {STIFFRT_BIN, "replay", "--config", kConfigDir + "/demo_4link_sim.yaml", "--log", recorded_log(), "--out", path};
}
std::vector<std::string> with_fsize_limit(std::vector<std::string> argv, const std::string& bytes) {
  argv.insert(argv.begin(), {"/usr/bin/prlimit", "--fsize=" + bytes});
  return argv;
}

TEST(LostFile, SvgToDevFullIsExit3NamingThePath) {
  const Ran r = run(region_svg("/dev/full"), "svg_full");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("--svg /dev/full: write failed: No space left on device"), std::string::npos) << r.err;
}

TEST(LostFile, SvgOnAFullFileSystemLeavesNoFile) {
  const std::string svg = dir() + "/full_fs.svg";
  fs::remove(svg);
  const Ran r = run(with_fsize_limit(region_svg(svg), "1000"), "svg_fsize");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("--svg " + svg + ": write failed: File too large"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(svg));  // the 0-byte or 1000-byte file of before
  EXPECT_EQ(temporaries_left(), 0);
}

TEST(LostFile, SvgOverAnEarlierFileKeepsItWhenTheWriteFails) {
  const std::string svg = dir() + "/earlier.svg";
  std::ofstream(svg) << "<svg>earlier</svg>\n";
  const Ran r = run(with_fsize_limit(region_svg(svg), "1000"), "svg_earlier");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_EQ(slurp(svg), "<svg>earlier</svg>\n");
  EXPECT_EQ(temporaries_left(), 0);
}

TEST(LostFile, SvgToAFifoWithAReaderIsWrittenInPlace) {
  const std::string f = fifo("plot.fifo");
  const int rd = ::open(f.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  ASSERT_GE(rd, 0);
  const Child c = stiffrt::test::spawn(region_svg(f), "svg_fifo");
  const std::string got = read_fifo_to_end(rd);
  ::close(rd);
  EXPECT_EQ(stiffrt::test::wait_exit(c), 0) << stiffrt::test::read_file(c.err_path);
  struct stat st {};
  ASSERT_EQ(::stat(f.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));  // not renamed over by a regular file
  const std::string regular = dir() + "/regular.svg";
  ASSERT_EQ(run(region_svg(regular), "svg_regular").exit_code, 0);
  EXPECT_EQ(got, slurp(regular));
}

TEST(LostFile, SvgToAFifoWithoutReaderIsExit3AtOnce) {
  const Ran r = run(region_svg(fifo("no_reader.fifo")), "svg_noreader");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("a FIFO with no reader"), std::string::npos) << r.err;
}

TEST(LostFile, ReplayOutToDevFullIsExit3) {
  const Ran r = run(replay_out("/dev/full"), "replay_full");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("--out /dev/full: write failed"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("result: PASS"), std::string::npos);  // the verdict still printed
}

TEST(LostFile, ReplayOutOnAFullFileSystemLeavesNoFile) {
  const std::string out = dir() + "/replayed.log";
  fs::remove(out);
  const Ran r = run(with_fsize_limit(replay_out(out), "4096"), "replay_fsize");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(temporaries_left(), 0);
}

TEST(LostFile, ReplayOutFifoWithoutReaderIsRefusedBeforeTheReplay) {
  const Ran r = run(replay_out(fifo("replay.fifo")), "replay_fifo");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("a FIFO with no reader"), std::string::npos) << r.err;
  EXPECT_EQ(r.out.find("result:"), std::string::npos);  // refused before any work
}

// The capability map streams its CSV: a write failure stops the run at the
// chunk that failed, exit 3 naming the path, and never leaves a partial file
// (or a temporary) under the name (/dev/full: AnalyzeMap.LostOutputIsExit3).
std::vector<std::string> map_out(const std::string& path) {
  return {STIFFRT_ANALYZE_BIN, "map", "--config", kConfigDir + "/paper_4link.yaml", "--box",
          "0.08:0.72:0.08,-0.4:0.4:0.08", "--out", path};
}

TEST(LostFile, MapOutOnAFullFileSystemKeepsTheEarlierFile) {
  const std::string csv = dir() + "/map.csv";
  std::ofstream(csv) << "earlier\n";
  const Ran r = run(with_fsize_limit(map_out(csv), "4096"), "map_fsize");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("--out " + csv + ": write failed: File too large"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(csv), "earlier\n");
  EXPECT_EQ(temporaries_left(), 0);
}

std::vector<std::string> lockstep(std::vector<std::string> extra, const std::string& seconds = "0.1") {
  std::vector<std::string> a = {STIFFRT_BIN, "--config", kConfigDir + "/demo_4link_sim.yaml", "--lockstep",
                                "--seconds", seconds};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

TEST(LostFile, SummaryJsonToDevFullIsExit3) {
  const Ran r = run(lockstep({"--summary-json", "/dev/full"}), "summary_full");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("--summary-json /dev/full: write failed"), std::string::npos) << r.err;
}

TEST(LostFile, TrajectoryCsvToDevFullIsExit3) {
  const Ran r = run(lockstep({"--trajectory-csv", "/dev/full"}), "trajectory_full");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("--trajectory-csv /dev/full: write failed"), std::string::npos) << r.err;
}

// A FIFO without a reader used to block the start-up in open() with no word.
TEST(LostFile, SummaryJsonFifoWithoutReaderIsRefusedAtStartUp) {
  const Ran r = run(lockstep({"--summary-json", fifo("summary.fifo")}), "summary_fifo");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--summary-json " + dir() + "/summary.fifo: a FIFO with no reader"), std::string::npos) << r.err;
}

TEST(LostFile, RecordCanFifoWithoutReaderIsRefusedAtStartUp) {
  const Ran r = run(lockstep({"--record-can", fifo("record.fifo")}), "record_fifo");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--record-can " + dir() + "/record.fifo: a FIFO with no reader"), std::string::npos) << r.err;
}

// The summary JSON into a FIFO whose reader came first: opened at start-up
// and held, so the reader sees one whole document at the end.
TEST(LostFile, SummaryJsonFifoWithAReaderGetsTheWholeDocument) {
  const std::string f = fifo("summary_reader.fifo");
  const int rd = ::open(f.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  ASSERT_GE(rd, 0);
  std::vector<std::string> argv = lockstep({"--summary-json", f});
  argv.insert(argv.begin(), {"/usr/bin/timeout", "60"});  // the open of before blocked for ever
  const Child c = stiffrt::test::spawn(argv, "summary_reader");
  const std::string got = read_fifo_to_end(rd);
  ::close(rd);
  EXPECT_EQ(stiffrt::test::wait_exit(c), 0) << stiffrt::test::read_file(c.err_path);
  const auto j = nlohmann::json::parse(got);
  EXPECT_EQ(j["end_mode"], "shutdown");
}

// A full disk during --record-can: the file ends at a whole line, and the
// summary's `written` is exactly its number of lines.
TEST(LostFile, RecordCanOnAFullFileSystemEndsAtAWholeLine) {
  const std::string log = dir() + "/full.log";
  const std::string summary = dir() + "/full_summary.json";
  const Ran r = run(with_fsize_limit(lockstep({"--record-can", log, "--summary-json", summary}, "0.5"), "50000"),
                    "record_fsize");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  const std::string text = slurp(log);
  ASSERT_FALSE(text.empty());
  EXPECT_LE(text.size(), 50000u);
  EXPECT_EQ(text.back(), '\n') << "torn last line: ..." << text.substr(text.size() - std::min<std::size_t>(text.size(), 40));
  const auto lines = static_cast<std::uint64_t>(std::count(text.begin(), text.end(), '\n'));
  const auto j = nlohmann::json::parse(slurp(summary));
  EXPECT_EQ(j["can_record"]["written"].get<std::uint64_t>(), lines);
  EXPECT_GT(j["can_record"]["write_errors"].get<std::uint64_t>(), 0u);
  EXPECT_TRUE(j["can_record"]["incomplete"].get<bool>());
}

}  // namespace
