#include "stiffrt/sim_link/simulated_link.hpp"

#include <cmath>
#include <filesystem>
#include <string>

#include "stiffrt/sim_bus/sim_config.hpp"

namespace stiffrt::sim_link {

using firmware_rt::ConfigError;

SimulatedLink::SimulatedLink(const firmware_rt::RuntimeConfig& config, const drivers::JointMapConfig& joint_map,
                             std::int64_t period_ns) {
  const std::string base_dir = std::filesystem::path(config.source_file).parent_path().string();
  const std::string source = config.source_file + " (simulation)";
  sim_bus::SimConfig sim_config;
  try {
    sim_config = sim_bus::parse_sim_config(config.simulation_yaml, source, base_dir.empty() ? "." : base_dir);
    sim_ = sim_bus::make_simulator(sim_config);
  } catch (const std::exception& e) {
    throw ConfigError(std::string(e.what()));
  }
  const double loop_rate = 1e9 / static_cast<double>(period_ns);
  if (std::abs(sim_config.rate_hz - loop_rate) > 1e-6 * loop_rate) {
    throw ConfigError(config.source_file + ": simulation.rate_hz: got " + std::to_string(sim_config.rate_hz) +
                      "; expected the loop rate loop.rate_hz = " + std::to_string(loop_rate) +
                      " (the simulator advances once per control tick)");
  }
  if (sim_->joint_map().buses.size() != joint_map.buses.size() ||
      sim_->joint_map().joints.size() != joint_map.joints.size()) {
    throw ConfigError(config.source_file + ": simulation.joint_map: " + std::to_string(sim_->joint_map().joints.size()) +
                      " joints on " + std::to_string(sim_->joint_map().buses.size()) +
                      " buses; expected the runtime's joint map (" + std::to_string(joint_map.joints.size()) +
                      " joints on " + std::to_string(joint_map.buses.size()) + " buses)");
  }
  drivers::LoopbackOptions options;
  options.tick_period_ns = period_ns;
  std::vector<std::unique_ptr<drivers::CanBus>> host_nodes;
  std::vector<drivers::CanBus*> sim_side;
  for (std::size_t b = 0; b < joint_map.buses.size(); ++b) {
    // A private network per bus (not the process-wide `loopback:NAME` ones),
    // so two runtimes in one process (tests) never share a bus.
    auto net = drivers::LoopbackNetwork::create("sim-" + joint_map.buses[b].name, options);
    host_nodes.push_back(net->open_node());
    sim_nodes_.push_back(net->open_node());
    sim_nodes_.back()->set_bus_index(static_cast<std::uint8_t>(b));
    sim_side.push_back(sim_nodes_.back().get());
    networks_.push_back(std::move(net));
  }
  for (std::size_t b = 0; b < host_nodes.size(); ++b) host_nodes[b]->set_bus_index(static_cast<std::uint8_t>(b));
  buses_ = std::make_unique<drivers::BusSet>(std::move(host_nodes));
  sim_->attach(sim_side);
}

SimulatedLink::~SimulatedLink() {
  // The simulator holds raw pointers to the sim-side nodes: it goes first.
  sim_.reset();
  buses_.reset();
  sim_nodes_.clear();
}

void SimulatedLink::on_tick() noexcept {
  sim_->on_tick();
  for (auto& net : networks_) net->advance_tick();
}

std::unique_ptr<firmware_rt::RobotLink> make_robot_link(const firmware_rt::RuntimeConfig& config,
                                                        const drivers::JointMapConfig& joint_map,
                                                        std::int64_t period_ns) {
  if (config.simulation_yaml.empty()) return std::make_unique<firmware_rt::HardwareLink>(joint_map);
  return std::make_unique<SimulatedLink>(config, joint_map, period_ns);
}

sim_bus::Simulator* simulator_of(firmware_rt::RobotLink& link) noexcept {
  auto* sim = dynamic_cast<SimulatedLink*>(&link);
  return sim != nullptr ? &sim->simulator() : nullptr;
}

}  // namespace stiffrt::sim_link
