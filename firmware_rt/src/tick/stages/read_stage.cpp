#include "tick/stages/read_stage.hpp"

#include <limits>

#include "stiffrt/firmware_rt/reporting/can_recorder.hpp"

namespace stiffrt::firmware_rt {

void ReadStage::run(TickRecord& r) noexcept {
  map_.note_skipped_deadlines(r.wake.skipped_deadlines);
  for (;;) {
    const std::size_t count = link_.buses().receive(rx_);
    if (count == 0) break;
    const std::span<const drivers::CanFrame> got(rx_.data(), count);
    map_.decode(got, r.tick);
    if (recorder_ != nullptr) recorder_->record(got, drivers::Direction::kRx, r.wake.woke_ns);
    if (count < rx_.size()) break;
  }
  map_.update_freshness(r.tick);
  for (int i = 0; i < n_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const drivers::JointFeedback& f = map_.feedback(k);
    r.fresh[k] = map_.fresh(k, r.tick);
    r.inputs.q_rad[i] = f.position_rad;
    r.inputs.qd_rad_s[i] = f.velocity_rad_s;
    r.inputs.tau_measured_Nm[i] = f.torque_Nm;
    r.drive_temperature_C[k] = f.temperature_C;
    r.rotor_temperature_C[k] = f.has_rotor_temperature ? f.rotor_temperature_C : std::numeric_limits<double>::quiet_NaN();
  }
}

}  // namespace stiffrt::firmware_rt
