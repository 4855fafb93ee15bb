#pragma once
// For the command-channel cases of the hostile table: a runtime config with
// the command channel on, and a watcher that reads the runtime's own
// timing_stats off the LCM group (with the receiver's socket, never liblcm)
// until its command counters say what the test waits for.
#include <sys/types.h>

#include <functional>
#include <stiffrt_lcm/timing_stats.hpp>
#include <string>

#include "stiffrt/firmware_rt/telemetry/command_socket.hpp"

namespace stiffrt::hostile {

inline const std::string kGroupUrl = "udpm://239.255.76.67:7667?ttl=0";

// The LCM end-to-end 4-link config (activation at 0.1 s, missed deadlines
// never fault: these cases are about commands, not timing) with
// `extra_lcm_lines` (two-space indented YAML) added to its lcm section, the
// command channel on and timing_stats 10 times a second. Written to path.
std::string command_channel_config(const std::string& path, const std::string& extra_lcm_lines = "");

class TimingWatcher {
 public:
  TimingWatcher(const std::string& url, std::string channel);
  // Reads timing_stats until done(last) holds or max_messages arrived (a
  // count, never a time: at 10 per second 600 is a minute on a slow
  // machine). The last one seen is in `last`.
  // With a runtime pid, a quiet second after it ended stops the wait.
  bool wait_until(const std::function<bool(const stiffrt_lcm::timing_stats&)>& done, int max_messages,
                  stiffrt_lcm::timing_stats& last, pid_t runtime = -1);

 private:
  firmware_rt::CommandSocket socket_;
  std::string channel_;
};

firmware_rt::UdpmAddress udpm(const std::string& url);

}  // namespace stiffrt::hostile
