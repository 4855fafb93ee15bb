// Links stiffrt-sim-bus through pkg-config: an unknown key in a simulator
// config is an error that names it.
#include <stdexcept>
#include <string>

#include "stiffrt/sim_bus/sim_config.hpp"

int main() {
  try {
    stiffrt::sim_bus::parse_sim_config("no_such_key: 1\n", "pkg.yaml");
  } catch (const std::exception& e) {
    return std::string(e.what()).find("no_such_key") != std::string::npos ? 0 : 1;
  }
  return 1;
}
