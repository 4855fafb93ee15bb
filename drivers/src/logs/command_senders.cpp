#include "stiffrt/drivers/logs/command_senders.hpp"

#include <algorithm>
#include <array>

namespace stiffrt::drivers {

CommandIds::CommandIds(const JointBusMap& map) {
  std::array<CanFrame, 16> frames{};
  // An id several drives use (CANopen NMT: 0x000 for every node) names none.
  const auto add = [&](std::size_t bus, const CanFrame& f, std::optional<std::size_t> joint) {
    const auto it = std::find_if(ids_.begin(), ids_.end(), [&](const Id& i) {
      return i.bus == bus && i.extended == f.extended && i.id == f.id;
    });
    if (it == ids_.end()) {
      ids_.push_back({bus, f.extended, f.id, joint});
    } else if (it->joint != joint) {
      it->joint.reset();
    }
  };
  for (std::size_t j = 0; j < map.joint_count(); ++j) {
    const MotorProtocol& p = map.protocol(j);
    const std::size_t bus = map.config().joints[j].bus_index;
    CanFrame torque{};
    (void)p.encode_torque(0.0, torque);  // zero is always encodable; only the id matters
    add(bus, torque, j);
    const std::size_t enable = p.enable_frames(frames, nullptr, 0);
    for (std::size_t k = 0; k < enable && k < frames.size(); ++k) add(bus, frames[k], j);
    const std::size_t disable = p.disable_frames(frames);
    for (std::size_t k = 0; k < disable && k < frames.size(); ++k) add(bus, frames[k], j);
    const std::size_t zero = p.set_zero_frames(frames);
    for (std::size_t k = 0; k < zero && k < frames.size(); ++k) add(bus, frames[k], j);
  }
  for (std::size_t j = 0; j < map.joint_count(); ++j) {
    const std::size_t count = map.protocol(j).bus_frames(frames);
    for (std::size_t k = 0; k < count && k < frames.size(); ++k) add(map.config().joints[j].bus_index, frames[k], std::nullopt);
  }
}

std::optional<std::size_t> CommandIds::joint_of(std::size_t bus, const CanFrame& f) const {
  for (const Id& i : ids_) {
    if (i.bus == bus && i.extended == f.extended && i.id == f.id) return i.joint;
  }
  return std::nullopt;
}

bool CommandIds::is_command(std::size_t bus, const CanFrame& f) const {
  if (f.error) return false;
  return std::any_of(ids_.begin(), ids_.end(),
                     [&](const Id& i) { return i.bus == bus && i.extended == f.extended && i.id == f.id; });
}

namespace {

bool is_feedback(std::size_t bus, const CanFrame& f, const JointBusMap& map) {
  for (std::size_t j = 0; j < map.joint_count(); ++j) {
    if (map.config().joints[j].bus_index == bus && map.protocol(j).claim(f).is_feedback) return true;
  }
  return false;
}

}  // namespace

std::vector<SecondSenderCommand> second_sender_commands(std::span<const LogRecord> records,
                                                        std::span<const std::optional<std::size_t>> bus_of_record,
                                                        const JointBusMap& map, const CommandIds& ids) {
  std::vector<SecondSenderCommand> out;
  // A command frame: on a command id and not a reply some protocol claims
  // (replies are read first, as the loop reads them).
  const auto command_bus = [&](std::size_t i) -> std::optional<std::size_t> {
    const auto& bus = bus_of_record[i];
    if (!bus || records[i].frame.error) return std::nullopt;
    if (is_feedback(*bus, records[i].frame, map) || !ids.is_command(*bus, records[i].frame)) return std::nullopt;
    return bus;
  };
  bool host_marks_its_commands = false;
  for (std::size_t i = 0; i < records.size() && i < bus_of_record.size(); ++i) {
    if (records[i].direction == Direction::kTx && command_bus(i)) {
      host_marks_its_commands = true;
      break;
    }
  }
  if (!host_marks_its_commands) return out;
  for (std::size_t i = 0; i < records.size() && i < bus_of_record.size(); ++i) {
    if (records[i].direction != Direction::kRx) continue;
    const auto bus = command_bus(i);
    if (!bus) continue;
    SecondSenderCommand c;
    c.record = i;
    const auto joint = ids.joint_of(*bus, records[i].frame);
    c.per_bus_frame = !joint.has_value();
    if (joint) {
      c.joint = *joint;
    } else {
      for (std::size_t j = 0; j < map.joint_count(); ++j) {
        if (map.config().joints[j].bus_index == *bus) {
          c.joint = j;
          break;
        }
      }
    }
    out.push_back(c);
  }
  return out;
}

}  // namespace stiffrt::drivers
