#pragma once
// What the loop talks to: the buses of the joint map, and — when the config
// has a `simulation` section — the simulated robot on the far side of them.
//
//  hardware:  every bus is opened by its URI (socketcan, udp, loopback).
//  simulated: the URIs are not opened; each bus of the joint map becomes an
//             in-process loopback bus shared with a sim_bus::Simulator built
//             from the `simulation` section. The loop advances it once per
//             tick (after_tick), so in lockstep a run is reproducible and
//             goes as fast as the CPU allows.
#include <memory>
#include <vector>

#include "stiffrt/drivers/bus_set.hpp"
#include "stiffrt/drivers/joint_map_config.hpp"
#include "stiffrt/drivers/loopback_bus.hpp"
#include "stiffrt/firmware_rt/runtime_config.hpp"
#include "stiffrt/sim_bus/simulator.hpp"

namespace stiffrt::firmware_rt {

class RobotLink {
 public:
  // Start-up. Throws ConfigError (simulation section, a rate or joint-count
  // mismatch) or drivers::BusOpenError (a bus that cannot be opened).
  RobotLink(const RuntimeConfig& config, const drivers::JointMapConfig& joint_map, std::int64_t period_ns);
  ~RobotLink();
  RobotLink(const RobotLink&) = delete;
  RobotLink& operator=(const RobotLink&) = delete;

  drivers::BusSet& buses() noexcept { return *buses_; }
  // The simulated robot (null on hardware). Tests read its ground truth and
  // change its environment and faults between ticks.
  sim_bus::Simulator* simulator() noexcept { return sim_.get(); }
  const sim_bus::Simulator* simulator() const noexcept { return sim_.get(); }
  bool simulated() const noexcept { return sim_ != nullptr; }

  // End of a control tick: the simulated robot handles this tick's frames
  // and integrates one period; the loopback buses move on one tick. Nothing
  // on hardware. noexcept, no heap.
  void after_tick() noexcept;

 private:
  std::vector<std::shared_ptr<drivers::LoopbackNetwork>> networks_;
  std::vector<std::unique_ptr<drivers::LoopbackBus>> sim_nodes_;
  std::unique_ptr<sim_bus::Simulator> sim_;
  std::unique_ptr<drivers::BusSet> buses_;
};

}  // namespace stiffrt::firmware_rt
