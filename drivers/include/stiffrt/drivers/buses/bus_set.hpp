#pragma once
// The buses of one joint map, indexed like JointMapConfig::buses, so the loop
// sends a tick's frames (routed by CanFrame::bus) and drains every bus with
// one call each. Opened at start-up; send/receive never allocate.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "stiffrt/drivers/buses/bus_error.hpp"
#include "stiffrt/drivers/buses/can_bus.hpp"
#include "stiffrt/drivers/joint_map/joint_map_config.hpp"

namespace stiffrt::drivers {

class BusSet {
 public:
  // Opens every bus of the config by its URI and sets its bus index. Throws
  // BusOpenError naming the config file, the bus and the cause.
  static BusSet open(const JointMapConfig& config);
  explicit BusSet(std::vector<std::unique_ptr<CanBus>> buses);

  std::size_t size() const noexcept { return buses_.size(); }
  CanBus& bus(std::size_t index) noexcept { return *buses_[index]; }
  const CanBus& bus(std::size_t index) const noexcept { return *buses_[index]; }

  // Sends each frame on buses[frame.bus]; returns how many were accepted.
  // A frame naming no bus is counted in misrouted().
  std::size_t send(std::span<const CanFrame> frames) noexcept;
  // Drains the buses into out: each bus first gets an equal share of out, then
  // the rest goes to whoever still has frames. Returns the number written.
  std::size_t receive(std::span<CanFrame> out) noexcept;
  std::uint64_t misrouted() const noexcept { return misrouted_; }

 private:
  std::vector<std::unique_ptr<CanBus>> buses_;
  std::uint64_t misrouted_ = 0;
};

}  // namespace stiffrt::drivers
