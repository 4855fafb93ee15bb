#include "stiffrt/firmware_rt/tick/robot_link.hpp"

namespace stiffrt::firmware_rt {

HardwareLink::HardwareLink(const drivers::JointMapConfig& joint_map) : buses_(drivers::BusSet::open(joint_map)) {}

std::unique_ptr<RobotLink> open_hardware_link(const RuntimeConfig& config, const drivers::JointMapConfig& joint_map,
                                              std::int64_t /*period_ns*/) {
  if (!config.simulation_yaml.empty()) {
    throw ConfigError(config.source_file +
                      ": simulation: this program links no simulated robot (stiffrt::sim_link); "
                      "remove the section to run on the joint map's buses");
  }
  return std::make_unique<HardwareLink>(joint_map);
}

}  // namespace stiffrt::firmware_rt
