#include "stiffrt/replay/replay.hpp"

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>
#include <yaml-cpp/yaml.h>

#include "stiffrt/common/bounded_file.hpp"
#include "stiffrt/common/strict_yaml.hpp"
#include "stiffrt/drivers/buses/bus_uri.hpp"
#include "stiffrt/drivers/buses/can_bus.hpp"
#include "stiffrt/firmware_rt/tick/runtime.hpp"

namespace stiffrt::firmware_rt {

using drivers::CanFrame;

namespace {

std::string read_text(const std::string& path) {
  try {
    return common::read_bounded_file(path, common::kMaxConfigBytes, "joint map config file");
  } catch (const common::FileReadError& e) {
    throw ReplayError(e.what());
  }
}


}  // namespace

RuntimeConfig replay_config(const RuntimeConfig& config, const std::string& bus_prefix) {
  RuntimeConfig out = config;
  const std::string text =
      config.joint_bus_map_path.empty() ? config.joint_bus_map_yaml : read_text(config.joint_bus_map_path);
  YAML::Node map;
  try {
    map = common::load_strict_yaml(text, config.source_file + " (joint_bus_map)");
  } catch (const common::StrictYamlError& e) {
    throw ReplayError(e.what());
  }
  YAML::Node buses = map["buses"];
  if (!buses || !buses.IsSequence()) {
    throw ReplayError(config.source_file + ": joint_bus_map: no buses list to replay on");
  }
  for (std::size_t b = 0; b < buses.size(); ++b) buses[b]["uri"] = "loopback:" + bus_prefix + std::to_string(b);
  YAML::Emitter emit;
  emit << map;
  out.joint_bus_map_path.clear();
  out.joint_bus_map_yaml = emit.c_str();
  out.simulation_yaml.clear();
  return out;
}

SafetyLimits safety_limits_of(const RuntimeConfig& config, const drivers::JointMapConfig& joint_map,
                              const std::vector<double>& torque_limits_Nm) {
  SafetyLimits l;
  l.torque_limit_Nm = torque_limits_Nm;
  l.torque_rate_Nm_s = config.limits.torque_rate_Nm_s;
  l.period_s = static_cast<double>(config.loop.period_ns()) * 1e-9;
  l.stale_after_ticks = static_cast<int>(joint_map.stale_after_ticks);
  l.stale_feedback_ticks = config.safety.stale_feedback_ticks;
  l.fault_zero_torque = config.safety.fault.action == FaultAction::kZeroTorque;
  l.fault_torque_fraction = config.safety.fault.torque_fraction;
  return l;
}

std::optional<InferredStop> infer_stop(const HostFramesPerTick& recorded, const drivers::JointBusMap& map,
                                       std::int64_t ramp_ticks) {
  // The last tick with frames, then the run of disable-only ticks ending there.
  auto last = static_cast<std::int64_t>(recorded.size()) - 1;
  while (last >= 0 && recorded[static_cast<std::size_t>(last)].empty()) --last;
  if (last < 0) return std::nullopt;
  std::int64_t first_disable = last + 1;
  for (std::int64_t k = last; k >= 0; --k) {
    const auto& frames = recorded[static_cast<std::size_t>(k)];
    bool all_disable = !frames.empty();
    for (const CanFrame& f : frames) all_disable = all_disable && is_disable_frame(describe_host_frame(f, map));
    if (!all_disable) break;
    first_disable = k;
  }
  if (first_disable > last) return std::nullopt;
  return InferredStop{first_disable, std::max<std::int64_t>(0, first_disable - ramp_ticks - 1)};
}

ReplayRun replay_through_runtime(const RuntimeConfig& config, const TickedLog& log, const ReplayOptions& options) {
  static std::atomic<int> calls{0};
  const std::string prefix = "stiffrt_replay_" + std::to_string(::getpid()) + "_" + std::to_string(calls++) + "_";
  const RuntimeConfig cfg = replay_config(config, prefix);

  // Our side of every bus first, so the buses exist when the runtime opens them.
  const drivers::JointMapConfig joint_map = load_joint_map_config(cfg);
  std::vector<std::unique_ptr<drivers::CanBus>> far_side;
  for (const auto& b : joint_map.buses) far_side.push_back(drivers::open_bus(b.uri));

  RuntimeOptions ro;
  ro.lockstep = true;
  Runtime runtime(cfg, ro);

  ReplayRun run;
  run.produced.resize(log.ticks.size());
  run.mode_after_tick.resize(log.ticks.size(), Mode::kShutdown);
  const auto ramp_ticks = static_cast<std::int64_t>(std::llround(config.safety.shutdown_ramp_s * config.loop.rate_hz));
  std::optional<InferredStop> inferred;
  if (!options.stop_tick && !options.never_stop) inferred = infer_stop(recorded_host_frames(log), runtime.joint_map(), ramp_ticks);
  const auto stop_now = [&](std::int64_t k) {
    if (options.never_stop || run.stop_tick >= 0) return false;
    if (options.stop_tick) return k == *options.stop_tick;
    if (!inferred) return false;
    const Mode m = runtime.mode();
    const bool ramps = m == Mode::kHold || m == Mode::kActive;
    return ramps ? k == inferred->ramp_start_tick : k == inferred->disable_tick;
  };

  auto* clock = dynamic_cast<VirtualClock*>(&runtime.clock());  // lockstep: always virtual
  std::array<CanFrame, 256> rx{};
  bool running = true;
  for (std::size_t k = 0; k < log.ticks.size() && running; ++k) {
    for (const CanFrame& f : log.ticks[k].to_host) {
      if (f.error) {
        ++run.error_frames_not_fed;
        continue;
      }
      CanFrame copy = f;
      far_side.at(f.bus)->send(copy);
      ++run.frames_fed;
    }
    // Deadlines the recorded loop slept through before this iteration: the
    // virtual clock jumps past them, so the replayed schedule counts them as
    // missed (and its missed-deadline watchdog sees them) as the loop did.
    // After tick k-1 the clock stands at its deadline D; a jump of (s + 1)
    // periods makes wait_next serve D + (s + 1)·P with s deadlines skipped.
    if (log.ticks[k].skipped_periods > 0 && clock != nullptr) {
      clock->advance_ns(static_cast<std::int64_t>(log.ticks[k].skipped_periods + 1) * log.period_ns);
    }
    if (stop_now(static_cast<std::int64_t>(k))) {
      runtime.request_stop();
      run.stop_tick = static_cast<std::int64_t>(k);
    }
    running = runtime.tick();
    run.mode_after_tick[k] = runtime.mode();
    for (std::size_t b = 0; b < far_side.size(); ++b) {
      for (;;) {
        const std::size_t got = far_side[b]->receive(rx);
        for (std::size_t i = 0; i < got; ++i) {
          rx[i].bus = static_cast<std::uint8_t>(b);
          run.produced[k].push_back(rx[i]);
        }
        if (got < rx.size()) break;
      }
    }
  }
  const auto limits = runtime.model().torque_limits();
  for (Eigen::Index j = 0; j < limits.size(); ++j) run.torque_limits_Nm.push_back(limits[j]);
  run.summary = runtime.summary();
  return run;
}

std::vector<SafetyViolation> check_fault_reaction(const std::vector<FeedbackGap>& gaps,
                                                  const std::vector<Mode>& mode_after_tick) {
  std::vector<SafetyViolation> v;
  for (const FeedbackGap& g : gaps) {
    if (!g.needs_reaction || g.reaction_tick >= static_cast<std::int64_t>(mode_after_tick.size())) continue;
    bool faulted = false;
    for (std::int64_t k = g.first_tick; k <= g.reaction_tick && !faulted; ++k) {
      faulted = mode_after_tick[static_cast<std::size_t>(k)] == Mode::kFault;
    }
    // A loop already shutting down (stop asked) owes no fault.
    const bool stopping = mode_after_tick[static_cast<std::size_t>(g.reaction_tick)] == Mode::kShutdown;
    if (!faulted && !stopping) {
      v.push_back({g.reaction_tick, g.joint,
                   "replayed loop not in fault by tick " + std::to_string(g.reaction_tick) + " (feedback gap from tick " +
                       std::to_string(g.first_tick) + ", " + std::to_string(g.length_ticks) + " ticks)"});
    }
  }
  return v;
}

std::vector<drivers::LogRecord> replay_output_records(const TickedLog& log, const ReplayRun& run,
                                                      const drivers::JointMapConfig& joint_map) {
  std::vector<drivers::LogRecord> out;
  for (std::size_t k = 0; k < log.ticks.size(); ++k) {
    const std::int64_t t = log.ticks[k].start_ns;
    const auto add = [&](CanFrame f, drivers::Direction d) {
      f.timestamp_ns = t;
      out.push_back({f, joint_map.buses.at(f.bus).name, d});
    };
    for (const CanFrame& f : log.ticks[k].to_host) add(f, drivers::Direction::kRx);
    if (k < run.produced.size()) {
      for (const CanFrame& f : run.produced[k]) add(f, drivers::Direction::kTx);
    }
  }
  return out;
}

}  // namespace stiffrt::firmware_rt
