// stiffrt-analyze map's clean stop and progress: SIGINT/SIGTERM through the
// real handler, raised by the test hook at a known point or sent by another
// process after the first progress line (no sleeping, no timing); progress
// on a terminal only, or when asked; the rows streamed as chunks finish.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <algorithm>

#include "map_test_support.hpp"

namespace stiffrt::test_cli {
namespace {

// The run stops at the next point after SIGINT (raised by the test hook when
// 17 points are done, through the real handler): exit 130, one line saying
// how many, and the file holds exactly the first k rows of the full run.
TEST(AnalyzeMap, StopWritesTheFinishedRowsAndExits130) {
  int code = 0;
  const std::string full = run_map(k4Link + kBox99, "full.csv", code);
  ASSERT_EQ(code, 0);
  const std::vector<std::string> lines = split(full, '\n');
  std::string err;
  const std::string part = stopped_run(k4Link + kBox99 + " --threads 1", "17", code, err);
  EXPECT_EQ(code, 130) << err;
  EXPECT_NE(err.find("stopped after 17 of 99 points; "), std::string::npos) << err;
  EXPECT_NE(err.find("holds the first 17"), std::string::npos) << err;
  std::string prefix;
  for (int i = 0; i <= 17; ++i) prefix += lines[static_cast<std::size_t>(i)] + "\n";
  EXPECT_TRUE(part == prefix) << part;
  // Two threads: the other worker finishes its point, so k >= 17; still a prefix.
  const std::string part2 = stopped_run(k4Link + kBox99 + " --threads 2", "17", code, err);
  EXPECT_EQ(code, 130) << err;
  const std::size_t at = err.find("stopped after ");
  ASSERT_NE(at, std::string::npos) << err;
  const int k = std::stoi(err.substr(at + 14));
  EXPECT_GE(k, 17);
  EXPECT_LT(k, 99);
  EXPECT_EQ(full.compare(0, part2.size(), part2), 0);
  EXPECT_EQ(static_cast<int>(split(part2, '\n').size()) - 2, k);  // header + k rows + trailing ""
  // SIGTERM stops the same way.
  const std::string part3 = stopped_run(k4Link + kBox99 + " --threads 1", "17,TERM", code, err);
  EXPECT_EQ(code, 130) << err;
  EXPECT_TRUE(part3 == prefix);
}

// Progress goes to stderr only when asked (--progress) or on a terminal
// (here stderr is a file: nothing); with --progress the last line says all
// points are done, with the rate and the time left.
TEST(AnalyzeMap, ProgressOnlyWhenAskedOrOnATerminal) {
  int code = 0;
  std::string err;
  run_map(k4Link + kBox99, "quiet.csv", code, &err);
  ASSERT_EQ(code, 0);
  EXPECT_TRUE(err.empty()) << err;
  run_map(k4Link + kBox99 + " --progress", "loud.csv", code, &err);
  ASSERT_EQ(code, 0);
  EXPECT_NE(err.find("map: 99/99 points (100.0 %), "), std::string::npos) << err;
  EXPECT_NE(err.find(" points/s, 0:00 left\n"), std::string::npos) << err;
  EXPECT_EQ(err.find('\r'), std::string::npos);  // lines, not a redrawn terminal line
}

// Ctrl-C from outside: the map runs with --progress into a pipe; once its
// first progress line arrives (the run is under way: no sleeping, no
// timing) the test sends SIGINT. Exit 130, and the file is byte for byte the
// run stopped by the hook after the same k points on one thread.
TEST(AnalyzeMap, SigintFromAnotherProcessKeepsTheFinishedRows) {
  const std::string out = temp_path("sigint.csv");
  const std::string args = k4Link + " --box 0:0.8:0.004,-0.4:0.4:0.004 --threads 2 --progress --out '" + out + "'";
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::dup2(fds[1], 2);
    ::close(fds[0]);
    ::close(fds[1]);
    ::execl("/bin/sh", "sh", "-c", ("exec '" + kExe + "' " + args + " >/dev/null").c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(fds[1]);
  std::string err;
  bool signalled = false;
  char buf[512];
  for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) > 0;) {
    err.append(buf, static_cast<std::size_t>(n));
    if (!signalled && err.find("points/s") != std::string::npos) {
      ASSERT_EQ(err.find("40401/40401"), std::string::npos) << "the map ended before its first progress line";
      ::kill(pid, SIGINT);
      signalled = true;
    }
  }
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(signalled) << err;
  ASSERT_TRUE(WIFEXITED(status)) << err;
  EXPECT_EQ(WEXITSTATUS(status), 130) << err;
  const std::size_t at = err.find("stopped after ");
  ASSERT_NE(at, std::string::npos) << err;
  const std::string k = std::to_string(std::stoul(err.substr(at + 14)));
  EXPECT_NE(err.find("stopped after " + k + " of 40401 points; " + out + " holds the first " + k), std::string::npos)
      << err;
  const std::string part = read_text(out);
  std::filesystem::remove(out);
  int code = 0;
  std::string err2;
  const std::string reference =
      stopped_run(k4Link + " --box 0:0.8:0.004,-0.4:0.4:0.004 --threads 1", k.c_str(), code, err2);
  EXPECT_EQ(code, 130) << err2;
  EXPECT_TRUE(part == reference) << "k = " << k;
}

// The CSV is streamed a chunk (4096 points) at a time, not held until the
// end: into a FIFO, the reader has the header and the first chunk's rows
// while the map still runs, which the test proves by then killing it
// (SIGKILL: no handler, no final write). The rows are those of a run
// stopped after the same 4096 points.
TEST(AnalyzeMap, RowsAreStreamedAsChunksFinish) {
  const std::string fifo = temp_path("rows.fifo");
  std::filesystem::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const int rd = ::open(fifo.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  ASSERT_GE(rd, 0);
  const std::string box = " --box 0:0.8:0.004,-0.4:0.4:0.004";  // 40401 points, 10 chunks
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", ("exec '" + kExe + "' " + k4Link + box + " --out '" + fifo + "' 2>/dev/null").c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  std::string got;
  char buf[65536];
  const auto lines = [&got] { return std::count(got.begin(), got.end(), '\n'); };
  while (lines() < 4097) {
    pollfd p{rd, POLLIN, 0};
    if (::poll(&p, 1, -1) < 0) continue;  // no clock: waits for the writer's bytes or its close
    const ssize_t n = ::read(rd, buf, sizeof buf);
    if (n == 0) break;  // the writer is gone
    if (n > 0) got.append(buf, static_cast<std::size_t>(n));
  }
  ::kill(pid, SIGKILL);
  ::close(rd);
  int status = 0;
  ::waitpid(pid, &status, 0);
  std::filesystem::remove(fifo);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL)
      << "the map ended before the reader had its first chunk (the rows were not streamed)";
  EXPECT_EQ(lines(), 4097);  // the header and the first chunk, nothing torn
  int code = 0;
  std::string err;
  const std::string reference = stopped_run(k4Link + box + " --threads 1", "4096", code, err);
  EXPECT_EQ(code, 130) << err;
  EXPECT_TRUE(got == reference);
}

// On a terminal (a pseudo-terminal from script(1), bsdutils) the progress
// line is drawn without asking, redrawn in place with a carriage return.
TEST(AnalyzeMap, ProgressLineOnATerminal) {
  if (std::system("command -v script >/dev/null 2>&1") != 0) GTEST_SKIP() << "script(1) not installed";
  const std::string out = temp_path("tty.csv");
  const std::string inner = "'" + kExe + "' " + k4Link + kBox99 + " --out '" + out + "'";
  std::string quoted;  // the command for script -c, inside double quotes
  for (char ch : inner) {
    if (ch == '"' || ch == '\\' || ch == '$' || ch == '`') quoted += '\\';
    quoted += ch;
  }
  FILE* pipe = ::popen(("script -qec \"" + quoted + "\" /dev/null </dev/null").c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string text;
  char buf[512];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) text.append(buf, n);
  const int status = ::pclose(pipe);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << text;
  EXPECT_NE(text.find("\rmap: 99/99 points (100.0 %), "), std::string::npos) << text;
  std::filesystem::remove(out);
}

}  // namespace
}  // namespace stiffrt::test_cli
