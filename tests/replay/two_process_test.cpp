// stiffrt-sim and stiffrt as two processes on the UDP bus (cannelloni) over
// 127.0.0.1, in real time (config/two_process_4link.yaml with free ports):
//  1. both run until the loop has been active for a while, SIGTERM stops
//     them (exit 0); the summary and the recorded log show that the loop ran,
//     nothing faulted, the stiffness held (the tool gave way to the
//     environment's spring as springs in series do), and every command
//     obeyed the safety properties;
//  2. the simulator is killed mid-run: the loop faults within
//     stale_after_ticks + safety.stale_feedback_ticks of the last feedback — counted in ticks
//     from the recorded log and the summary, not in wall time — and its
//     commands after that are the bounded fault torque.
// With STIFFRT_TWO_PROCESS_BUSES=socketcan (the kernel test guest,
// tests/kernel) the same two runs go over vcan0/vcan1 with
// config/two_process_vcan.yaml at its own rate and stiffness; every bound
// below is in that config's ticks and springs.
// Waiting is reading the loop's status lines from a pipe with a bounded
// poll, never a sleep; no wall-clock duration is asserted.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "free_udp_port.hpp"
#include "stiffrt/core/model/kinematics.hpp"
#include "stiffrt/core/model/model_loader.hpp"
#include "stiffrt/core/model/workspace.hpp"
#include "stiffrt/drivers/logs/candump_log.hpp"
#include "stiffrt/drivers/joint_map/joint_bus_map.hpp"
#include "stiffrt/replay/replay.hpp"
#include "stiffrt/replay/replay_check.hpp"
#include "stiffrt/replay/replay_log.hpp"
#include "stiffrt/firmware_rt/tick/runtime.hpp"
#include "stiffrt/firmware_rt/configuration/runtime_config.hpp"

using namespace stiffrt;
namespace fs = std::filesystem;

namespace {

const std::string kConfigDir = STIFFRT_CONFIG_DIR;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void replace_all(std::string& s, const std::string& from, const std::string& to) {
  for (std::size_t pos = 0; (pos = s.find(from, pos)) != std::string::npos; pos += to.size()) s.replace(pos, from.size(), to);
}

struct Process {
  pid_t pid = -1;
  int out_fd = -1;     // the child's stdout (pipe) when piped
  fs::path err_path;
};

Process spawn(const std::string& tool, const std::vector<std::string>& args, const fs::path& err_path, bool pipe_out,
              const fs::path& out_path) {
  Process p;
  p.err_path = err_path;
  int fds[2] = {-1, -1};
  if (pipe_out && pipe(fds) != 0) return p;
  p.pid = fork();
  if (p.pid == 0) {
    const int err = open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(err, 2);
    if (pipe_out) {
      dup2(fds[1], 1);
      close(fds[0]);
    } else {
      const int out = open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(out, 1);
    }
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(tool.c_str()));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(tool.c_str(), argv.data());
    _exit(127);
  }
  if (pipe_out) {
    close(fds[1]);
    p.out_fd = fds[0];
  }
  return p;
}

int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// Reads the loop's status lines ("t=   2.50s active   rate ...") until
// `until(t_s, mode)` holds; false at end of output or after 60 s without it.
template <class Until>
bool read_status_until(int fd, std::string& transcript, Until until) {
  static const std::regex kStatus(R"(t=\s*([0-9.]+)s\s+(\w+))");
  std::string pending;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < give_up) {
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, 1000) <= 0) continue;
    char buf[4096];
    const ssize_t n = read(fd, buf, sizeof buf);
    if (n <= 0) return false;
    pending.append(buf, static_cast<std::size_t>(n));
    transcript.append(buf, static_cast<std::size_t>(n));
    for (std::size_t nl; (nl = pending.find('\n')) != std::string::npos; pending.erase(0, nl + 1)) {
      std::smatch m;
      const std::string line = pending.substr(0, nl);
      if (std::regex_search(line, m, kStatus) && until(std::stod(m[1]), m[2].str())) return true;
    }
  }
  return false;
}

void drain(int fd, std::string& transcript) {
  char buf[4096];
  for (ssize_t n; (n = read(fd, buf, sizeof buf)) > 0;) transcript.append(buf, static_cast<std::size_t>(n));
  close(fd);
}

// One two-process setup in a scratch directory, on free ports.
class TwoProcessTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("stiffrt_two_process_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const char* buses = std::getenv("STIFFRT_TWO_PROCESS_BUSES");
    socketcan_ = buses != nullptr && std::string(buses) == "socketcan";
    std::string map;
    std::string rt;
    if (socketcan_) {
      map = slurp(kConfigDir + "/sim/paper_4link_vcan_joints.yaml");
      rt = slurp(kConfigDir + "/two_process_vcan.yaml");
      replace_all(rt, "joint_bus_map: sim/paper_4link_vcan_joints.yaml", "joint_bus_map: " + (dir_ / "joints.yaml").string());
      replace_all(rt, "stale_feedback_ticks: 10 ", "stale_feedback_ticks: 50 ");
      rate_hz_ = 100.0;
      kc_N_per_m_ = 200.0;
    } else {
      // Mirror the joint map's UDP ports onto free ones (runtime side p+1, simulator side p).
      map = slurp(kConfigDir + "/sim/paper_4link_joints.yaml");
      for (const int port : {21000, 21001, 21002, 21003}) {
        const std::uint16_t fresh = test::free_udp_port();
        replace_all(map, "127.0.0.1:" + std::to_string(port), "127.0.0.1:" + std::to_string(fresh));
        ports_.push_back(fresh);
      }
      rt = slurp(kConfigDir + "/two_process_4link.yaml");
      replace_all(rt, "joint_bus_map: sim/paper_4link_joints.yaml", "joint_bus_map: " + (dir_ / "joints.yaml").string());
    }
    std::ofstream(dir_ / "joints.yaml") << map;
    replace_all(rt, "model: robots/", "model: " + kConfigDir + "/robots/");
    rt += "\nlcm: {url: \"memq://\", allow_without_telemetry: true}\n";
    replace_all(rt, "lcm:\n  allow_without_telemetry: true\n", "");
    // Neither process is real-time on a shared test machine: the simulator
    // can stall for 100 ms and more while other builds run. A 500-tick budget rides that out; the kill
    // test checks the fault against whatever budget is configured.
    replace_all(rt, "stale_feedback_ticks: 5 ", "stale_feedback_ticks: 500 ");
    replace_all(rt, "missed_deadline_burst: 50 ", "missed_deadline_burst: 1000 ");
    std::ofstream(dir_ / "runtime.yaml") << rt;
    std::string sim = slurp(kConfigDir + (socketcan_ ? "/sim/paper_4link_vcan.yaml" : "/sim/paper_4link.yaml"));
    replace_all(sim, "model: ../robots/", "model: " + kConfigDir + "/robots/");
    replace_all(sim, socketcan_ ? "joint_map: paper_4link_vcan_joints.yaml" : "joint_map: paper_4link_joints.yaml",
                "joint_map: " + (dir_ / "joints.yaml").string());
    // The push of config/demo_4link_sim.yaml (2 cm at 1 cm/s): within what the arm holds without saturating.
    replace_all(sim, "amplitude: 0.05 ", "amplitude: 0.02 ");
    replace_all(sim, "rate: 0.025 ", "rate: 0.01 ");
    std::ofstream(dir_ / "sim.yaml") << sim;
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }

  Process start_sim() {
    // The simulator's side of bus b is ports_[2b], the loop's ports_[2b+1].
    std::vector<std::string> args = {"--config", (dir_ / "sim.yaml").string(), "--seconds", "120"};
    for (std::size_t b = 0; b < 2; ++b) {
      args.push_back("--bus");
      args.push_back(socketcan_ ? "socketcan:vcan" + std::to_string(b)
                                : "udp://127.0.0.1:" + std::to_string(ports_[2 * b]) + "?remote=127.0.0.1:" +
                                      std::to_string(ports_[2 * b + 1]));
    }
    return spawn(STIFFRT_SIM_TOOL, args, dir_ / "sim.err", false, dir_ / "sim.out");
  }
  Process start_runtime() {
    return spawn(STIFFRT_TOOL,
                 {"--config", (dir_ / "runtime.yaml").string(), "--seconds", "120", "--summary-json",
                  (dir_ / "summary.json").string(), "--record-can", (dir_ / "run.candump").string()},
                 dir_ / "runtime.err", true, {});
  }
  nlohmann::json summary() const { return nlohmann::json::parse(slurp(dir_ / "summary.json")); }

  // The recorded session cut into ticks with the loop's joint map.
  struct Session {
    firmware_rt::RuntimeConfig config;
    std::optional<drivers::JointBusMap> map;
    firmware_rt::TickedLog log;
  };
  Session session() const {
    Session s;
    s.config = firmware_rt::load_runtime_config((dir_ / "runtime.yaml").string());
    s.map.emplace(firmware_rt::load_joint_map_config(s.config));
    const auto records = drivers::read_candump_file((dir_ / "run.candump").string());
    s.log = firmware_rt::split_into_ticks(records, *s.map, s.config.loop.period_ns(), "run.candump");
    return s;
  }
  std::vector<double> torque_limits() const { return {5.0, 4.0, 3.0, 2.0}; }  // config/robots/paper_4link.yaml

  fs::path dir_;
  std::vector<std::uint16_t> ports_;
  bool socketcan_ = false;       // over vcan0/vcan1 instead of UDP
  double rate_hz_ = 1000.0;      // loop.rate_hz of the config in use
  double kc_N_per_m_ = 1000.0;   // its controller.stiffness along y
};

}  // namespace

TEST_F(TwoProcessTest, RunOverUdpHoldsStiffnessWithoutFault) {
  const Process sim = start_sim();
  const Process rt = start_runtime();
  std::string transcript;
  // Run until 2.5 s of loop time, active (or give up at a fault): the push
  // (from 1 s of simulator time, which started first) has moved the spring
  // anchor by at least 1.5 cm of its 2.
  std::string last_mode;
  read_status_until(rt.out_fd, transcript, [&](double t, const std::string& mode) {
    last_mode = mode;
    return (mode == "active" && t >= 2.5) || mode == "fault";
  });
  const bool reached = last_mode == "active";
  kill(rt.pid, SIGTERM);
  drain(rt.out_fd, transcript);
  const int rt_exit = wait_exit(rt.pid);
  kill(sim.pid, SIGTERM);
  const int sim_exit = wait_exit(sim.pid);
  ASSERT_TRUE(reached) << transcript << slurp(dir_ / "runtime.err");
  EXPECT_EQ(rt_exit, 0) << slurp(dir_ / "runtime.err");
  EXPECT_EQ(sim_exit, 0) << slurp(dir_ / "sim.err");

  const auto s = summary();
  EXPECT_TRUE(s["faults"].empty()) << s.dump(2);
  EXPECT_GE(s["ticks"].get<double>(), 2.5 * rate_hz_);
  EXPECT_GE(s["active_ticks"].get<double>(), 1.5 * rate_hz_);
  // Springs in series, at the end of the run (before the stop ramp): the
  // environment (k_env = 2000 N/m) pulls its anchor along +y, the controller
  // holds Kc = 1000 N/m about x0 (the tool at activation), so the tool has
  // given way by e_y = a · k_env / (k_env + Kc) = 2/3 a, with the anchor's
  // travel a between 0.01·(2.5 − 1) = 1.5 cm (simulator time ≥ loop time) and
  // its 2 cm cap; and not at all along x. Positions from core's kinematics.
  const core::RobotModel model = core::load_robot_model(kConfigDir + "/robots/paper_4link.yaml");
  core::Workspace ws(model);
  const auto tool_at = [&](const nlohmann::json& q_json) {
    core::JointVector q(model.dof());
    for (int i = 0; i < model.dof(); ++i) q[i] = q_json.at(static_cast<std::size_t>(i)).get<double>();
    core::forward_kinematics(model, q, ws);
    return Eigen::Vector3d(ws.X_W_tool.translation());
  };
  const Eigen::Vector3d e = tool_at(s["q_final_rad"]) - tool_at(s["q_initial_rad"]);
  const double give = 2000.0 / (2000.0 + kc_N_per_m_);  // k_env / (k_env + Kc)
  EXPECT_GE(e.y(), 0.9 * give * 0.015) << s.dump(2);
  EXPECT_LE(e.y(), 1.1 * give * 0.02) << s.dump(2);
  EXPECT_LE(std::abs(e.x()), 0.1 * give * 0.02) << s.dump(2);

  const Session ses = session();
  EXPECT_GE(static_cast<double>(ses.log.ticks.size()), 2.5 * rate_hz_);
  const auto feedback = firmware_rt::feedback_per_tick(ses.log, *ses.map);
  const auto lim = firmware_rt::safety_limits_of(ses.config, ses.map->config(), torque_limits());
  const auto safety = firmware_rt::check_safety(firmware_rt::recorded_host_frames(ses.log), feedback, *ses.map, lim);
  EXPECT_TRUE(safety.violations.empty()) << safety.violations.front().what;
  for (const auto& g : safety.gaps) EXPECT_FALSE(g.needs_reaction) << "joint " << g.joint + 1 << " tick " << g.first_tick;
}

TEST_F(TwoProcessTest, KilledSimulatorFaultsTheLoopWithinTheStaleTicks) {
  const Process sim = start_sim();
  const Process rt = start_runtime();
  std::string transcript;
  std::string last_mode;
  read_status_until(rt.out_fd, transcript, [&](double t, const std::string& mode) {
    last_mode = mode;
    return (mode == "active" && t >= 1.0) || mode == "fault";
  });
  const bool active = last_mode == "active";
  kill(sim.pid, SIGKILL);
  const int sim_exit = wait_exit(sim.pid);
  const bool faulted = active && read_status_until(rt.out_fd, transcript, [](double, const std::string& mode) {
    return mode == "fault";
  });
  kill(rt.pid, SIGTERM);
  drain(rt.out_fd, transcript);
  const int rt_exit = wait_exit(rt.pid);
  ASSERT_TRUE(active) << transcript << slurp(dir_ / "runtime.err");
  EXPECT_EQ(sim_exit, 128 + SIGKILL);
  EXPECT_TRUE(faulted) << transcript;
  EXPECT_EQ(rt_exit, 0) << slurp(dir_ / "runtime.err");

  const auto s = summary();
  ASSERT_FALSE(s["faults"].empty()) << s.dump(2);
  const auto fault_tick = s["faults"][0]["tick"].get<std::int64_t>();
  const std::string reason = s["faults"][0]["reason"];
  EXPECT_NE(reason.find("stale"), std::string::npos) << reason;

  const Session ses = session();
  // The last tick any joint's feedback reached the loop, from the recorded log.
  const auto feedback = firmware_rt::feedback_per_tick(ses.log, *ses.map);
  std::int64_t last_feedback = -1;
  for (std::size_t k = 0; k < feedback.size(); ++k) {
    for (bool b : feedback[k]) {
      if (b) last_feedback = static_cast<std::int64_t>(k);
    }
  }
  // The simulator was killed after the loop reported 1 s active: the last
  // feedback came at least 1 s (less tick 0's period) after the first
  // command. In time, not in ticks: the replay's ticks are the iterations
  // the loop ran, fewer than the periods when it missed deadlines (the
  // emulated guest does), and the fault tick below counts iterations too.
  ASSERT_GE(last_feedback, 0);
  EXPECT_GE(static_cast<double>(ses.log.ticks[static_cast<std::size_t>(last_feedback)].start_ns - ses.log.t0_ns) * 1e-9,
            1.0 - 2.0 / rate_hz_);
  // Feedback stays fresh for the map's stale_after_ticks, then the watchdog
  // allows safety.stale_feedback_ticks more: the configured budget.
  const int stale = static_cast<int>(ses.map->config().stale_after_ticks) + ses.config.safety.stale_feedback_ticks;
  EXPECT_GT(fault_tick, last_feedback);
  EXPECT_LE(fault_tick, last_feedback + stale + 1) << "last feedback at tick " << last_feedback;
  // After it, the commands are the bounded fault torque (and never grow).
  const auto lim = firmware_rt::safety_limits_of(ses.config, ses.map->config(), torque_limits());
  const auto safety = firmware_rt::check_safety(firmware_rt::recorded_host_frames(ses.log), feedback, *ses.map, lim);
  // From the fault tick on, every torque command is within the damping-only
  // bound (safety.fault_torque_fraction of each joint's limit, one code step).
  std::size_t fault_commands = 0;
  for (std::size_t k = static_cast<std::size_t>(fault_tick); k < ses.log.ticks.size(); ++k) {
    for (const auto& f : ses.log.ticks[k].from_host) {
      const auto v = firmware_rt::describe_host_frame(f, *ses.map);
      if (!v.joint || !v.torque_Nm) continue;
      ++fault_commands;
      EXPECT_LE(std::abs(*v.torque_Nm), lim.fault_torque_fraction * lim.torque_limit_Nm[*v.joint] + v.torque_resolution_Nm)
          << "tick " << k << " joint " << *v.joint + 1;
    }
  }
  EXPECT_GT(fault_commands, 0u);
  EXPECT_TRUE(safety.violations.empty()) << safety.violations.front().what;
}
