// Who may command the robot, across a network (issue 21): two network
// namespaces joined by a veth pair stand for the robot PC and another host
// on the lab network (addresses 10.211.0.1 and .2, inside them only). The
// runtime runs in the robot's namespace on udpm with the command channel on;
// the test body runs in the other one and sends what an attacker or an
// operator would. Checked on the runtime's own timing_stats and summary:
//   - by default an unsigned command from the other host is refused (the
//     issue measured 5 of 5 accepted), one from the robot's own loopback is
//     accepted, a signed one is refused (no key configured);
//   - with the site's key file, a signed command is accepted, the same bytes
//     again (a replay) are refused, one signed with another secret (forged)
//     is refused, and unsigned ones from the network still are.
// Needs root (ip netns); skips otherwise.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <cstdlib>
#include <functional>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stiffrt_lcm/command.hpp>
#include <string>
#include <vector>

#include "command_channel_support.hpp"
#include "stiffrt/firmware_rt/telemetry/lcm_datagram.hpp"
#include "subprocess.hpp"

namespace stiffrt::hostile {
namespace {

// ttl=1: the robot's telemetry must reach the other host for the test to
// read its counters; the commands' fate does not depend on it.
const std::string kUrl = "udpm://239.255.76.67:7667?ttl=1";
constexpr const char* kRobotNetnsVariable = "STIFFRT_TWO_HOST_ROBOT_NETNS";

std::string self_executable() {
  return std::filesystem::read_symlink("/proc/self/exe").string();
}

int sh(const std::string& command) { return std::system((command + " > /dev/null 2>&1").c_str()); }

// The two namespaces for one test, removed (with their veth pair) at the end.
class TwoHosts {
 public:
  explicit TwoHosts(const std::string& tag)
      : robot_("stiffrt-robot-" + std::to_string(getpid()) + "-" + tag),
        lab_("stiffrt-lab-" + std::to_string(getpid()) + "-" + tag) {
    const std::string r = " -n " + robot_ + " ", l = " -n " + lab_ + " ";
    ok_ = sh("ip netns add " + robot_) == 0 && sh("ip netns add " + lab_) == 0 &&
          sh("ip link add vrobot netns " + robot_ + " type veth peer name vlab netns " + lab_) == 0 &&
          sh("ip" + r + "addr add 10.211.0.1/24 dev vrobot") == 0 && sh("ip" + r + "link set vrobot up") == 0 &&
          sh("ip" + r + "link set lo up") == 0 && sh("ip" + r + "route add 224.0.0.0/4 dev vrobot") == 0 &&
          sh("ip" + l + "addr add 10.211.0.2/24 dev vlab") == 0 && sh("ip" + l + "link set vlab up") == 0 &&
          sh("ip" + l + "link set lo up") == 0 && sh("ip" + l + "route add 224.0.0.0/4 dev vlab") == 0;
  }
  ~TwoHosts() {
    sh("ip netns del " + robot_);
    sh("ip netns del " + lab_);
  }
  bool ok() const { return ok_; }
  const std::string& robot() const { return robot_; }
  const std::string& lab() const { return lab_; }

 private:
  std::string robot_, lab_;
  bool ok_ = false;
};

// Runs the current test again inside the lab namespace. kInner: this is
// that run (the caller goes on with the body); kDone: the inner run has
// ended (its result is expected here); kSkip: no namespaces here (why).
enum class Where { kInner, kDone, kSkip };
Where run_in_lab_namespace(const std::string& tag, std::string& why) {
  if (std::getenv(kRobotNetnsVariable) != nullptr) return Where::kInner;
  if (geteuid() != 0 || sh("ip netns list") != 0) {
    why = "needs root and `ip netns` (iproute2) to make two network namespaces";
    return Where::kSkip;
  }
  TwoHosts hosts(tag);
  if (!hosts.ok()) {
    why = "cannot create two network namespaces joined by a veth pair here";
    return Where::kSkip;
  }
  setenv(kRobotNetnsVariable, hosts.robot().c_str(), 1);
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const auto inner = stiffrt::test::run({"/usr/sbin/ip", "netns", "exec", hosts.lab(), self_executable(),
                                         std::string("--gtest_filter=") + info->test_suite_name() + "." + info->name()},
                                        "two_hosts_" + tag);
  unsetenv(kRobotNetnsVariable);
  EXPECT_EQ(inner.exit_code, 0) << inner.out << inner.err;
  EXPECT_EQ(inner.out.find("[  SKIPPED ]"), std::string::npos) << inner.out;
  return Where::kDone;
}

#define STIFFRT_ON_THE_LAB_HOST(tag)                                 \
  {                                                                  \
    std::string skip_reason;                                         \
    const Where where = run_in_lab_namespace(tag, skip_reason);      \
    if (where == Where::kSkip) GTEST_SKIP() << skip_reason;          \
    if (where == Where::kDone) return;                               \
  }

std::string temp_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("stiffrt_two_hosts_" + std::to_string(getpid())) / name;
  std::filesystem::create_directories(dir);
  return dir.string();
}

std::string key_file(const std::string& path, const std::string& secret_hex) {
  std::ofstream(path) << "# test key\nlab-operator " << secret_hex << "\n";
  chmod(path.c_str(), 0600);
  return path;
}

std::int64_t realtime_ns() {
  timespec t{};
  clock_gettime(CLOCK_REALTIME, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1000000000 + t.tv_nsec;
}

// An unsigned set_stiffness datagram as any LCM publisher on the other host
// would send it (over the route, not loopback).
void send_unsigned_over_the_network(int seq) {
  stiffrt_lcm::command c;
  c.seq = seq;
  c.kind = stiffrt_lcm::command::KIND_SET_STIFFNESS;
  c.m = 2;
  c.stiffness = {{300, 0}, {0, 300}};
  c.direction = {0, 0};
  c.mode = 0;
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(c.getEncodedSize()));
  c.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  const auto datagram = firmware_rt::encode_lcm_small_message(static_cast<std::uint32_t>(seq), "STIFFRT_COMMAND", bytes);
  ASSERT_EQ(firmware_rt::send_to_group(udpm(kUrl), datagram, false), "");
}

// `stiffrt command` from this (the lab) namespace, or from the robot's.
void operator_tool(const std::vector<std::string>& extra, const std::string& tag, bool on_robot = false) {
  std::vector<std::string> argv = {STIFFRT_BIN, "command", "--lcm-url", kUrl, "--set-stiffness", "300,0,0,300"};
  if (on_robot) argv.insert(argv.begin(), {"/usr/sbin/ip", "netns", "exec", std::getenv(kRobotNetnsVariable)});
  argv.insert(argv.end(), extra.begin(), extra.end());
  const auto r = stiffrt::test::run(argv, tag);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
}

struct Counts {
  std::int64_t accepted = 0, refused = 0;
};

// Starts the runtime in the robot's namespace, lets send() act once its
// telemetry is seen here, waits until its timing_stats show `expected`, stops
// it with TERM and returns its summary.
nlohmann::json run_robot(const std::string& config, const std::string& dir, const Counts& expected,
                         const std::function<void()>& send) {
  TimingWatcher timing(kUrl, "STIFFRT_TIMING");
  const std::string summary = dir + "/summary.json";
  const auto runtime = stiffrt::test::spawn({"/usr/sbin/ip", "netns", "exec", std::getenv(kRobotNetnsVariable), STIFFRT_BIN,
                                             "--config", config, "--lcm-url", kUrl, "--summary-json", summary},
                                            "robot_" + std::filesystem::path(dir).filename().string());
  stiffrt_lcm::timing_stats last;
  const bool up = timing.wait_until([](const auto&) { return true; }, 120, last, runtime.pid);
  if (up) send();
  const bool counted = up && timing.wait_until(
                                 [&](const stiffrt_lcm::timing_stats& m) {
                                   return m.commands_accepted == expected.accepted && m.commands_refused == expected.refused;
                                 },
                                 300, last, runtime.pid);
  kill(runtime.pid, SIGTERM);
  const int exit_code = stiffrt::test::wait_exit(runtime);
  EXPECT_TRUE(up) << "no timing_stats from the robot's namespace\n" << stiffrt::test::read_file(runtime.err_path);
  EXPECT_TRUE(counted) << "last timing_stats: " << last.commands_accepted << " accepted, " << last.commands_refused
                       << " refused, " << last.commands_rejected << " rejected";
  EXPECT_EQ(exit_code, 0) << stiffrt::test::read_file(runtime.err_path);
  return nlohmann::json::parse(stiffrt::test::read_file(summary), nullptr, false);
}

TEST(RemoteCommands, ByDefaultOnlyThisHostMayCommandAndTheNetworkIsRefused) {
  STIFFRT_ON_THE_LAB_HOST("default");
  const std::string dir = temp_dir("default");
  const std::string config = command_channel_config(dir + "/runtime.yaml");
  const std::string lab_key = key_file(dir + "/lab.keys", std::string(64, 'a'));
  const auto summary = run_robot(config, dir, Counts{1, 6}, [&] {
    for (int i = 1; i <= 5; ++i) send_unsigned_over_the_network(i);   // the five datagrams
    operator_tool({"--key-file", lab_key}, "signed_without_site_key");  // signed, but the site has no key
    operator_tool({}, "local_unsigned", true);                          // on the robot, over loopback
  });
  ASSERT_TRUE(summary.is_object());
  EXPECT_EQ(summary["counters"]["commands_accepted"], 1);
  EXPECT_EQ(summary["counters"]["commands_refused"], 6);
  EXPECT_EQ(summary["counters"]["commands_rejected"], 0);
}

TEST(RemoteCommands, WithTheSiteKeyASignedCommandIsAcceptedOnceAndReplaysAndForgeriesAreRefused) {
  STIFFRT_ON_THE_LAB_HOST("keyed");
  const std::string dir = temp_dir("keyed");
  const std::string secret = "9f86d081884c7d659a2feaa0c55ad015a3bf4f1b2b0b822cd15d6c15b0f00a08";
  const std::string site_key = key_file(dir + "/site.keys", secret);
  const std::string forged_key = key_file(dir + "/forged.keys", std::string(64, 'b'));  // same id, other secret
  const std::string config = command_channel_config(dir + "/runtime.yaml", "  command_key_file: " + site_key + "\n");
  std::string counter;
  const auto summary = run_robot(config, dir, Counts{1, 3}, [&] {
    counter = std::to_string(realtime_ns());
    operator_tool({"--key-file", site_key, "--counter", counter}, "signed");
    operator_tool({"--key-file", site_key, "--counter", counter}, "replayed");  // the same bytes again
    operator_tool({"--key-file", forged_key}, "forged");
    send_unsigned_over_the_network(7);
  });
  ASSERT_TRUE(summary.is_object());
  EXPECT_EQ(summary["counters"]["commands_accepted"], 1);
  EXPECT_EQ(summary["counters"]["commands_refused"], 3);
}

}  // namespace
}  // namespace stiffrt::hostile
