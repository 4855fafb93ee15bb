#pragma once
// Persistence of implausible feedback (docs/hostile-inputs.md, "The bus").
// The joint map counts, per reply, a position change the reported velocity
// does not allow and a reply beyond one per tick (JointBusMap). One such
// reply is a glitch: a corrupted frame makes two jumps (out and back). The
// window remembers, per joint, which of the last `window` ticks had one; when
// `fault_ticks` of them did, the feedback is not to be trusted and the safety
// stage faults. Fixed size (a 64-bit history per joint), no heap.
#include <array>
#include <bit>
#include <cstdint>

#include "stiffrt/drivers/joint_map/joint_bus_map.hpp"
#include "stiffrt/firmware_rt/telemetry/telemetry_samples.hpp"

namespace stiffrt::firmware_rt {

class PlausibilityWindow {
 public:
  // window in [1, 64] ticks (the config reader checks it; a value from code
  // is clamped); fault_ticks 0 = count only, never fault.
  PlausibilityWindow(int window_ticks, int fault_ticks) noexcept
      : window_(window_ticks < 1 ? 1 : (window_ticks > 64 ? 64 : window_ticks)), fault_ticks_(fault_ticks) {
    mask_ = window_ == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << window_) - 1;
  }

  // After the read stage: shift in this tick's verdict of each joint.
  void update(const drivers::JointBusMap& map, std::uint64_t tick, int n) noexcept {
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      history_[k] = ((history_[k] << 1) | (map.implausible_at(k, tick) ? 1u : 0u)) & mask_;
    }
  }
  // The first joint (0-based) whose window holds fault_ticks flagged ticks, or -1.
  int persistent_joint(int n) const noexcept {
    if (fault_ticks_ <= 0) return -1;
    for (int i = 0; i < n; ++i) {
      if (flagged(i) >= fault_ticks_) return i;
    }
    return -1;
  }
  int flagged(int joint) const noexcept { return std::popcount(history_[static_cast<std::size_t>(joint)]); }
  int window() const noexcept { return window_; }
  int fault_ticks() const noexcept { return fault_ticks_; }

 private:
  std::array<std::uint64_t, kMaxJoints> history_{};
  int window_;
  int fault_ticks_;
  std::uint64_t mask_ = 0;
};

}  // namespace stiffrt::firmware_rt
