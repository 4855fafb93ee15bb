#include "reporting/run_statistics.hpp"

#include <algorithm>

namespace stiffrt::firmware_rt {

void RunStatistics::on_tick(const TickRecord& r) noexcept {
  if (r.entered_active && !was_active_) {
    for (int i = 0; i < n_; ++i) q_initial_rad_[static_cast<std::size_t>(i)] = r.inputs.q_rad[i];
  }
  // Saturation first: its onset is reported with the margin the tick before predicted.
  if (r.limited) note_saturation(r);
  if (r.active != nullptr) note_active(r, *r.active);
}

void RunStatistics::note_saturation(const TickRecord& r) noexcept {
  for (int i = 0; i < n_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (!(r.saturated_mask & (std::uint32_t{1} << i))) continue;
    ++sat_ticks_[k];
    if (!(r.saturation_onset_mask & (std::uint32_t{1} << i))) continue;  // still saturated: counted at its onset
    if (sat_first_tick_[k] < 0) sat_first_tick_[k] = static_cast<std::int64_t>(r.tick);
    sat_predicted_margin_m_[k] = last_margin_m_;
    sat_predicted_joint_[k] = last_margin_joint_;
  }
  if (r.saturated_mask != 0) ++saturated_ticks_;
}

void RunStatistics::note_active(const TickRecord& r, const core::ControllerOutput& out) noexcept {
  const int m = static_cast<int>(out.error.size());
  const int rows = std::min(3, m);
  const double displacement = out.error.head(rows).norm();
  const double margin = out.sfr_margin.margin_m;
  was_active_ = true;
  ++active_ticks_;
  if (out.reanchored) ++reanchors_;
  incremental_difference_max_Nm_ = std::max(incremental_difference_max_Nm_, out.incremental_difference_Nm);
  // σ is measured along the disturbance direction, which an estimating
  // controller only knows once the push has moved the tool past its
  // threshold: the initial σ is the first one with a direction.
  if (!have_sigma_initial_ && out.has_disturbance_direction) {
    have_sigma_initial_ = true;
    sigma_initial_m_ = out.sigma_m;
  }
  // The margin is predicted along the displacement x − x0 = −e.
  bool along_push = true;
  if (out.has_disturbance_direction && displacement > 0.0) {
    const double d_norm = out.disturbance_direction.head(rows).norm();
    along_push = d_norm > 0.0 && -out.error.head(rows).dot(out.disturbance_direction.head(rows)) >=
                                     kAlongPushCosine * displacement * d_norm;
  }
  if (!have_margin_initial_ && displacement >= kMarginDisplacement_m && along_push) {
    have_margin_initial_ = true;
    margin_initial_m_ = margin;
  }
  if (!r.stopping) {  // "final" = before the stop ramp unloads the arm
    sigma_final_m_ = out.sigma_m;
    margin_final_m_ = margin;
    ee_error_max_m_ = std::max(ee_error_max_m_, displacement);
    for (int i = 0; i < n_; ++i) q_final_rad_[static_cast<std::size_t>(i)] = r.inputs.q_rad[i];
  }
  last_margin_m_ = margin;
  last_margin_joint_ = out.sfr_margin.joint + 1;
  last_sigma_m_ = out.sigma_m;
}

void RunStatistics::fill(RunSummary& s) const {
  s.sigma_initial_m = sigma_initial_m_;
  s.sigma_final_m = sigma_final_m_;
  s.sfr_margin_initial_m = margin_initial_m_;
  s.sfr_margin_final_m = margin_final_m_;
  s.ee_error_max_m = ee_error_max_m_;
  if (was_active_) {
    s.q_initial_rad.assign(q_initial_rad_.begin(), q_initial_rad_.begin() + n_);
    s.q_final_rad.assign(q_final_rad_.begin(), q_final_rad_.begin() + n_);
  }
  for (int i = 0; i < n_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    s.saturations.push_back({i + 1, sat_ticks_[k], sat_first_tick_[k], sat_predicted_margin_m_[k], sat_predicted_joint_[k]});
  }
  s.active_ticks = active_ticks_;
  s.reanchors = reanchors_;
  s.incremental_difference_max_Nm = incremental_difference_max_Nm_;
}

}  // namespace stiffrt::firmware_rt
