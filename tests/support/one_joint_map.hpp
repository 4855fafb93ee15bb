// The smallest joint map a test can drive: one MIT joint "j1" (drive id 1)
// on one loopback bus "a" at 1 Mbit/s, validated as a user's map would be.
// Tests that need more (an 8-byte reply, a temperature limit) change the
// joint before building the map. Header-only: a test that includes it links
// stiffrt::drivers itself.
#pragma once
#include <string>

#include "stiffrt/drivers/joint_map/joint_bus_map.hpp"
#include "stiffrt/drivers/joint_map/joint_map_config.hpp"

namespace stiffrt::test_support {

inline drivers::JointConfig one_mit_joint() {
  drivers::JointConfig j;
  j.name = "j1";
  j.bus = "a";
  j.drive_id = 1;
  return j;
}

// `loopback_name` keeps the loopback buses of different tests apart.
inline drivers::JointMapConfig one_joint_map_config(const std::string& loopback_name,
                                                    const drivers::JointConfig& joint = one_mit_joint()) {
  drivers::JointMapConfig c;
  c.buses.push_back({"a", "loopback:" + loopback_name, 1'000'000, 0});
  c.joints.push_back(joint);
  drivers::validate(c);
  return c;
}

}  // namespace stiffrt::test_support
