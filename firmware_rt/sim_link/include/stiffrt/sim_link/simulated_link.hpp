#pragma once
// stiffrt::sim_link — the in-process simulated robot behind the runtime's
// RobotLink seam. Each bus of the joint map becomes a private in-process
// loopback bus shared with a sim_bus::Simulator built from the config's
// `simulation` section; the bus URIs are not opened. on_tick() advances the
// simulator once per control tick, so in lockstep a run is reproducible and
// goes as fast as the CPU allows.
//
// Its own target so that the runtime library (stiffrt::firmware_rt_lib)
// never links the simulator: the `stiffrt` executable and the tests link
// this one and hand robot_link_factory() to the Runtime.
#include <memory>
#include <vector>

#include "stiffrt/drivers/buses/loopback_bus.hpp"
#include "stiffrt/firmware_rt/tick/robot_link.hpp"
#include "stiffrt/sim_bus/simulator.hpp"

namespace stiffrt::sim_link {

class SimulatedLink final : public firmware_rt::RobotLink {
 public:
  // Throws firmware_rt::ConfigError (the simulation section, a rate or
  // joint-count mismatch with the runtime's loop and joint map).
  SimulatedLink(const firmware_rt::RuntimeConfig& config, const drivers::JointMapConfig& joint_map,
                std::int64_t period_ns);
  ~SimulatedLink() override;
  SimulatedLink(const SimulatedLink&) = delete;
  SimulatedLink& operator=(const SimulatedLink&) = delete;

  drivers::BusSet& buses() noexcept override { return *buses_; }
  // The simulated robot handles this tick's frames and integrates one
  // period; the loopback buses move on one tick. noexcept, no heap.
  void on_tick() noexcept override;
  bool simulated() const noexcept override { return true; }

  // Tests read its ground truth and change its environment and faults between ticks.
  sim_bus::Simulator& simulator() noexcept { return *sim_; }
  const sim_bus::Simulator& simulator() const noexcept { return *sim_; }
  // The in-process bus behind joint-map bus `index`: tests set its faults
  // (duplicated frames) or attach a third node (forged replies).
  drivers::LoopbackNetwork& network(std::size_t index) noexcept { return *networks_[index]; }

 private:
  std::vector<std::shared_ptr<drivers::LoopbackNetwork>> networks_;
  std::vector<std::unique_ptr<drivers::LoopbackBus>> sim_nodes_;
  std::unique_ptr<sim_bus::Simulator> sim_;
  std::unique_ptr<drivers::BusSet> buses_;
};

// SimulatedLink when the config has a `simulation` section, else the
// hardware buses (firmware_rt::HardwareLink).
std::unique_ptr<firmware_rt::RobotLink> make_robot_link(const firmware_rt::RuntimeConfig& config,
                                                        const drivers::JointMapConfig& joint_map,
                                                        std::int64_t period_ns);
inline firmware_rt::RobotLinkFactory robot_link_factory() { return &make_robot_link; }

// The simulator behind a link, or null when the link is not simulated.
sim_bus::Simulator* simulator_of(firmware_rt::RobotLink& link) noexcept;

}  // namespace stiffrt::sim_link
