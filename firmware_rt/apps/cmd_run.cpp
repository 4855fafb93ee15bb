// `stiffrt [run] --config FILE ...`: start-up, the RT thread, the status line
// and signals on the main thread, the summary at the end.
#include <signal.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cerrno>
#include <future>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>

#include "flags.hpp"
#include "stiffrt/common/checked_stdout.hpp"
#include "stiffrt/common/output_file.hpp"
#include "stiffrt/common/signal_policy.hpp"
#include "stiffrt/firmware_rt/reporting/can_recorder.hpp"
#include "stiffrt/firmware_rt/platform/kernel_check.hpp"
#include "stiffrt/firmware_rt/tick/robot_link.hpp"
#include "stiffrt/firmware_rt/platform/rt_setup.hpp"
#include "stiffrt/firmware_rt/tick/runtime.hpp"
#include "stiffrt/firmware_rt/telemetry/telemetry_services.hpp"
#include "stiffrt/sim_link/simulated_link.hpp"
#include "subcommands.hpp"
#include "trajectory_csv.hpp"

namespace stiffrt::firmware_rt::app {
namespace {

const std::vector<FlagSpec>& run_flags() {
  static const std::vector<FlagSpec> spec = {
      {"--config", "FILE", "runtime config (YAML, docs/configuration.md); required"},
      {"--seconds", "S", "stop after S seconds of loop time (default: until a stop signal)"},
      {"--lockstep", "", "virtual time: the simulated robot is advanced by the loop, as fast as the CPU allows"},
      {"--summary-json", "PATH", "write the run summary as JSON"},
      {"--record-can", "PATH", "write every frame sent and received in candump log format"},
      {"--trajectory-csv", "PATH", "lockstep only: write t_s,mode,q1..qn every 10 ms of loop time as CSV"},
      {"--lcm-url", "URL", "LCM URL (overrides lcm.url)"},
      {"--help", "", "this text"},
  };
  return spec;
}

std::string usage() {
  return "usage: stiffrt [run] --config FILE [--seconds S] [--lockstep] [--summary-json PATH]\n"
         "               [--record-can PATH] [--trajectory-csv PATH] [--lcm-url URL]\n\n"
         "Runs the 1 kHz stiffness-control loop on the config's buses, or on the in-process\n"
         "simulated robot when the config has a `simulation` section. SIGINT, SIGTERM, SIGHUP,\n"
         "SIGQUIT, SIGUSR1 and every other signal that would end the process ramp the torque\n"
         "down, disable the drives, write the summary (naming the signal) and exit 0; so does\n"
         "a closed stdout (EPIPE), with exit 3.\n\nflags:\n" +
         flags_usage(run_flags()) + "\nexit codes: 0 run completed, 2 bad flag, config or start-up failure, 3 run completed but\n"
         "output was lost: the --record-can log is incomplete (write errors or dropped frames; see\n"
         "the summary), --summary-json or --trajectory-csv could not be written, or stdout failed\n";
}

// The RT thread's setup (policy from the config) and loop. In lockstep the
// loop never sleeps, so SCHED_FIFO and pinning are skipped: a busy FIFO
// thread would starve the machine.
void rt_thread(Runtime& runtime, RtSetupOptions rt, bool lockstep, std::promise<RtSetupReport> setup,
               std::atomic<bool>& done, TrajectoryCsv* trajectory) {
  if (lockstep) {
    rt.priority = 0;
    rt.cpu = -1;
  }
  try {
    setup.set_value(apply_rt_setup(rt));
  } catch (...) {
    setup.set_exception(std::current_exception());
    done.store(true);
    return;
  }
  if (trajectory != nullptr) {
    // Lockstep only (checked at start-up): sample between ticks on this thread.
    while (runtime.tick()) {
      trajectory->after_tick(runtime.ticks(), static_cast<double>(runtime.ticks()) * runtime.period_s(), runtime.mode(),
                             runtime.measured_q_rad());
    }
  } else {
    runtime.run();
  }
  done.store(true, std::memory_order_release);
}

// What the supervisor saw: who asked for the stop, status lines lost.
struct SupervisorReport {
  std::string stop_cause;
  std::uint64_t status_lines_dropped = 0;
};

// Status about twice a second and signals, until the RT thread is done.
// Status lines never wait for stdout (stall limit 0): a stalled reader (a
// paused pager, a terminal stopped with Ctrl-S) costs lines, never the
// thread that takes the stop signals. A reader that is gone (EPIPE) is what
// SIGPIPE used to mean, so it stops the run the same clean way.
SupervisorReport supervise(Runtime& runtime, const std::atomic<bool>& done, const sigset_t& signals,
                           const CanRecorder* recorder) {
  using clock = std::chrono::steady_clock;
  auto last_print = clock::now();
  std::int64_t last_tick = 0;
  std::optional<StatusSnapshot> latest;
  SupervisorReport report;
  const auto stop = [&](const std::string& cause) {
    if (!report.stop_cause.empty()) return;
    report.stop_cause = cause;
    std::cerr << "stiffrt: " << cause << ": stopping (torque ramp-down, drives disabled)" << std::endl;
    runtime.request_stop();
  };
  while (!done.load(std::memory_order_acquire)) {
    const timespec wait{0, 50'000'000};
    siginfo_t info;
    if (sigtimedwait(&signals, &info, &wait) > 0) stop(common::signal_name(info.si_signo));
    StatusSnapshot s;
    while (runtime.status_ring().try_pop(s)) latest = s;
    const auto now = clock::now();
    const double dt = std::chrono::duration<double>(now - last_print).count();
    if (latest && dt >= 0.5) {
      const double rate = static_cast<double>(latest->tick - last_tick) / dt;
      std::string line = format_status_line(*latest, rate);
      // A record with holes says so on every line from the first hole on.
      if (recorder != nullptr && (recorder->write_errors() > 0 || recorder->dropped() > 0)) {
        line += " | CAN record INCOMPLETE: " + std::to_string(recorder->write_errors()) + " write errors, " +
                std::to_string(recorder->dropped()) + " dropped";
      }
      const std::uint64_t stalled_before = common::flush_stdout().stalled;
      std::cout << line << std::endl;
      const common::StdoutState out = common::flush_stdout();
      if (out.stalled > stalled_before) ++report.status_lines_dropped;
      if (out.error == EPIPE) stop("stdout closed (EPIPE)");
      last_tick = latest->tick;
      last_print = now;
    }
  }
  return report;
}

// The flags of `run`: nullopt to go on, or the exit code when --help was
// printed or a flag is wrong.
std::optional<int> read_run_flags(const std::vector<std::string>& args, Flags& flags) {
  try {
    flags = parse_flags(args, run_flags());
    if (flags.has("--help")) {
      std::cout << usage();
      return kExitOk;
    }
    if (!flags.has("--config")) throw UsageError("missing required flag --config FILE");
  } catch (const UsageError& e) {
    std::cerr << "stiffrt: error: " << e.what() << " (try stiffrt --help)\n";
    return kExitUsage;
  }
  return std::nullopt;
}

// --lockstep and --seconds as the runtime's options (with the link factory).
RuntimeOptions options_from_flags(const Flags& flags, const RuntimeConfig& config) {
  RuntimeOptions options;
  options.lockstep = flags.has("--lockstep");
  options.make_link = sim_link::robot_link_factory();
  if (options.lockstep && config.simulation_yaml.empty()) {
    throw UsageError("--lockstep needs a config with a `simulation` section (virtual time cannot drive real buses)");
  }
  if (flags.has("--seconds")) {
    const double s = parse_positive_number("--seconds", flags.value("--seconds"), 1e7);
    // max_ticks 0 means "no limit": a positive duration must never round to it.
    const long long ticks = std::llround(s * config.loop.rate_hz);
    if (ticks < 1) {
      std::ostringstream os;
      os << "--seconds: got '" << flags.value("--seconds") << "', which is less than one tick at "
         << config.loop.rate_hz << " Hz; expected at least " << 0.5 / config.loop.rate_hz << " s";
      throw UsageError(os.str());
    }
    options.max_ticks = static_cast<std::uint64_t>(ticks);
  }
  return options;
}

// --summary-json and --trajectory-csv, opened before the run, written after it.
struct RunOutputFiles {
  std::unique_ptr<common::OutputFile> summary;
  std::unique_ptr<common::OutputFile> trajectory;
};

// An unwritable --summary-json must fail now, not after the run it was to
// record; so must a FIFO without a reader (OutputFile opens it without
// blocking). Opened here, written after the run (a FIFO stays open, so its
// reader does not see an end of file in between).
RunOutputFiles open_output_files(const Flags& flags, const RuntimeOptions& options) {
  RunOutputFiles files;
  if (flags.has("--summary-json")) {
    files.summary = std::make_unique<common::OutputFile>(flags.value("--summary-json"), "--summary-json");
  }
  if (flags.has("--trajectory-csv")) {
    if (!options.lockstep) throw UsageError("--trajectory-csv needs --lockstep (it samples between virtual-time ticks)");
    if (!flags.has("--seconds")) throw UsageError("--trajectory-csv needs --seconds S (its storage is reserved up front)");
    files.trajectory = std::make_unique<common::OutputFile>(flags.value("--trajectory-csv"), "--trajectory-csv");
  }
  return files;
}

// --record-can: the recorder over the config's buses, handed to the runtime.
std::unique_ptr<CanRecorder> open_can_recorder(const Flags& flags, const RuntimeConfig& config,
                                               RuntimeOptions& options) {
  if (!flags.has("--record-can")) return nullptr;
  std::vector<std::string> bus_names;
  for (const auto& b : load_joint_map_config(config).buses) bus_names.push_back(b.name);
  auto recorder = std::make_unique<CanRecorder>(flags.value("--record-can"), bus_names);
  options.recorder = recorder.get();
  return recorder;
}

// --trajectory-csv: a row every 10 ms of loop time, its storage reserved up front.
std::unique_ptr<TrajectoryCsv> make_trajectory(const Flags& flags, const RuntimeConfig& config,
                                               const RuntimeOptions& options, const Runtime& runtime) {
  if (!flags.has("--trajectory-csv")) return nullptr;
  const auto every = static_cast<std::uint64_t>(std::max(1L, std::lround(0.01 * config.loop.rate_hz)));
  // Room for the stop after max_ticks (ramp, disable): 5 s more than asked.
  const auto stop_ticks = static_cast<std::uint64_t>(5.0 * config.loop.rate_hz);
  return std::make_unique<TrajectoryCsv>(runtime.model().dof(), options.max_ticks + stop_ticks, every);
}

// What runs where, on stdout before the loop starts.
void print_start_banner(const RuntimeConfig& config, const RuntimeOptions& options, Runtime& runtime,
                        const TelemetryServices& telemetry) {
  std::cout << "stiffrt: " << config.source_file << ": " << runtime.model().dof() << " joints, "
            << config.loop.rate_hz << " Hz, " << (options.lockstep ? "lockstep (virtual time)" : "real time")
            << (runtime.link().simulated() ? ", in-process simulated robot" : ", hardware buses")
            << ", LCM " << (telemetry.warning().empty() ? telemetry.url() : std::string("off")) << std::endl;
  // Real time only: the kernel decides the wake-up latency (PREEMPT_RT,
  // isolation, throttling); lockstep never sleeps, so it does not matter there.
  if (!options.lockstep) {
    std::istringstream report(format_kernel_report(inspect_kernel("/", config.rt.cpu)));
    for (std::string line; std::getline(report, line);) std::cout << "stiffrt: " << line << "\n";
  }
}

// The run itself: blocks the stop signals, starts telemetry, the recorder and
// the RT thread, supervises until the loop is done, and stops them again.
// Rethrows an RT setup failure once the thread has ended.
SupervisorReport run_loop(Runtime& runtime, const RuntimeConfig& config, const RuntimeOptions& options,
                          const sigset_t& signals, TelemetryServices& telemetry, CanRecorder* recorder,
                          TrajectoryCsv* trajectory) {
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);  // before any thread exists (see run())
  if (recorder != nullptr) telemetry.watch_recorder(recorder);
  telemetry.start();
  if (recorder != nullptr) recorder->start();

  std::atomic<bool> done{false};
  std::promise<RtSetupReport> setup;
  std::future<RtSetupReport> setup_result = setup.get_future();
  std::thread loop(rt_thread, std::ref(runtime), config.rt, options.lockstep, std::move(setup), std::ref(done),
                   trajectory);
  try {
    const RtSetupReport report = setup_result.get();
    for (const auto& w : report.warnings) std::cerr << "stiffrt: warning: rt setup: " << w << "\n";
  } catch (...) {
    loop.join();
    throw;
  }
  common::set_stdout_stall_limit_ms(0);
  const SupervisorReport supervised = supervise(runtime, done, signals, recorder);
  loop.join();
  common::set_stdout_stall_limit_ms(common::kOutputStallLimitMs);
  if (recorder != nullptr) recorder->stop();
  telemetry.stop();
  return supervised;
}

// The runtime's summary with what the threads around the loop counted.
RunSummary collect_summary(Runtime& runtime, const TelemetryServices& telemetry, const SupervisorReport& supervised,
                           const CanRecorder* recorder, const RuntimeOptions& options, const Flags& flags) {
  RunSummary summary = runtime.summary();
  summary.telemetry_published = telemetry.published();
  summary.telemetry_dropped = telemetry.dropped();
  summary.telemetry_publish_failures = telemetry.publish_failures();
  summary.telemetry_unpublished = telemetry.unpublished();
  summary.commands_accepted = telemetry.commands_accepted();
  summary.commands_rejected = telemetry.commands_rejected();
  summary.commands_refused = telemetry.commands_refused();
  summary.command_datagrams_malformed = telemetry.command_datagrams_malformed();
  summary.stop_cause = supervised.stop_cause;
  if (summary.stop_cause.empty() && options.max_ticks > 0 && summary.ticks >= options.max_ticks) {
    summary.stop_cause = "--seconds " + flags.value("--seconds");
  }
  summary.status_lines_dropped = supervised.status_lines_dropped;
  if (recorder != nullptr) {
    summary.can_recording = true;
    summary.can_record_stop_dropped = recorder->stop_dropped();
    summary.can_frames_recorded = recorder->written();
    summary.can_frames_dropped = recorder->dropped();
    summary.can_record_write_errors = recorder->write_errors();
  }
  return summary;
}

// Writes the output files and turns the run into an exit code.
int finish_run(const RunSummary& summary, RunOutputFiles& files, const TrajectoryCsv* trajectory, const Flags& flags) {
  // Each output on its own: a failed one is reported, the others still written.
  int rc = kExitOk;
  const auto write_output = [&](common::OutputFile& file, const std::string& text) {
    try {
      file.commit(text);
      return true;
    } catch (const common::OutputError& e) {
      std::cerr << "stiffrt: error: " << e.what() << "\n";
      rc = common::kExitOutputLost;
      return false;
    }
  };
  if (files.summary) write_output(*files.summary, summary_json(summary));
  if (trajectory != nullptr && write_output(*files.trajectory, trajectory->csv())) {
    std::cout << "trajectory: " << trajectory->rows() << " rows written to " << flags.value("--trajectory-csv")
              << (trajectory->dropped() ? ", " + std::to_string(trajectory->dropped()) + " dropped" : std::string()) << "\n";
  }
  if (!summary.start_refusal.empty()) {  // the stiffness law never ran: a start-up failure
    std::cerr << "stiffrt: error: " << summary.start_refusal << "\n";
    return kExitUsage;
  }
  if (summary.can_record_incomplete()) {
    std::cerr << "stiffrt: error: --record-can " << flags.value("--record-can") << ": the record is incomplete ("
              << summary.can_record_write_errors << " write errors, " << summary.can_frames_dropped
              << " frames dropped); exit code " << kExitRecordIncomplete << "\n";
    return kExitRecordIncomplete;
  }
  return rc;  // main() turns a 0 into 3 when stdout lost output
}

int run(const std::vector<std::string>& args) {
  Flags flags;
  if (const std::optional<int> rc = read_run_flags(args, flags)) return *rc;

  // The stop signals (common::stop_signals: every catchable signal that
  // would end the process) keep their default action through the whole
  // start-up: reading a config, a model or a log, opening buses; no drive is
  // enabled yet. They are blocked only just before the first thread starts
  // (every thread inherits the mask, run_loop), and from then on the main
  // thread takes them with sigtimedwait and stops the loop cleanly.
  const sigset_t signals = common::stop_signals();

  try {
    const RuntimeConfig config = load_runtime_config(flags.value("--config"));
    RuntimeOptions options = options_from_flags(flags, config);
    RunOutputFiles files = open_output_files(flags, options);
    // Before any other thread exists: they inherit this mask (rt.cpu pinned only).
    if (!options.lockstep) {
      if (const std::string w = keep_off_cpu(config.rt.cpu); !w.empty()) std::cerr << "stiffrt: warning: " << w << "\n";
    }
    const std::unique_ptr<CanRecorder> recorder = open_can_recorder(flags, config, options);
    auto runtime = std::make_unique<Runtime>(config, options);
    const std::unique_ptr<TrajectoryCsv> trajectory = make_trajectory(flags, config, options, *runtime);
    TelemetryServices telemetry(config.lcm, flags.get("--lcm-url").value_or(""), runtime->telemetry_rings(),
                                runtime->command_ring(), runtime->command_limits());
    if (!telemetry.warning().empty()) std::cerr << "stiffrt: warning: " << telemetry.warning() << "\n";
    print_start_banner(config, options, *runtime, telemetry);
    const SupervisorReport supervised =
        run_loop(*runtime, config, options, signals, telemetry, recorder.get(), trajectory.get());
    const RunSummary summary = collect_summary(*runtime, telemetry, supervised, recorder.get(), options, flags);
    std::cout << format_summary_text(summary);
    return finish_run(summary, files, trajectory.get(), flags);
  } catch (const UsageError& e) {
    std::cerr << "stiffrt: error: " << e.what() << " (try stiffrt --help)\n";
    return kExitUsage;
  } catch (const stiffrt::Error& e) {
    // Every start-up error (config, model, bus, LCM, RT setup, files): its
    // text names file, key, value and what was expected.
    std::cerr << "stiffrt: error: " << e.what() << "\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "stiffrt: error: " << e.what() << "\n";
    return kExitUsage;
  }
}

const bool kRegistered = register_subcommand({"run", "run the control loop (the default)", run});

}  // namespace
}  // namespace stiffrt::firmware_rt::app
