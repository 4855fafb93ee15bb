#pragma once
// The run statistics behind the summary (RunSummary), updated once per tick
// by the observe stage from the tick's record: σ and the SFR margin at the
// start and end of the active phase, the largest deviation, the poses at
// activation and before the stop, and each joint's saturations.
#include <array>
#include <cstdint>

#include "stiffrt/firmware_rt/reporting/run_summary.hpp"
#include "tick/tick_record.hpp"

namespace stiffrt::firmware_rt {

// The initial margin is the first one with a displacement x − x0 of at
// least this (before the push the displacement has no meaningful direction).
inline constexpr double kMarginDisplacement_m = 1e-3;
// ... and, when the disturbance direction is known, within ~30° of it:
// cos 30° to three digits.
inline constexpr double kAlongPushCosine = 0.866;

class RunStatistics {
 public:
  explicit RunStatistics(int n) noexcept : n_(n) { sat_first_tick_.fill(-1); }

  // After the tick's torque went out. noexcept, no heap.
  void on_tick(const TickRecord& r) noexcept;

  // The SFR margin (m) and its first saturating joint (1-based) predicted by
  // the latest active tick, and its σ (m).
  double last_margin_m() const noexcept { return last_margin_m_; }
  int last_margin_joint() const noexcept { return last_margin_joint_; }
  double last_sigma_m() const noexcept { return last_sigma_m_; }
  std::uint64_t saturated_ticks() const noexcept { return saturated_ticks_; }
  // Active ticks on which eq. (3) was re-anchored to the direct law (its
  // increment had drifted more than controller.reanchor_bound_Nm from it).
  std::uint64_t reanchors() const noexcept { return reanchors_; }

  // The statistics' part of the summary (allocates; after the loop).
  void fill(RunSummary& s) const;

 private:
  void note_saturation(const TickRecord& r) noexcept;
  void note_active(const TickRecord& r, const core::ControllerOutput& out) noexcept;

  int n_;
  bool was_active_ = false;
  std::uint64_t active_ticks_ = 0;
  bool have_sigma_initial_ = false;
  bool have_margin_initial_ = false;
  double sigma_initial_m_ = 0.0, sigma_final_m_ = 0.0;
  double margin_initial_m_ = 0.0, margin_final_m_ = 0.0;
  double ee_error_max_m_ = 0.0;
  std::array<double, kMaxJoints> q_initial_rad_{}, q_final_rad_{};
  std::array<std::uint64_t, kMaxJoints> sat_ticks_{};
  std::array<std::int64_t, kMaxJoints> sat_first_tick_{};
  std::array<double, kMaxJoints> sat_predicted_margin_m_{};
  std::array<int, kMaxJoints> sat_predicted_joint_{};
  std::uint64_t saturated_ticks_ = 0;
  double last_margin_m_ = 0.0;
  int last_margin_joint_ = 0;
  double last_sigma_m_ = 0.0;
  std::uint64_t reanchors_ = 0;
  double incremental_difference_max_Nm_ = 0.0;  // max ‖τc,eq.(3) − Jᵀ Kc e‖∞ over active ticks
};

}  // namespace stiffrt::firmware_rt
