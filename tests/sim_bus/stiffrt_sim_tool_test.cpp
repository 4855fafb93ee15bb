// The stiffrt-sim executable, run as a separate process: flag and config
// errors exit 2 with one line; on a UDP bus on 127.0.0.1 it answers a command
// frame; SIGTERM stops it with exit 0. Waits are bounded polls, not sleeps.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <netinet/in.h>
#include <arpa/inet.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "free_udp_port.hpp"
#include "stiffrt/drivers/protocols/mit/mit_protocol.hpp"
#include "stiffrt/drivers/buses/udp_bus.hpp"

namespace {

const std::string kTool = STIFFRT_SIM_TOOL;
const std::string kData = STIFFRT_SIM_TEST_DATA_DIR;

struct Spawned {
  pid_t pid = -1;
  std::string out_path, err_path;
};

Spawned spawn(const std::vector<std::string>& args, const std::string& tag) {
  Spawned s;
  // pid in the name: another suite running at once must not share the files
  s.out_path = ::testing::TempDir() + "stiffrt_sim_" + tag + "." + std::to_string(::getpid()) + ".out";
  s.err_path = ::testing::TempDir() + "stiffrt_sim_" + tag + "." + std::to_string(::getpid()) + ".err";
  s.pid = fork();
  if (s.pid == 0) {
    const int out = open(s.out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = open(s.err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(out, 1);
    dup2(err, 2);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(kTool.c_str()));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(kTool.c_str(), argv.data());
    _exit(127);
  }
  return s;
}

int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(StiffrtSimTool, BadFlagsAndConfigsExitTwoWithOneLine) {
  const std::string cfg = kData + "/planar2.yaml";
  const std::vector<std::vector<std::string>> cases = {
      {},
      {"--bogus"},
      {"--config"},
      {"--config", cfg},
      {"--bus", "udp://127.0.0.1:0?remote=127.0.0.1:9"},
      {"--config", cfg, "--bus", "udp://127.0.0.1:0?remote=127.0.0.1:9", "--seconds", "abc"},
      {"--config", cfg, "--bus", "udp://127.0.0.1:0?remote=127.0.0.1:9", "--rate-hz", "0"},
      {"--config", "/nonexistent.yaml", "--bus", "udp://127.0.0.1:0?remote=127.0.0.1:9"},
      {"--config", kData + "/bad_key.yaml", "--bus", "udp://127.0.0.1:0?remote=127.0.0.1:9"},
      {"--config", cfg, "--bus", "nonsense:x"},
      {"--config", cfg, "--bus", "udp://127.0.0.1:0?remote=127.0.0.1:9", "--bus", "udp://127.0.0.1:0?remote=127.0.0.1:9"},
  };
  int i = 0;
  for (const auto& args : cases) {
    const Spawned s = spawn(args, "bad" + std::to_string(i++));
    EXPECT_EQ(wait_exit(s.pid), 2) << "case " << i;
    const std::string err = slurp(s.err_path);
    EXPECT_EQ(err.rfind("stiffrt-sim: error: ", 0), 0u) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  }
}

TEST(StiffrtSimTool, AnswersACommandOnUdpAndStopsOnSigterm) {
  const std::uint16_t sim_port = stiffrt::test::free_udp_port();
  stiffrt::drivers::UdpBusOptions o;
  o.local_port = 0;
  o.remote_port = sim_port;
  stiffrt::drivers::UdpBus host(o);
  const std::string uri = "udp://127.0.0.1:" + std::to_string(sim_port) +
                          "?remote=127.0.0.1:" + std::to_string(host.local_port());
  const Spawned s = spawn({"--config", kData + "/planar2.yaml", "--bus", uri}, "udp");
  stiffrt::drivers::CanFrame enter, cmd;
  stiffrt::drivers::MitCodec::encode_special(1, stiffrt::drivers::MitSpecial::kEnterMotorMode, enter);
  stiffrt::drivers::MitCodec::encode_command({1, 0.0, 0.0, 0.0, 0.0, 0.5}, {}, cmd);
  bool answered = false;
  stiffrt::drivers::MitReply reply;
  // Up to 100 polls of 100 ms: resend until the simulator is up and answers.
  for (int attempt = 0; attempt < 100 && !answered; ++attempt) {
    host.send(attempt == 0 ? enter : cmd);
    pollfd p{host.native_handle(), POLLIN, 0};
    if (poll(&p, 1, 100) <= 0) continue;
    stiffrt::drivers::CanFrame got[16];
    const std::size_t n = host.receive(got);
    for (std::size_t k = 0; k < n; ++k) {
      if (stiffrt::drivers::MitCodec::decode_reply(got[k], {}, reply) == stiffrt::drivers::DecodeStatus::kOk &&
          reply.drive_id == 1) {
        answered = true;
      }
    }
  }
  kill(s.pid, SIGTERM);
  EXPECT_EQ(wait_exit(s.pid), 0) << slurp(s.err_path);
  ASSERT_TRUE(answered) << "no reply; stderr: " << slurp(s.err_path);
  EXPECT_NEAR(reply.position_rad, 0.2, 25.0 / 65535.0);  // initial_q[0] of planar2.yaml
  const std::string out = slurp(s.out_path);
  EXPECT_NE(out.find("stiffrt-sim: t="), std::string::npos) << out;
  EXPECT_NE(out.find("stopped after"), std::string::npos) << out;
}

}  // namespace
