#pragma once
// What the loop talks to: the buses the read stage drains and the act stage
// sends on, and a hook at the end of every tick. The runtime library knows
// only this interface and its hardware implementation; the in-process
// simulated robot is an adapter in its own target (stiffrt::sim_link,
// firmware_rt/sim_link/) that the `stiffrt` executable and the tests link.
#include <cstdint>
#include <functional>
#include <memory>

#include "stiffrt/drivers/buses/bus_set.hpp"
#include "stiffrt/drivers/joint_map/joint_map_config.hpp"
#include "stiffrt/firmware_rt/configuration/runtime_config.hpp"

namespace stiffrt::firmware_rt {

class RobotLink {
 public:
  virtual ~RobotLink() = default;
  // The joint map's buses, in its order. noexcept, no heap.
  virtual drivers::BusSet& buses() noexcept = 0;
  // End of a control tick (after the frames went out). RT-safe: no heap,
  // no locks, no blocking.
  virtual void on_tick() noexcept = 0;
  // Whether a simulated robot stands on the far side (the run summary says so).
  virtual bool simulated() const noexcept = 0;
};

// Every bus of the joint map opened by its URI (socketcan, udp, loopback).
class HardwareLink final : public RobotLink {
 public:
  // Throws drivers::BusOpenError (a bus that cannot be opened).
  explicit HardwareLink(const drivers::JointMapConfig& joint_map);
  drivers::BusSet& buses() noexcept override { return buses_; }
  void on_tick() noexcept override {}
  bool simulated() const noexcept override { return false; }

 private:
  drivers::BusSet buses_;
};

// How Runtime builds its link at start-up (may throw, naming file and key).
using RobotLinkFactory = std::function<std::unique_ptr<RobotLink>(
    const RuntimeConfig& config, const drivers::JointMapConfig& joint_map, std::int64_t period_ns)>;

// The factory of a program without a simulator: HardwareLink. A config with
// a `simulation` section is refused (ConfigError) rather than run on the
// URIs it names.
std::unique_ptr<RobotLink> open_hardware_link(const RuntimeConfig& config, const drivers::JointMapConfig& joint_map,
                                              std::int64_t period_ns);

}  // namespace stiffrt::firmware_rt
