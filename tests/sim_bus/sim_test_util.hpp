#pragma once
// Helpers shared by the sim_bus tests: joint maps and configs built in code.
#include <cstdint>
#include <string>

#include "stiffrt/drivers/joint_map/joint_map_config.hpp"
#include "stiffrt/sim_bus/plant.hpp"
#include "stiffrt/sim_bus/sim_config.hpp"

namespace stiffrt::test {

// n MIT joints on one loopback bus, drive ids 1..n, wide torque ranges so
// that only the model's torque limits saturate.
inline drivers::JointMapConfig one_bus_map(int n, double torque_range_Nm = 200.0) {
  drivers::JointMapConfig m;
  m.source = "<test map>";
  m.buses.push_back({"a", "loopback:test", 1'000'000, 0});
  for (int j = 0; j < n; ++j) {
    drivers::JointConfig jc;
    jc.name = "j" + std::to_string(j + 1);
    jc.bus = "a";
    jc.drive_id = static_cast<std::uint8_t>(j + 1);
    jc.ranges.torque_min_Nm = -torque_range_Nm;
    jc.ranges.torque_max_Nm = torque_range_Nm;
    m.joints.push_back(jc);
  }
  drivers::validate(m);
  return m;
}

// No friction, no end stops, no lag: the bare rigid body.
inline sim_bus::PlantOptions bare_plant() {
  sim_bus::PlantOptions o;
  o.friction.enabled = false;
  o.end_stops.stiffness_Nm_per_rad = 0.0;
  o.end_stops.damping_Nm_s_per_rad = 0.0;
  return o;
}

}  // namespace stiffrt::test
