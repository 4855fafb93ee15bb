#pragma once
// LCM channel names: <lcm.channel_prefix> + suffix (default prefix "STIFFRT_").
#include <string>

namespace stiffrt::firmware_rt {

struct ChannelNames {
  std::string joint_state, cartesian_state, timing, event, command;

  static ChannelNames with_prefix(const std::string& prefix) {
    return {prefix + "JOINT_STATE", prefix + "CARTESIAN_STATE", prefix + "TIMING", prefix + "EVENT",
            prefix + "COMMAND"};
  }
};

}  // namespace stiffrt::firmware_rt
