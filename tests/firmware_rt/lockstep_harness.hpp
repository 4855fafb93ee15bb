#pragma once
// A Runtime in lockstep against its in-process simulated robot, for the
// closed-loop tests: tick it, read the simulator's ground truth, change the
// simulated environment and faults between ticks, record every frame.
// Expected values in those tests come from the model (core) or from the
// recorded bus log, never from what the runtime reports about itself.
#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "stiffrt/firmware_rt/reporting/can_recorder.hpp"
#include "stiffrt/firmware_rt/tick/robot_link.hpp"
#include "stiffrt/firmware_rt/tick/runtime.hpp"
#include "stiffrt/firmware_rt/configuration/runtime_config.hpp"
#include "stiffrt/sim_bus/simulator.hpp"
#include "stiffrt/sim_link/simulated_link.hpp"

namespace stiffrt::firmware_rt::test {

inline std::string ready_config(const std::string& name) { return std::string(STIFFRT_CONFIG_DIR) + "/" + name; }

class LockstepRun {
 public:
  // record_can: write every frame both ways to a candump log under the
  // test's temp dir (log_path()).
  explicit LockstepRun(const RuntimeConfig& config, bool record_can = false, const std::string& tag = "run") {
    RuntimeOptions options;
    options.lockstep = true;
    options.make_link = sim_link::robot_link_factory();
    if (record_can) {
      log_path_ = ::testing::TempDir() + "stiffrt_" + tag + ".log";
      std::vector<std::string> names;
      for (const auto& bus : load_joint_map_config(config).buses) names.push_back(bus.name);
      recorder_ = std::make_unique<CanRecorder>(log_path_, names);
      options.recorder = recorder_.get();
    }
    runtime_ = std::make_unique<Runtime>(config, options);
  }
  ~LockstepRun() { finish_log(); }

  Runtime& runtime() { return *runtime_; }
  sim_bus::Simulator& sim() { return *sim_link::simulator_of(runtime_->link()); }
  const sim_bus::GroundTruth& truth() { return sim().truth(); }
  Mode mode() const { return runtime_->mode(); }
  std::uint64_t ticks() const { return runtime_->ticks(); }

  // One tick; the recorder is drained on this thread (lockstep runs far
  // faster than real time, its writer thread would fall behind).
  bool tick() {
    const bool more = runtime_->tick();
    if (recorder_) recorder_->drain_once();
    return more;
  }
  // Ticks until pred() holds (checked after each tick) or max_ticks ran.
  template <class Pred>
  bool tick_until(Pred pred, std::uint64_t max_ticks) {
    for (std::uint64_t i = 0; i < max_ticks; ++i) {
      if (!tick()) return pred();
      if (pred()) return true;
    }
    return false;
  }
  void run_ticks(std::uint64_t n) {
    for (std::uint64_t i = 0; i < n; ++i) tick();
  }
  // Stop the run (ramp down, drives disabled) and flush the log.
  void stop() {
    runtime_->request_stop();
    for (int i = 0; i < 100000 && tick(); ++i) {
    }
    finish_log();
  }
  const std::string& log_path() const { return log_path_; }
  std::uint64_t frames_dropped() const { return recorder_ ? recorder_->dropped() : 0; }

 private:
  void finish_log() {
    if (recorder_) recorder_->drain_once();
  }

  std::string log_path_;
  std::unique_ptr<CanRecorder> recorder_;
  std::unique_ptr<Runtime> runtime_;
};

}  // namespace stiffrt::firmware_rt::test
