// The stop, whatever ends the run (issue 21, bugs 2, 3 and 9): a closed
// stdout (`stiffrt ... | head -n 2`), every catchable signal that would end
// the process, a --record-can reader that never reads. Each must lead to the
// clean stop: torque ramp-down, the drives' exit-motor-mode frames at the end
// of the record, a summary that names the cause; and the stop is bounded in
// time whatever the output does. Mechanism: common/signal_policy.hpp (one
// policy for stiffrt and stiffrt-sim), common/checked_stdout.hpp, the CAN
// recorder's bounded writer.
//
// Real-time runs of the 4-link demo (in-process simulated robot). The test
// waits on the loop's status lines through a pipe (its own progress, no
// clock); `--seconds` is only a guard: a signal that is not handled ends the
// run by time, and the cause in the summary says so.
#include <fcntl.h>
#include <signal.h>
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
#include "scratch_files.hpp"
#include "subprocess.hpp"

namespace {

namespace fs = std::filesystem;
using stiffrt::test::Child;
using stiffrt::test::SpawnOptions;
const std::string kConfigDir = STIFFRT_CONFIG_DIR;

std::string dir() {
  static const std::string d = stiffrt::test_support::scratch_dir("hostile_stop_");
  return d;
}

using stiffrt::test_support::slurp;

bool is_status_line(const std::string& line) { return line.starts_with("t="); }

struct RunFiles {
  std::string summary, record;
  std::vector<std::string> argv(const std::string& seconds) const {
    return {STIFFRT_BIN, "--config", kConfigDir + "/demo_4link_sim.yaml", "--seconds", seconds,
            "--summary-json", summary, "--record-can", record};
  }
};
RunFiles files(const std::string& name) { return {dir() + "/" + name + ".json", dir() + "/" + name + ".log"}; }

// The last frame sent to each of the demo's four drives (buses a, b; ids
// 1, 2) is MIT's exit-motor-mode command: the drives were told to let go.
void expect_drives_released(const std::string& record) {
  std::vector<std::string> last(4);
  std::istringstream in(slurp(record));
  for (std::string line; std::getline(in, line);) {
    if (!line.ends_with(" T")) continue;
    const auto iface = line.find(") ") + 2;
    const std::string bus = line.substr(iface, 1);
    const int id = std::stoi(line.substr(iface + 2, 3), nullptr, 16);
    if ((bus == "a" || bus == "b") && (id == 1 || id == 2)) last[(bus == "b" ? 2 : 0) + id - 1] = line;
  }
  for (int j = 0; j < 4; ++j) {
    EXPECT_NE(last[j].find("#FFFFFFFFFFFFFFFD"), std::string::npos) << "drive " << j + 1 << ": " << last[j];
  }
}

nlohmann::json summary_of(const RunFiles& r) {
  const std::string text = slurp(r.summary);
  if (text.empty()) return nlohmann::json::object();  // no summary written: the process died
  return nlohmann::json::parse(text);
}

// ---- bug 2: stdout closed by its reader

TEST(HostileStop, ClosedStdoutStopsTheLoopCleanly) {
  const RunFiles f = files("head");
  SpawnOptions o;
  o.stdout_pipe = true;
  const Child c = stiffrt::test::spawn(f.argv("20"), "head", o);
  // `| head -n 2`: two lines, then the reader is gone.
  std::string seen;
  int lines = 0;
  stiffrt::test::read_lines_until(c.out_read_fd, seen, [&](const std::string&) { return ++lines == 2; });
  ::close(c.out_read_fd);
  const int rc = stiffrt::test::wait_exit(c);
  const std::string err = stiffrt::test::read_file(c.err_path);
  EXPECT_EQ(rc, 3) << err;  // 141: killed by SIGPIPE, no stop
  EXPECT_NE(err.find("stdout closed (EPIPE): stopping"), std::string::npos) << err;
  EXPECT_NE(err.find("stdout: write failed: Broken pipe"), std::string::npos) << err;
  const auto s = summary_of(f);
  ASSERT_FALSE(s.empty()) << err;
  EXPECT_EQ(s["stop_cause"], "stdout closed (EPIPE)");
  EXPECT_EQ(s["end_mode"], "shutdown");
  EXPECT_LT(s["ticks"].get<double>(), 20'000.0);  // stopped by the pipe, not by --seconds
  expect_drives_released(f.record);
}

// ---- bug 3: every catchable signal that would end the process

struct SignalRow {
  std::string name;  // as the summary names it
  int signo;
};
void PrintTo(const SignalRow& row, std::ostream* os) { *os << row.name; }


class HostileSignal : public ::testing::TestWithParam<SignalRow> {};

TEST_P(HostileSignal, StopsTheLoopCleanlyAndIsNamed) {
  const SignalRow& row = GetParam();
  const RunFiles f = files("signal_" + row.name);
  SpawnOptions o;
  o.stdout_pipe = true;
  const Child c = stiffrt::test::spawn(f.argv("20"), "signal_" + row.name, o);
  std::string transcript;
  ASSERT_TRUE(stiffrt::test::read_lines_until(c.out_read_fd, transcript, is_status_line)) << transcript;
  ::kill(c.pid, row.signo);
  stiffrt::test::drain_and_close(c.out_read_fd, transcript);
  const int rc = stiffrt::test::wait_exit(c);
  const std::string err = stiffrt::test::read_file(c.err_path);
  EXPECT_EQ(rc, 0) << err;  // 128 + signal before the fix
  const auto s = summary_of(f);
  ASSERT_FALSE(s.empty()) << "no summary: " << err;
  EXPECT_EQ(s["stop_cause"], row.name);
  EXPECT_EQ(s["end_mode"], "shutdown");
  EXPECT_NE(transcript.find("stop asked by " + row.name), std::string::npos) << transcript;
  expect_drives_released(f.record);
}

INSTANTIATE_TEST_SUITE_P(
    EveryTerminatingSignal, HostileSignal,
    ::testing::Values(SignalRow{"SIGHUP", SIGHUP}, SignalRow{"SIGQUIT", SIGQUIT}, SignalRow{"SIGUSR1", SIGUSR1},
                      SignalRow{"SIGUSR2", SIGUSR2}, SignalRow{"SIGALRM", SIGALRM}, SignalRow{"SIGTSTP", SIGTSTP},
                      SignalRow{"SIGXCPU", SIGXCPU}, SignalRow{"SIGPWR", SIGPWR}, SignalRow{"SIGVTALRM", SIGVTALRM},
                      SignalRow{"SIGSEGV", SIGSEGV}, SignalRow{"SIGRTMIN+1", SIGRTMIN + 1},
                      SignalRow{"SIGTERM", SIGTERM}, SignalRow{"SIGINT", SIGINT}),
    [](const auto& info) {
      std::string n = info.param.name;
      std::erase(n, '+');
      return n;
    });

// SIGPIPE is ignored as a daemon does: the run goes on to its --seconds.
TEST(HostileStop, SigpipeIsIgnored) {
  const RunFiles f = files("sigpipe");
  SpawnOptions o;
  o.stdout_pipe = true;
  const Child c = stiffrt::test::spawn(f.argv("1.5"), "sigpipe", o);
  std::string transcript;
  ASSERT_TRUE(stiffrt::test::read_lines_until(c.out_read_fd, transcript, is_status_line)) << transcript;
  ::kill(c.pid, SIGPIPE);
  stiffrt::test::drain_and_close(c.out_read_fd, transcript);
  EXPECT_EQ(stiffrt::test::wait_exit(c), 0) << stiffrt::test::read_file(c.err_path);
  EXPECT_EQ(summary_of(f)["stop_cause"], "--seconds 1.5");
}

// stiffrt-sim, the robot's stand-in, follows the same policy.
TEST(HostileStop, SimulatorStopsCleanlyOnSighup) {
  SpawnOptions o;
  o.stdout_pipe = true;
  const Child c = stiffrt::test::spawn({STIFFRT_SIM_BIN, "--config", kConfigDir + "/sim/paper_4link.yaml", "--bus",
                                        "loopback:hostile_stop_sim", "--bus", "loopback:hostile_stop_sim_b",
                                        "--seconds", "20"},
                                       "sim_hup", o);
  std::string transcript;
  ASSERT_TRUE(stiffrt::test::read_lines_until(c.out_read_fd, transcript, [](const std::string& l) {
    return l.find(" tick=") != std::string::npos;
  })) << transcript;
  ::kill(c.pid, SIGHUP);
  stiffrt::test::drain_and_close(c.out_read_fd, transcript);
  EXPECT_EQ(stiffrt::test::wait_exit(c), 0);
  EXPECT_NE(stiffrt::test::read_file(c.err_path).find("stiffrt-sim: SIGHUP: stopping"), std::string::npos);
  EXPECT_NE(transcript.find("stopped after"), std::string::npos) << transcript;
}

// ---- bug 9: a --record-can reader that never reads

std::string fifo(const std::string& name) { return stiffrt::test_support::make_fifo(dir(), name); }

// 2 s of lockstep loop time is about 16 000 lines, far more than the pipe's
// 64 KiB: the writer stalls on the first 1 500. The run must still end, with
// the record reported incomplete (exit 3), under a `timeout -s KILL 60` that
// says 137 for the hang of before (TERM was blocked: only KILL ended it).
TEST(HostileStop, StalledRecordReaderCannotHoldTheStop) {
  const std::string f = fifo("stalled.fifo");
  const int rd = ::open(f.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);  // held, never read
  ASSERT_GE(rd, 0);
  const std::string summary = dir() + "/stalled.json";
  const auto r = stiffrt::test::run({"/usr/bin/timeout", "-s", "KILL", "60", STIFFRT_BIN, "--config", kConfigDir + "/demo_4link_sim.yaml",
                                     "--lockstep", "--seconds", "2", "--record-can", f, "--summary-json", summary},
                                    "stalled");
  ::close(rd);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  const auto s = nlohmann::json::parse(slurp(summary));
  EXPECT_EQ(s["end_mode"], "shutdown");
  EXPECT_TRUE(s["can_record"]["incomplete"].get<bool>());
  EXPECT_GT(s["can_record"]["dropped"].get<std::uint64_t>(), 0u);
  EXPECT_LT(s["can_record"]["written"].get<std::uint64_t>(), 4000u);  // what the pipe took, whole lines
}

// TERM still works while the record's reader is stalled (real time): by
// the first status line the pipe is full (500 ticks of 8 frames against its
// 1 500 lines). Under `timeout -s KILL 60`, which hands our TERM on: the
// hang of before (the writer thread stuck in write(), joined for ever) is
// exit 137 here, not a hung test.
TEST(HostileStop, TermStopsARunWhoseRecordReaderStalled) {
  const std::string f = fifo("stalled_term.fifo");
  const int rd = ::open(f.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  ASSERT_GE(rd, 0);
  const std::string summary = dir() + "/stalled_term.json";
  SpawnOptions o;
  o.stdout_pipe = true;
  const Child c = stiffrt::test::spawn({"/usr/bin/timeout", "-s", "KILL", "60", STIFFRT_BIN, "--config",
                                        kConfigDir + "/demo_4link_sim.yaml", "--seconds", "30", "--record-can", f,
                                        "--summary-json", summary},
                                       "stalled_term", o);
  std::string transcript;
  ASSERT_TRUE(stiffrt::test::read_lines_until(c.out_read_fd, transcript, is_status_line)) << transcript;
  ::kill(c.pid, SIGTERM);
  stiffrt::test::drain_and_close(c.out_read_fd, transcript);
  const int rc = stiffrt::test::wait_exit(c);
  ::close(rd);
  EXPECT_EQ(rc, 3) << stiffrt::test::read_file(c.err_path);
  const auto s = nlohmann::json::parse(slurp(summary));
  EXPECT_EQ(s["stop_cause"], "SIGTERM");
  EXPECT_EQ(s["end_mode"], "shutdown");
  EXPECT_GT(s["can_record"]["dropped_at_stop"].get<std::uint64_t>(), 0u);
}

}  // namespace
