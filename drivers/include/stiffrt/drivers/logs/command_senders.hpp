#pragma once
// Who sent a command frame in a recorded CAN session. A frame on a drive's
// command id is a command whoever sent it: the drive obeys it. `candump -x`
// on the robot PC marks what this host sent T and what it received R, so a
// command marked R, in a log whose own commands are marked T, came from a
// second sender on the bus (another node, or a frame injected into the
// record). `stiffrt replay` checks such frames as commands and fails on
// them; `stiffrt-can decode` reports them. A log with every command marked R
// (captured on another node) or unmarked (plain candump -l) cannot tell
// senders apart.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "stiffrt/drivers/logs/candump_log.hpp"
#include "stiffrt/drivers/joint_map/joint_bus_map.hpp"

namespace stiffrt::drivers {

// Every id the map's protocols send toward a drive (torque, enable, disable,
// set-zero, per-bus frames such as CiA 402 SYNC), per bus.
class CommandIds {
 public:
  explicit CommandIds(const JointBusMap& map);
  // The joint whose drive a frame on `bus` addresses with a command id;
  // nullopt for a per-bus frame (SYNC) or an id no drive listens to.
  std::optional<std::size_t> joint_of(std::size_t bus, const CanFrame& frame) const;
  bool is_command(std::size_t bus, const CanFrame& frame) const;

 private:
  struct Id {
    std::size_t bus;
    bool extended;
    std::uint32_t id;
    std::optional<std::size_t> joint;  // nullopt: a per-bus frame
  };
  std::vector<Id> ids_;
};

struct SecondSenderCommand {
  std::size_t record = 0;  // index into the records
  std::size_t joint = 0;   // 0-based; the bus frames' joint is the bus's first
  bool per_bus_frame = false;
};

// The command frames marked R in a log that marks its own commands T.
// bus_of_record[i]: the map's bus of records[i] (nullopt: not on the map).
std::vector<SecondSenderCommand> second_sender_commands(std::span<const LogRecord> records,
                                                        std::span<const std::optional<std::size_t>> bus_of_record,
                                                        const JointBusMap& map, const CommandIds& ids);

}  // namespace stiffrt::drivers
