#pragma once
// Fixed-size samples -> generated LCM message structs (telemetry thread only:
// the messages hold std::vector and allocate).
#include <stiffrt_lcm/cartesian_state.hpp>
#include <stiffrt_lcm/event.hpp>
#include <stiffrt_lcm/joint_state.hpp>
#include <stiffrt_lcm/timing_stats.hpp>

#include "stiffrt/firmware_rt/telemetry/telemetry_samples.hpp"

namespace stiffrt::firmware_rt::detail {

stiffrt_lcm::joint_state to_lcm(const JointStateSample& s);
stiffrt_lcm::cartesian_state to_lcm(const CartesianStateSample& s);
stiffrt_lcm::timing_stats to_lcm(const TimingSample& s);
stiffrt_lcm::event to_lcm(const EventSample& s, std::int64_t seq);

}  // namespace stiffrt::firmware_rt::detail
