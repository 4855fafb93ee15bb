// `stiffrt replay --config FILE --log LOG [--compare] [--out NEW]`: a recorded
// CAN session fed back through the loop in lockstep (replay.hpp), its
// commands compared with the recorded ones, and the safety properties
// checked on both streams.
//
// Exit codes: 0 all checks passed; 1 the commands diverge beyond the
// tolerance (with --compare) or a safety property fails; 2 bad input (flag,
// config, unreadable or malformed log — file:line — or a log that cannot be
// replayed); 3 the checks passed but output was lost (--out or stdout could
// not be written: common::OutputError, checked_stdout.hpp).
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "flags.hpp"
#include "stiffrt/common/checked_stdout.hpp"
#include "stiffrt/common/output_file.hpp"
#include "stiffrt/common/strict_number.hpp"
#include "stiffrt/drivers/logs/candump_log.hpp"
#include "stiffrt/replay/replay.hpp"
#include "stiffrt/firmware_rt/tick/runtime.hpp"
#include "subcommands.hpp"

namespace stiffrt::firmware_rt::app {
namespace {

constexpr int kExitCheckFailed = 1;

const std::vector<FlagSpec>& replay_flags() {
  static const std::vector<FlagSpec> spec = {
      {"--config", "FILE", "the runtime config the log was recorded with (its `simulation` section is ignored); required"},
      {"--log", "LOG", "candump log (--record-can, or candump -l [-x]); required"},
      {"--compare", "", "compare the produced host→drive frames with the recorded ones"},
      {"--torque-tolerance-Nm", "X", "with --compare: accept torque differences up to X N·m (default 0: bit-exact)"},
      {"--torque-tolerance-ticks", "N",
       "with --compare: accept, per joint, N times the largest one-tick change of its recorded torque plus one code "
       "step (for a capture by another process, whose replies can land a tick off)"},
      {"--out", "NEW", "write the replayed session (fed frames R, produced frames T) as a candump log"},
      {"--stop-tick", "N", "ask the loop to stop before tick N (default: inferred from the recorded shutdown)"},
      {"--no-stop", "", "never ask the loop to stop"},
      {"--help", "", "this text"},
  };
  return spec;
}

std::string usage() {
  return "usage: stiffrt replay --config FILE --log LOG [--compare] [--torque-tolerance-Nm X | --torque-tolerance-ticks N]\n"
         "                      [--out NEW]\n"
         "                      [--stop-tick N | --no-stop]\n\n"
         "Feeds the drive→host frames of LOG into the loop tick by tick (virtual time, the\n"
         "recorded timing), records what the loop sends, and checks on the recorded and the\n"
         "replayed stream: torques within the joint limits, torque steps within\n"
         "limits.torque_rate_Nm_s, and the fault reaction to every feedback gap longer than\n"
         "the joint map's stale_after_ticks + safety.stale_feedback_ticks.\n\nflags:\n" +
         flags_usage(replay_flags()) +
         "\nexit codes: 0 checks passed, 1 divergence beyond the tolerance or a safety violation,\n"
         "2 bad flag, config or log, 3 checks passed but output was lost (--out or stdout)\n";
}

std::int64_t parse_tick(const std::string& text) {
  const std::int64_t v = common::parse_decimal_integer(text).value_or(-1);
  if (v < 0) {
    throw UsageError("--stop-tick: '" + text + "' is not a tick number (an integer >= 0)");
  }
  return v;
}

double parse_tolerance(const std::string& text) {
  const double v = common::parse_decimal(text).value_or(-1.0);
  if (!(v >= 0.0) || v > 1e6) {
    throw UsageError("--torque-tolerance-Nm: '" + text + "' is not a torque in [0, 1e6] N·m");
  }
  return v;
}

std::string joint_name(const drivers::JointMapConfig& m, std::optional<std::size_t> j) {
  if (!j) return "-";
  return std::to_string(*j + 1) + " (" + m.joints.at(*j).name + ")";
}

std::size_t print_safety(const char* stream, const SafetyResult& s, const drivers::JointMapConfig& m) {
  std::size_t reacting = 0;
  for (const auto& g : s.gaps) reacting += g.needs_reaction;
  common::print("safety (%s): %zu torque commands, %zu feedback gaps (%zu longer than the stale limit): %s\n", stream,
              s.torque_commands, s.gaps.size(), reacting, s.violations.empty() ? "ok" : "VIOLATED");
  for (const auto& v : s.violations) {
    common::print("  tick %lld, joint %s: %s\n", static_cast<long long>(v.tick), joint_name(m, v.joint).c_str(), v.what.c_str());
  }
  return s.violations.size();
}

// The flags of one replay, read and cross-checked.
struct ReplayRequest {
  Flags flags;
  ReplayOptions options;
  double tolerance_Nm = 0.0;
  std::int64_t tolerance_ticks = 0;
};

// Throws UsageError on a missing, conflicting or malformed flag.
void check_replay_flags(ReplayRequest& req) {
  const Flags& flags = req.flags;
  if (!flags.has("--config")) throw UsageError("missing required flag --config FILE");
  if (!flags.has("--log")) throw UsageError("missing required flag --log LOG");
  if (flags.has("--stop-tick") && flags.has("--no-stop")) throw UsageError("--stop-tick and --no-stop exclude each other");
  if (flags.has("--torque-tolerance-Nm") && !flags.has("--compare")) {
    throw UsageError("--torque-tolerance-Nm needs --compare");
  }
  if (flags.has("--torque-tolerance-ticks") && !flags.has("--compare")) {
    throw UsageError("--torque-tolerance-ticks needs --compare");
  }
  if (flags.has("--torque-tolerance-ticks") && flags.has("--torque-tolerance-Nm")) {
    throw UsageError("--torque-tolerance-ticks and --torque-tolerance-Nm exclude each other");
  }
  if (flags.has("--torque-tolerance-ticks")) {
    const std::string t = flags.value("--torque-tolerance-ticks");
    req.tolerance_ticks = common::parse_decimal_integer(t).value_or(-1);
    if (req.tolerance_ticks < 1 || req.tolerance_ticks > 1000) {
      throw UsageError("--torque-tolerance-ticks: '" + t + "' is not a number of ticks (an integer in [1, 1000])");
    }
  }
  if (flags.has("--stop-tick")) req.options.stop_tick = parse_tick(flags.value("--stop-tick"));
  req.options.never_stop = flags.has("--no-stop");
  if (flags.has("--torque-tolerance-Nm")) req.tolerance_Nm = parse_tolerance(flags.value("--torque-tolerance-Nm"));
}

// The replay's inputs and what the loop did with them.
struct ReplayOutcome {
  RuntimeConfig config;
  TickedLog log;
  ReplayRun run;
  std::optional<drivers::JointBusMap> map;
};

// Reads config and log and runs the loop over them; throws stiffrt::Error
// (file and line or key in its text) or another std::exception on bad input.
void load_and_replay(const ReplayRequest& req, const std::string& log_path, ReplayOutcome& o) {
  o.config = load_runtime_config(req.flags.value("--config"));
  // read_candump_file goes through the bounded reader: a missing file, a
  // directory, a FIFO or /dev/zero is refused there with its real problem.
  const auto records = drivers::read_candump_file(log_path);  // "LOG:LINE: reason" on a malformed line
  o.map.emplace(load_joint_map_config(o.config), drivers::BudgetPolicy::kWarnOnly);
  o.log = split_into_ticks(records, *o.map, o.config.loop.period_ns(), log_path);
  o.run = replay_through_runtime(o.config, o.log, req.options);
}

void print_overview(const ReplayRequest& req, const std::string& log_path, const ReplayOutcome& o) {
  const TickedLog& log = o.log;
  const ReplayRun& run = o.run;
  common::print("stiffrt replay: %s: %zu ticks at %g Hz, %zu frames on the map's buses (%zu fed to the loop",
              log_path.c_str(), log.ticks.size(), o.config.loop.rate_hz, log.frames, run.frames_fed);
  if (run.error_frames_not_fed > 0) common::print(", %zu error frames not fed", run.error_frames_not_fed);
  if (log.register_frames > 0) common::print(", %zu Damiao register frames of the start-up not fed", log.register_frames);
  common::print("), %zu on other interfaces\n", log.frames_other_interfaces);
  common::print("iterations: %zu with commands, %zu silent (a faulted loop); %llu deadlines slept through by the "
              "recorded loop, %llu counted missed by the replayed one\n",
              log.ticks.size() - log.silent_ticks, log.silent_ticks, static_cast<unsigned long long>(log.deadlines_missed),
              static_cast<unsigned long long>(run.summary.deadline_misses));
  if (run.stop_tick >= 0) {
    common::print("stop: asked before tick %lld (%s)\n", static_cast<long long>(run.stop_tick),
                req.options.stop_tick ? "--stop-tick" : "inferred from the recorded shutdown");
  } else {
    common::print("stop: not asked\n");
  }
  common::print("replayed loop: final mode %s, %zu faults\n", to_string(run.summary.final_mode), run.summary.faults.size());
  for (const auto& f : run.summary.faults) common::print("  fault at tick %lld: %s\n", static_cast<long long>(f.tick), f.reason.c_str());
}

// --torque-tolerance-ticks N: one tick of feedback moves a command by about
// what one tick moved it in the recorded session; one code step more for the
// quantisation. Printed, since it is computed from the log.
std::vector<double> tolerance_from_ticks(const ReplayOutcome& o, std::int64_t tolerance_ticks) {
  const auto& m = o.map->config();
  std::vector<double> per_joint(m.joints.size(), 0.0);
  const HostFramesPerTick recorded_frames = recorded_host_frames(o.log);
  const std::vector<double> step = largest_torque_step_Nm(recorded_frames, *o.map);
  std::vector<double> code_step(m.joints.size(), 0.0);
  for (const auto& tick : recorded_frames) {
    for (const auto& f : tick) {
      const HostFrameView v = describe_host_frame(f, *o.map);
      if (v.joint && v.torque_Nm) code_step[*v.joint] = v.torque_resolution_Nm;
    }
  }
  common::print("compare: tolerance per joint = %lld x its largest one-tick torque change + one code step:",
              static_cast<long long>(tolerance_ticks));
  for (std::size_t j = 0; j < per_joint.size(); ++j) {
    per_joint[j] = static_cast<double>(tolerance_ticks) * step[j] + code_step[j];
    common::print(" %zu: %.6g N·m", j + 1, per_joint[j]);
  }
  common::print("\n");
  return per_joint;
}

// --compare: the produced host frames against the recorded ones. True when
// they diverge beyond the tolerance.
bool compare_and_print(const ReplayRequest& req, const ReplayOutcome& o) {
  const auto& m = o.map->config();
  const TickedLog& log = o.log;
  const std::vector<double> per_joint = req.tolerance_ticks > 0 ? tolerance_from_ticks(o, req.tolerance_ticks)
                                                                : std::vector<double>(m.joints.size(), req.tolerance_Nm);
  const CompareResult c = compare_host_frames(recorded_host_frames(log), o.run.produced, *o.map, per_joint);
  bool failed = false;
  if (c.bit_exact) {
    common::print("compare: bit-exact over %zu ticks\n", c.ticks_compared);
  } else {
    const auto& d = *c.first;
    common::print("compare: first divergence at tick %lld (t = %.6f s), joint %s, %s: recorded %s, produced %s\n",
                static_cast<long long>(d.tick),
                static_cast<double>(log.ticks.at(static_cast<std::size_t>(d.tick)).start_ns - log.t0_ns) * 1e-9,
                joint_name(m, d.joint).c_str(), d.field.c_str(), d.recorded.c_str(), d.produced.c_str());
    if (req.tolerance_ticks > 0) {
      common::print("compare: %s (torque tolerance per joint above)\n", c.within_tolerance ? "within tolerance" : "DIVERGES");
    } else {
      common::print("compare: %s (torque tolerance %g N·m)\n", c.within_tolerance ? "within tolerance" : "DIVERGES",
                    req.tolerance_Nm);
    }
    failed = !c.within_tolerance;
  }
  common::print("torque difference per joint (produced - recorded):\n");
  for (std::size_t j = 0; j < c.per_joint.size(); ++j) {
    const auto& p = c.per_joint[j];
    common::print("  joint %s: max %.6g N·m", joint_name(m, j).c_str(), p.max_abs_Nm);
    if (p.max_tick >= 0) common::print(" at tick %lld", static_cast<long long>(p.max_tick));
    common::print(", rms %.6g N·m, %zu of %zu ticks differ\n", p.rms_Nm, p.differing_ticks, p.compared_ticks);
  }
  return failed;
}

// The safety properties on the recorded and on the replayed stream (and the
// second sender's commands, with the recorded ones). True when one fails.
bool check_and_print_safety(const std::string& log_path, const ReplayOutcome& o) {
  const auto& m = o.map->config();
  const TickedLog& log = o.log;
  const SafetyLimits lim = safety_limits_of(o.config, m, o.run.torque_limits_Nm);
  const auto feedback = feedback_per_tick(log, *o.map);
  SafetyResult recorded = check_safety(recorded_host_frames(log), feedback, *o.map, lim);
  if (!log.second_sender.empty()) {
    const auto& first = log.second_sender.front();
    std::printf("second sender: %zu command frames on the drives' command ids marked R (received from another node, "
                "the log's own commands are marked T), first at %s:%zu; checked as commands\n",
                log.second_sender.size(), log_path.c_str(), first.line);
    for (auto& v : check_second_sender(log, *o.map, lim)) recorded.violations.push_back(std::move(v));
  }
  SafetyResult replayed = check_safety(o.run.produced, feedback, *o.map, lim);
  for (auto& v : check_fault_reaction(replayed.gaps, o.run.mode_after_tick)) replayed.violations.push_back(std::move(v));
  bool failed = print_safety("recorded", recorded, m) > 0;
  failed = print_safety("replayed", replayed, m) > 0 || failed;
  for (const auto& g : replayed.gaps) {
    if (!g.needs_reaction) continue;
    common::print("  gap: joint %s silent from tick %lld for %lld ticks%s; fault required by tick %lld\n",
                joint_name(m, g.joint).c_str(), static_cast<long long>(g.first_tick),
                static_cast<long long>(g.length_ticks), g.open_at_end ? " (to the end of the log)" : "",
                static_cast<long long>(g.reaction_tick));
  }
  return failed;
}

int replay(const std::vector<std::string>& args) {
  ReplayRequest req;
  try {
    req.flags = parse_flags(args, replay_flags());
    if (req.flags.has("--help")) {
      std::cout << usage();
      return kExitOk;
    }
    check_replay_flags(req);
  } catch (const UsageError& e) {
    std::cerr << "stiffrt replay: error: " << e.what() << " (try stiffrt replay --help)\n";
    return kExitUsage;
  }

  const std::string log_path = req.flags.value("--log");
  // --out opened before the replay: an unwritable path or a FIFO without a
  // reader fails now; written (temporary + rename) after it.
  std::unique_ptr<common::OutputFile> out_file;
  try {
    if (req.flags.has("--out")) out_file = std::make_unique<common::OutputFile>(req.flags.value("--out"), "--out");
  } catch (const common::OutputError& e) {
    std::cerr << "stiffrt replay: error: " << e.what() << "\n";
    return kExitUsage;
  }
  ReplayOutcome o;
  try {
    load_and_replay(req, log_path, o);
  } catch (const stiffrt::Error& e) {  // config, model, log, bus: the text names file and line or key
    std::cerr << "stiffrt replay: error: " << e.what() << "\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "stiffrt replay: error: " << e.what() << "\n";
    return kExitUsage;
  }

  print_overview(req, log_path, o);
  bool failed = false;
  if (req.flags.has("--compare")) failed = compare_and_print(req, o);
  failed = check_and_print_safety(log_path, o) || failed;

  bool out_lost = false;
  if (out_file) {
    try {
      out_file->commit(drivers::format_candump(replay_output_records(o.log, o.run, o.map->config())));
    } catch (const common::OutputError& e) {
      std::cerr << "stiffrt replay: error: " << e.what() << "\n";
      out_lost = true;
    }
  }
  common::print("result: %s\n", failed ? "FAIL" : "PASS");
  // A verdict outranks lost output (main() keeps a 1); lost output alone is 3.
  if (failed) return kExitCheckFailed;
  return out_lost ? common::kExitOutputLost : kExitOk;
}

const bool kRegistered = register_subcommand(
    {"replay", "feed a recorded CAN log through the loop; --compare checks the commands", replay});

}  // namespace
}  // namespace stiffrt::firmware_rt::app
