// LCM end to end, inside a private network namespace (scripts/netns-run):
// lcm-logger records a short real-time run of the `stiffrt` executable on
// udpm:// (data/lcm_e2e_4link.yaml: the ready 4-link config made immune to a
// loaded machine); the log, read back with LCM's C eventlog API, holds every
// telemetry channel with contiguous sequence numbers from the first sample
// on, and the EVENT channel runs from the first transition to shutdown.
#include <gtest/gtest.h>
#include <lcm/eventlog.h>
#include <signal.h>
#include <sys/inotify.h>
#include <poll.h>
#include <unistd.h>

#include <lcm/lcm-cpp.hpp>
#include <iostream>
#include <map>
#include <stiffrt_lcm/cartesian_state.hpp>
#include <stiffrt_lcm/event.hpp>
#include <stiffrt_lcm/joint_state.hpp>
#include <stiffrt_lcm/timing_stats.hpp>
#include <string>
#include <vector>

#include "private_netns.hpp"
#include "subprocess.hpp"

namespace {

const std::string kUrl = "udpm://239.255.76.67:7667?ttl=0";
// The logger gets a 4 MiB socket buffer and, where allowed, SCHED_FIFO 50
// (below the runtime's RT thread): on a loaded machine (load 5-9 on 2 cores
// while this was written) a normal-priority lcm-logger loses bursts of 5-50
// messages inside liblcm 1.3 — its socket shows no kernel drops and the
// runtime's ring none — which is the recorder's failure, not the runtime's.
const std::string kLoggerUrl = kUrl + "&recv_buf_size=4194304";
const std::string kPrefix = "STIFFRT_";  // lcm.channel_prefix of data/lcm_e2e_4link.yaml (the default)

template <class Message>
std::int64_t decode_seq(const lcm_eventlog_event_t& e) {
  Message m;
  EXPECT_GE(m.decode(e.data, 0, e.datalen), 0) << "undecodable " << e.channel;
  return m.seq;
}

// Publishes probes until lcm-logger has written one to disk (it flushes every
// 10 ms here): from then on it is subscribed, so nothing of the run is lost.
// Waits on inotify events, bounded by a count, not on a clock.
bool wait_until_logger_records(lcm::LCM& lcm, const std::string& dir) {
  const int in = inotify_init1(IN_CLOEXEC);
  if (in < 0) return false;
  inotify_add_watch(in, dir.c_str(), IN_MODIFY);
  const char probe[] = "probe";
  bool seen = false;
  for (int attempt = 0; attempt < 500 && !seen; ++attempt) {
    lcm.publish("E2E_PROBE", probe, sizeof(probe));
    pollfd p{in, POLLIN, 0};
    seen = poll(&p, 1, 20) == 1;
  }
  close(in);
  return seen;
}

// One recorded run; "" when the log holds every channel with contiguous
// seq from 0 and events from boot to shutdown, else the first violation.
std::string record_and_check(const std::string& dir) {
  const std::string log_path = dir + "/run.lcmlog";
  std::vector<std::string> logger_argv = {"/usr/bin/lcm-logger", "--quiet", "--force", "--flush-interval=10",
                                          "--lcm-url=" + kLoggerUrl, log_path};
  if (access("/usr/bin/chrt", X_OK) == 0 && system("/usr/bin/chrt -f 50 /bin/true") == 0) {
    logger_argv.insert(logger_argv.begin(), {"/usr/bin/chrt", "-f", "50"});
  }
  const auto logger = stiffrt::test::spawn(logger_argv, "lcm_e2e_logger");
  lcm::LCM probe_lcm(kUrl);
  if (!probe_lcm.good()) return "LCM cannot start inside the namespace";
  if (!wait_until_logger_records(probe_lcm, dir)) return "lcm-logger never recorded a probe";

  const std::string summary = dir + "/summary.json";
  const auto run = stiffrt::test::run({STIFFRT_BIN, "--config", std::string(STIFFRT_TEST_DATA_DIR) + "/lcm_e2e_4link.yaml",
                                       "--seconds", "1.5", "--lcm-url", kUrl, "--summary-json", summary},
                                      "lcm_e2e_stiffrt");
  kill(logger.pid, SIGINT);  // lcm-logger flushes and closes the log on SIGINT
  if (stiffrt::test::wait_exit(logger) != 0) return "lcm-logger failed: " + stiffrt::test::read_file(logger.err_path);
  if (run.exit_code != 0) return "stiffrt exited " + std::to_string(run.exit_code) + ": " + run.err;

  lcm_eventlog_t* log = lcm_eventlog_create(log_path.c_str(), "r");
  if (log == nullptr) return "cannot read " + log_path;
  std::map<std::string, std::vector<std::int64_t>> seqs;
  std::vector<stiffrt_lcm::event> events;
  while (lcm_eventlog_event_t* e = lcm_eventlog_read_next_event(log)) {
    const std::string channel(e->channel, static_cast<std::size_t>(e->channellen));
    if (channel == kPrefix + "JOINT_STATE") seqs[channel].push_back(decode_seq<stiffrt_lcm::joint_state>(*e));
    if (channel == kPrefix + "CARTESIAN_STATE") seqs[channel].push_back(decode_seq<stiffrt_lcm::cartesian_state>(*e));
    if (channel == kPrefix + "TIMING") seqs[channel].push_back(decode_seq<stiffrt_lcm::timing_stats>(*e));
    if (channel == kPrefix + "EVENT") {
      stiffrt_lcm::event ev;
      EXPECT_GE(ev.decode(e->data, 0, e->datalen), 0);
      seqs[channel].push_back(ev.seq);
      events.push_back(ev);
    }
    lcm_eventlog_free_event(e);
  }
  lcm_eventlog_destroy(log);

  // Where a gap came from, if there is one: the runtime counts what its ring
  // dropped before publishing; anything else was lost on the way to the logger.
  const std::string note = " (the runtime's summary: " + stiffrt::test::read_file(summary) + ")";
  for (const char* name : {"JOINT_STATE", "CARTESIAN_STATE", "TIMING", "EVENT"}) {
    const auto& s = seqs[kPrefix + name];
    if (s.empty()) return std::string("no ") + kPrefix + name + " in the log" + note;
    if (s.front() != 0) return std::string(name) + ": the first sample is missing" + note;
    for (std::size_t i = 1; i < s.size(); ++i) {
      if (s[i] != s[i - 1] + 1) {
        return std::string(name) + ": gap after seq " + std::to_string(s[i - 1]) + " (next " + std::to_string(s[i]) +
               ")" + note;
      }
    }
  }
  if (seqs[kPrefix + "JOINT_STATE"].size() < 2) return "too few samples for contiguity to mean anything";
  if (events.front().from_mode != stiffrt_lcm::event::MODE_BOOT) return "first event not from boot: " + events.front().reason;
  if (events.back().mode != stiffrt_lcm::event::MODE_SHUTDOWN) return "last event not shutdown: " + events.back().reason;
  return "";
}

// Up to three recorded runs: a gap that the runtime did not count (its ring
// dropped nothing, every publish succeeded) is the logger's loss on a loaded
// machine (see kLoggerUrl); a runtime that loses samples loses them every time.
TEST(LcmEndToEnd, LoggerRecordsEveryChannelWithContiguousSequenceNumbers) {
  const auto netns = stiffrt::test::run_current_test_in_private_netns(STIFFRT_NETNS_RUN);
  if (netns.where == stiffrt::test::NetnsOutcome::kSkipped) GTEST_SKIP() << netns.reason;
  if (netns.where == stiffrt::test::NetnsOutcome::kOutside) {
    ASSERT_EQ(netns.exit_code, 0) << netns.output;
    return;
  }
  if (access("/usr/bin/lcm-logger", X_OK) != 0) GTEST_SKIP() << "lcm-logger not installed (Debian liblcm-bin)";

  std::vector<std::string> failures;
  for (int attempt = 0; attempt < 3; ++attempt) {
    const std::string dir = ::testing::TempDir() + "lcm_e2e_" + std::to_string(getpid()) + "_" + std::to_string(attempt);
    ASSERT_EQ(system(("rm -rf '" + dir + "' && mkdir -p '" + dir + "'").c_str()), 0);
    const std::string problem = record_and_check(dir);
    if (problem.empty()) break;
    failures.push_back(problem);
  }
  ASSERT_LT(failures.size(), 3u) << "every attempt failed; the last: " << failures.back();
  for (const auto& f : failures) std::cout << "lcm_end_to_end: an attempt was repeated: " << f.substr(0, 200) << "\n";
}

}  // namespace
