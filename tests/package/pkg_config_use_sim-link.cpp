// Links stiffrt-sim-link through pkg-config: the installed 4-link demo config
// (argv[1]) gives a simulated robot link, and one on_tick() advances its
// simulator by one tick.
#include <string>

#include "stiffrt/drivers/joint_map/joint_map_config.hpp"
#include "stiffrt/firmware_rt/configuration/runtime_config.hpp"
#include "stiffrt/sim_link/simulated_link.hpp"

int main(int argc, char** argv) {
  if (argc < 2) return 1;
  using namespace stiffrt;
  const firmware_rt::RuntimeConfig config = firmware_rt::load_runtime_config(argv[1]);
  const drivers::JointMapConfig map = drivers::load_joint_map(config.joint_bus_map_path);
  auto link = sim_link::make_robot_link(config, map, config.loop.period_ns());
  sim_bus::Simulator* sim = sim_link::simulator_of(*link);
  if (!link->simulated() || sim == nullptr) return 1;
  const auto before = sim->tick();
  link->on_tick();
  return sim->tick() == before + 1 ? 0 : 1;
}
