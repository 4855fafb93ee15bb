#pragma once
// Stage 4, act: limit, encode, send. The control torque is clamped to each
// joint's limit (a clamp is the paper's saturation: reported with the SFR
// margin the last active tick predicted, not a fault) and rate limited; a
// non-finite command repeats the previous torque and faults. The fault
// torque bypasses the limiter (it is bounded by its own rule) and becomes
// the limiter's previous output. Sent frames go to the CAN record. What act
// finds (a non-finite command, a bus down) goes to r.act_findings for the
// safety stage's close; act never calls another stage. A bus
// on which every frame failed with an I/O error (ENETDOWN: `ip link set can0
// down`, the adapter unplugged) for kBusDownTicks ticks in a row faults,
// naming the bus, instead of leaving it to the stale-feedback watchdog while
// the other buses' joints are commanded against frozen feedback.
#include <array>
#include <span>

#include "stiffrt/drivers/joint_map/joint_bus_map.hpp"
#include "stiffrt/firmware_rt/tick/robot_link.hpp"
#include "stiffrt/firmware_rt/safety/torque_limiter.hpp"
#include "reporting/run_statistics.hpp"
#include "tick/tick_record.hpp"

namespace stiffrt::firmware_rt {

class CanRecorder;

inline constexpr std::size_t kTxFramesMax = 64;
inline constexpr std::size_t kBusesTracked = 16;
inline constexpr std::uint32_t kBusDownTicks = 2;
static_assert(TickFindings::kCapacity >= 1 + kBusesTracked, "act reports a non-finite torque and every bus down");

class ActStage {
 public:
  ActStage(RobotLink& link, drivers::JointBusMap& map, CanRecorder* recorder, TorqueLimiter limiter,
           const RunStatistics& statistics, EventRing& events, int n) noexcept;

  void run(TickRecord& r) noexcept;

  // The torque in effect on the drives (n entries; zero outside motor mode).
  std::span<const double> last_sent_Nm() const noexcept {
    return {tau_sent_Nm_.data(), static_cast<std::size_t>(n_)};
  }

 private:
  std::size_t limit_and_encode(TickRecord& r) noexcept;
  void warn_saturation_onset(const TickRecord& r, std::uint32_t onset) noexcept;
  void check_bus_failures(TickRecord& r) noexcept;

  RobotLink& link_;
  drivers::JointBusMap& map_;
  CanRecorder* recorder_;  // optional, not owned
  TorqueLimiter limiter_;
  const RunStatistics& statistics_;  // the predicted margin a saturation is reported with
  EventRing& events_;
  std::array<double, kMaxJoints> tau_sent_Nm_{};
  std::uint32_t saturated_mask_ = 0;  // joints clamped at their limit on the last limited tick
  std::array<drivers::CanFrame, kTxFramesMax> tx_{};
  std::array<std::uint64_t, kBusesTracked> io_errors_seen_{};   // per bus, after the last send
  std::array<std::uint64_t, kBusesTracked> frames_out_seen_{};
  std::array<std::uint32_t, kBusesTracked> failed_ticks_{};     // consecutive ticks all sends failed
  int n_;
};

}  // namespace stiffrt::firmware_rt
