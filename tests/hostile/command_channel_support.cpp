#include "command_channel_support.hpp"

#include <sys/wait.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "stiffrt/firmware_rt/telemetry/lcm_datagram.hpp"

namespace stiffrt::hostile {

firmware_rt::UdpmAddress udpm(const std::string& url) {
  std::string why;
  const auto a = firmware_rt::parse_udpm_url(url, why);
  if (!a) throw std::runtime_error("test setup: " + why);
  return *a;
}

std::string command_channel_config(const std::string& path, const std::string& extra_lcm_lines) {
  std::ifstream in(STIFFRT_E2E_CONFIG);
  std::ostringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  const std::string relative = "../../../config/";
  for (std::size_t at = 0; (at = text.find(relative, at)) != std::string::npos;) {
    text.replace(at, relative.size(), std::string(STIFFRT_CONFIG_DIR) + "/");
  }
  const std::string lcm = "lcm:\n  allow_without_telemetry: true\n";
  const auto at = text.find(lcm);
  if (at == std::string::npos) throw std::runtime_error("test setup: no lcm section in " STIFFRT_E2E_CONFIG);
  text.replace(at, lcm.size(), "lcm:\n  command_channel_enabled: true\n  timing_period_ticks: 100\n" + extra_lcm_lines);
  std::ofstream(path) << text;
  return path;
}

TimingWatcher::TimingWatcher(const std::string& url, std::string channel)
    : socket_(udpm(url)), channel_(std::move(channel)) {}

namespace {

// Whether the child has exited, without reaping it (its exit code stays
// for wait_exit).
bool has_exited(pid_t pid) {
  siginfo_t info{};
  return waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 && info.si_pid == pid;
}

}  // namespace

bool TimingWatcher::wait_until(const std::function<bool(const stiffrt_lcm::timing_stats&)>& done, int max_messages,
                               stiffrt_lcm::timing_stats& last, pid_t runtime) {
  for (int seen = 0; seen < max_messages;) {
    firmware_rt::CommandDatagram d;
    if (!socket_.receive(1000, d)) {
      if (runtime > 0 && has_exited(runtime)) return false;
      ++seen;  // a quiet second counts as one message
      continue;
    }
    const auto parsed = firmware_rt::parse_lcm_datagram(d.bytes);
    if (parsed.verdict != firmware_rt::DatagramVerdict::kMessage || parsed.channel != channel_) continue;
    stiffrt_lcm::timing_stats m;
    if (m.decode(parsed.payload.data(), 0, static_cast<int>(parsed.payload.size())) < 0) continue;
    ++seen;
    last = m;
    if (done(m)) return true;
  }
  return false;
}

}  // namespace stiffrt::hostile
