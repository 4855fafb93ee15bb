// stiffrt-sim: the simulated robot as its own process, in real time on a UDP
// (cannelloni) or SocketCAN bus.
//   stiffrt-sim --config FILE --bus URI [--bus URI2 ...] [--seconds S] [--rate-hz R]
// One --bus per bus of the joint map, in its order. Absolute deadlines on
// CLOCK_MONOTONIC; a status line about twice a second. Every signal that
// would end the process (SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGUSR1...: the
// runtime's policy, common/signal_policy.hpp) stops it cleanly at the next
// tick (exit 0, naming the signal); SIGPIPE is ignored. Bad flags or config:
// one line on stderr, exit 2.
#include <signal.h>
#include <time.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "stiffrt/common/signal_policy.hpp"
#include "stiffrt/drivers/buses/bus_uri.hpp"
#include "stiffrt/common/strict_number.hpp"
#include "stiffrt/sim_bus/sim_config.hpp"
#include "stiffrt/sim_bus/simulator.hpp"

namespace {

constexpr const char* kUsage =
    "usage: stiffrt-sim --config FILE --bus URI [--bus URI ...] [--seconds S] [--rate-hz R]";
// --help: the usage, every option and the exit codes (as stiffrt-sim(1) says them).
constexpr const char* kHelp =
    "A simulated robot arm that answers on CAN buses like real drives.\n"
    "  --config FILE   simulator config (YAML; paths relative to the file)\n"
    "  --bus URI       one per bus of the joint map, in its order:\n"
    "                  udp://LOCAL?remote=PEER (cannelloni over UDP) or socketcan:IFNAME\n"
    "  --seconds S     stop after S seconds (default: until SIGINT or SIGTERM)\n"
    "  --rate-hz R     tick rate (default: the config's rate_hz)\n"
    "  --help, -h      this text\n"
    "exit codes: 0 stopped normally, 2 bad flag, config or bus\n";

int bad(const std::string& what) {
  std::fprintf(stderr, "stiffrt-sim: error: %s (%s)\n", what.c_str(), kUsage);
  return 2;
}

bool parse_double(const std::string& s, double& out) {
  const std::optional<double> v = stiffrt::common::parse_decimal(s);  // the shared strict flag number
  if (v) out = *v;
  return v.has_value();
}

std::int64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

void sleep_until(std::int64_t t_ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t_ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(t_ns % 1'000'000'000);
  // The stop signals are blocked (taken between ticks); resume after any other.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

void print_status(const stiffrt::sim_bus::Simulator& sim, std::uint64_t missed) {
  const auto& t = sim.truth();
  const auto& c = sim.counters();
  std::string q;
  char buf[32];
  for (Eigen::Index i = 0; i < t.q.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%s%.3f", i ? " " : "", t.q[i]);
    q += buf;
  }
  std::size_t motor_mode = 0;
  for (std::size_t j = 0; j < sim.joint_count(); ++j) motor_mode += sim.drive(j).motor_mode() ? 1 : 0;
  std::printf("stiffrt-sim: t=%.2f s tick=%llu q=[%s] |f_ext|=%.2f N enabled=%zu/%zu rx=%llu tx=%llu "
              "dropped=%llu late=%llu corrupt=%llu missed_deadlines=%llu\n",
              t.time_s, static_cast<unsigned long long>(t.tick), q.c_str(), t.f_ext_W.norm(), motor_mode,
              sim.joint_count(), static_cast<unsigned long long>(c.frames_in),
              static_cast<unsigned long long>(c.frames_out),
              static_cast<unsigned long long>(c.dropped_in + c.dropped_out),
              static_cast<unsigned long long>(c.late), static_cast<unsigned long long>(c.corrupted),
              static_cast<unsigned long long>(missed));
  std::fflush(stdout);
}

// The command line, checked.
struct SimArgs {
  std::string config_path;
  std::vector<std::string> bus_uris;
  double seconds = 0.0;  // 0: until a signal
  double rate_hz = 0.0;  // 0: the config's
};

// nullopt to go on, or the exit code (--help printed, or a bad flag reported).
std::optional<int> parse_args(int argc, char** argv, SimArgs& args) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&](std::string& out) {
      if (i + 1 >= argc) return false;
      out = argv[++i];
      return true;
    };
    std::string v;
    if (a == "--help" || a == "-h") {
      std::printf("%s\n%s", kUsage, kHelp);
      return 0;
    } else if (a == "--config") {
      if (!value(args.config_path)) return bad("--config needs a FILE");
    } else if (a == "--bus") {
      if (!value(v)) return bad("--bus needs a URI");
      args.bus_uris.push_back(v);
    } else if (a == "--seconds") {
      if (!value(v) || !parse_double(v, args.seconds) || args.seconds <= 0.0) {
        return bad("--seconds: value '" + v + "': expected a number of seconds > 0");
      }
    } else if (a == "--rate-hz") {
      if (!value(v) || !parse_double(v, args.rate_hz) || args.rate_hz < 1.0 || args.rate_hz > 100000.0) {
        return bad("--rate-hz: value '" + v + "': expected a rate in [1, 100000] Hz");
      }
    } else {
      return bad("unknown argument '" + a + "'");
    }
  }
  if (args.config_path.empty()) return bad("missing --config FILE");
  if (args.bus_uris.empty()) return bad("missing --bus URI");
  return std::nullopt;
}

// The simulator of the config on its opened buses (one --bus per bus of the
// joint map, in its order). nullopt when it runs, or the exit code.
std::optional<int> start_simulator(const SimArgs& args, std::unique_ptr<stiffrt::sim_bus::Simulator>& sim,
                                   std::vector<std::unique_ptr<stiffrt::drivers::CanBus>>& buses) {
  try {
    stiffrt::sim_bus::SimConfig config = stiffrt::sim_bus::load_sim_config(args.config_path);
    if (args.rate_hz > 0.0) config.rate_hz = args.rate_hz;
    sim = stiffrt::sim_bus::make_simulator(config);
    if (args.bus_uris.size() != sim->joint_map().buses.size()) {
      return bad("--bus given " + std::to_string(args.bus_uris.size()) + " time(s): expected " +
                 std::to_string(sim->joint_map().buses.size()) + " (one per bus of " + sim->joint_map().source + ")");
    }
    std::vector<stiffrt::drivers::CanBus*> raw;
    for (std::size_t b = 0; b < args.bus_uris.size(); ++b) {
      buses.push_back(stiffrt::drivers::open_bus(args.bus_uris[b]));
      buses.back()->set_bus_index(static_cast<std::uint8_t>(b));
      raw.push_back(buses.back().get());
    }
    sim->attach(raw);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stiffrt-sim: error: %s\n", e.what());
    return 2;
  }
  return std::nullopt;
}

// Ticks on absolute deadlines until --seconds or a stop signal, a status
// line about twice a second.
void run_ticks(stiffrt::sim_bus::Simulator& sim, const SimArgs& args) {
  // Blocked and taken with sigtimedwait between ticks, never by a handler: a
  // handler on SEGV or BUS would return into the fault. The kernel still
  // delivers a fault of this process itself whatever the mask.
  const sigset_t stop_signals = stiffrt::common::stop_signals();
  sigprocmask(SIG_BLOCK, &stop_signals, nullptr);
  stiffrt::common::ignore_daemon_signals();
  const auto stop_asked = [&stop_signals] {
    const timespec now{0, 0};
    siginfo_t info;
    if (sigtimedwait(&stop_signals, &info, &now) <= 0) return false;
    std::fprintf(stderr, "stiffrt-sim: %s: stopping\n", stiffrt::common::signal_name(info.si_signo).c_str());
    return true;
  };

  const auto period_ns = static_cast<std::int64_t>(std::llround(1e9 * sim.period_s()));
  const auto status_every = static_cast<std::uint64_t>(std::max<std::int64_t>(1, 500'000'000 / period_ns));
  const std::uint64_t max_ticks =
      args.seconds > 0.0 ? static_cast<std::uint64_t>(std::llround(args.seconds / sim.period_s())) : 0;
  std::printf("stiffrt-sim: %s, %zu joint(s), %.0f Hz, %d substeps, seed %llu, bus %s\n",
              sim.plant().model().name.c_str(), sim.joint_count(), 1.0 / sim.period_s(), sim.config().substeps,
              static_cast<unsigned long long>(sim.config().seed), args.bus_uris[0].c_str());
  std::fflush(stdout);
  std::uint64_t missed = 0;
  std::int64_t deadline = now_ns();
  while (max_ticks == 0 || sim.tick() < max_ticks) {
    deadline += period_ns;
    sleep_until(deadline);
    if (stop_asked()) break;
    // Behind by whole periods (this process was stalled): the arm moved on
    // meanwhile, so the physics catches up first and only the last period
    // reads and answers the bus, with the state of now. Answering the
    // queued commands first, with the state from before the stall, and
    // then jumping the physics ahead showed the loop a position jump of the
    // whole stall between two replies one tick apart. The deadlines stay on
    // the grid and every overrun is counted.
    while (now_ns() > deadline + period_ns && (max_ticks == 0 || sim.tick() + 1 < max_ticks)) {
      sim.on_unattended_tick();
      deadline += period_ns;
      ++missed;
      if (sim.tick() % status_every == 0) print_status(sim, missed);
    }
    sim.on_tick();
    if (sim.tick() % status_every == 0) print_status(sim, missed);
  }
  if (sim.tick() % status_every != 0) print_status(sim, missed);
  std::printf("stiffrt-sim: stopped after %llu ticks\n", static_cast<unsigned long long>(sim.tick()));
}

}  // namespace

int main(int argc, char** argv) {
  SimArgs args;
  if (const std::optional<int> rc = parse_args(argc, argv, args)) return *rc;
  std::unique_ptr<stiffrt::sim_bus::Simulator> sim;
  std::vector<std::unique_ptr<stiffrt::drivers::CanBus>> buses;
  if (const std::optional<int> rc = start_simulator(args, sim, buses)) return *rc;
  run_ticks(*sim, args);
  return 0;
}
