#pragma once
// An in-process CAN bus: several nodes (the controller, a simulated robot, a
// logger) on one named bus. Every frame a node sends reaches every other node,
// never itself, as on a real bus. Capacities are fixed when the network and
// its nodes are made; send/receive/advance_tick never allocate.
//
// Deterministic: time moves only when the owner calls advance_tick(), and the
// fault injector draws from its own seeded generator. Single-threaded by
// design (lockstep simulation); use the udp bus between threads or processes.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "stiffrt/drivers/buses/can_bus.hpp"

namespace stiffrt::drivers {

// Faults applied to every sent frame, each drawn independently per frame.
struct LoopbackFaults {
  double drop_probability = 0.0;       // frame vanishes for every receiver
  double duplicate_probability = 0.0;  // every receiver gets it twice
  double corrupt_probability = 0.0;    // one data byte is XOR-ed with a non-zero value
  double delay_probability = 0.0;      // frame is held back delay_ticks ticks
  std::uint32_t delay_ticks = 0;
  std::uint64_t seed = 1;
};

struct LoopbackFaultStats {
  std::uint64_t dropped = 0;
  std::uint64_t duplicated = 0;
  std::uint64_t corrupted = 0;
  std::uint64_t delayed = 0;
  std::uint64_t delay_queue_full = 0;  // delayed frames lost because the delay queue was full
};

struct LoopbackOptions {
  std::size_t rx_capacity = 1024;       // frames each node can hold unread
  std::size_t max_nodes = 8;
  std::size_t delay_capacity = 1024;    // frames held back by the delay fault at once
  std::int64_t tick_period_ns = 1'000'000;  // virtual time stamped on received frames
};

class LoopbackBus;

class LoopbackNetwork : public std::enable_shared_from_this<LoopbackNetwork> {
 public:
  static std::shared_ptr<LoopbackNetwork> create(std::string name, LoopbackOptions options = {});

  // A new node on this bus (start-up only: allocates its receive ring).
  // Throws std::runtime_error when max_nodes nodes are already attached.
  std::unique_ptr<LoopbackBus> open_node();

  void set_faults(const LoopbackFaults& faults) noexcept;
  // Put a frame on the bus from no node, e.g. a controller error frame
  // (error = true, CAN_ERR_* class in id) to test reactions to bus-off or
  // error-passive: every node receives it and folds it into its statistics.
  void inject(const CanFrame& frame) noexcept;
  // Move virtual time on by one tick and deliver the delayed frames now due.
  void advance_tick() noexcept;
  std::uint64_t tick() const noexcept { return tick_; }
  const LoopbackFaultStats& fault_stats() const noexcept { return fault_stats_; }
  const std::string& name() const noexcept { return name_; }
  std::size_t node_count() const noexcept;

  // Called by LoopbackBus; not for users.
  void transmit(const LoopbackBus* from, const CanFrame& frame) noexcept;
  void detach(const LoopbackBus* node) noexcept;

 private:
  LoopbackNetwork(std::string name, LoopbackOptions options);
  void deliver(const LoopbackBus* from, const CanFrame& frame) noexcept;
  double uniform() noexcept;

  struct Delayed {
    CanFrame frame;
    const LoopbackBus* from = nullptr;
    std::uint64_t due_tick = 0;
  };

  std::string name_;
  LoopbackOptions options_;
  std::vector<LoopbackBus*> nodes_;  // reserved to max_nodes; nullptr = free slot
  std::vector<Delayed> delayed_;     // reserved to delay_capacity
  LoopbackFaults faults_;
  LoopbackFaultStats fault_stats_;
  std::uint64_t rng_state_ = 1;
  std::uint64_t tick_ = 0;
};

// The process-wide named loopback buses behind `loopback:NAME` URIs: the same
// name gives the same network while any node or holder keeps it alive; the
// options apply when a name is first used. Start-up only (takes a lock, may
// allocate).
std::shared_ptr<LoopbackNetwork> loopback_network(std::string_view name,
                                                  LoopbackOptions options = {});

class LoopbackBus final : public CanBus {
 public:
  ~LoopbackBus() override;

  SendStatus send(const CanFrame& frame) noexcept override;
  std::size_t receive(std::span<CanFrame> out) noexcept override;
  const BusStats& stats() const noexcept override { return stats_; }
  bool fd_enabled() const noexcept override { return true; }
  std::string_view name() const noexcept override { return name_; }
  LoopbackNetwork& network() noexcept { return *network_; }

  // Called by LoopbackNetwork.
  void push(const CanFrame& frame) noexcept;

 private:
  friend class LoopbackNetwork;
  LoopbackBus(std::shared_ptr<LoopbackNetwork> network, std::size_t capacity);

  std::shared_ptr<LoopbackNetwork> network_;
  std::string name_;
  std::vector<CanFrame> ring_;  // fixed capacity, allocated at open
  std::size_t head_ = 0;        // next frame to read
  std::size_t count_ = 0;
  BusStats stats_;
};

}  // namespace stiffrt::drivers
