#pragma once
// Stage 1, read: drain every bus (non-blocking), decode the drives' replies
// into the joint map, update freshness, and copy this tick's measurements
// into the record. Received frames go to the CAN record (--record-can) as
// they are drained: the drain buffer holds one chunk, not the whole tick.
#include <array>
#include <cstddef>

#include "stiffrt/drivers/joint_map/joint_bus_map.hpp"
#include "stiffrt/firmware_rt/tick/robot_link.hpp"
#include "tick/tick_record.hpp"

namespace stiffrt::firmware_rt {

class CanRecorder;

inline constexpr std::size_t kRxFramesPerDrain = 256;

class ReadStage {
 public:
  ReadStage(RobotLink& link, drivers::JointBusMap& map, CanRecorder* recorder, int n) noexcept
      : link_(link), map_(map), recorder_(recorder), n_(n) {}

  void run(TickRecord& r) noexcept;

 private:
  RobotLink& link_;
  drivers::JointBusMap& map_;  // shared with act (encode) and safety (drive states)
  CanRecorder* recorder_;      // optional, not owned
  int n_;
  std::array<drivers::CanFrame, kRxFramesPerDrain> rx_{};
};

}  // namespace stiffrt::firmware_rt
