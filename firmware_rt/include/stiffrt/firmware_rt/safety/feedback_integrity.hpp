#pragma once
// One sum of the input-integrity counters (FeedbackIntegrity) over a run's
// buses and joints, for the timing_stats messages (RT thread, every
// lcm.timing_period_ticks) and the summary (after the loop). noexcept, no
// heap: a few additions per bus and joint.
#include "stiffrt/drivers/buses/bus_set.hpp"
#include "stiffrt/drivers/joint_map/joint_bus_map.hpp"
#include "stiffrt/firmware_rt/telemetry/telemetry_samples.hpp"

namespace stiffrt::firmware_rt {

FeedbackIntegrity feedback_integrity(const drivers::JointBusMap& map, const drivers::BusSet& buses) noexcept;

}  // namespace stiffrt::firmware_rt
