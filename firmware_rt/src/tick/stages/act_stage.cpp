// The per-tick path of the act stage: no heap, no locks, no exceptions.
#include "tick/stages/act_stage.hpp"

#include <algorithm>
#include <utility>

#include "stiffrt/firmware_rt/reporting/can_recorder.hpp"

namespace stiffrt::firmware_rt {

ActStage::ActStage(RobotLink& link, drivers::JointBusMap& map, CanRecorder* recorder, TorqueLimiter limiter,
                   const RunStatistics& statistics, EventRing& events, int n) noexcept
    : link_(link),
      map_(map),
      recorder_(recorder),
      limiter_(std::move(limiter)),
      statistics_(statistics),
      events_(events),
      n_(n) {}

void ActStage::run(TickRecord& r) noexcept {
  const auto n = static_cast<std::size_t>(n_);
  const std::span<double> sent(tau_sent_Nm_.data(), n);
  if (r.drives_reenabled) {
    tau_sent_Nm_.fill(0.0);
    limiter_.set_previous(sent);
  }
  std::size_t count = 0;
  switch (r.action) {
    case TickAction::kNone:
      break;
    case TickAction::kEnable:
      count = map_.enable_frames(tx_, r.tick);
      break;
    case TickAction::kDisable:
      count = map_.disable_frames(tx_);
      tau_sent_Nm_.fill(0.0);  // the drives apply no torque outside motor mode
      break;
    case TickAction::kFaultTorque:
      for (std::size_t k = 0; k < n; ++k) tau_sent_Nm_[k] = r.tau_Nm[k];
      limiter_.set_previous(sent);
      saturated_mask_ = 0;
      r.limited = true;
      count = map_.encode_torques(sent, tx_);
      break;
    case TickAction::kHoldTorque:
    case TickAction::kActiveTorque:
      count = limit_and_encode(r);
      break;
  }
  r.saturated_mask = saturated_mask_;
  r.tau_sent_Nm = sent;
  r.tx = std::span<const drivers::CanFrame>(tx_.data(), count);
  if (count > 0) {
    link_.buses().send(r.tx);
    if (recorder_ != nullptr) recorder_->record(r.tx, drivers::Direction::kTx, r.wake.woke_ns);
    check_bus_failures(r);
  }
}

void ActStage::check_bus_failures(TickRecord& r) noexcept {
  drivers::BusSet& buses = link_.buses();
  const std::size_t nb = std::min(buses.size(), kBusesTracked);
  for (std::size_t b = 0; b < nb; ++b) {
    bool sent_to_bus = false;
    for (const auto& f : r.tx) sent_to_bus = sent_to_bus || f.bus == b;
    const drivers::BusStats& st = buses.bus(b).stats();
    const bool all_failed = sent_to_bus && st.io_errors > io_errors_seen_[b] && st.frames_out == frames_out_seen_[b];
    io_errors_seen_[b] = st.io_errors;
    frames_out_seen_[b] = st.frames_out;
    if (!sent_to_bus) continue;
    failed_ticks_[b] = all_failed ? failed_ticks_[b] + 1 : 0;
    if (failed_ticks_[b] != kBusDownTicks || b >= map_.config().buses.size()) continue;
    ReasonText reason;
    reason.assign("bus ");
    reason.append(map_.config().buses[b].name);
    reason.append(" (");
    reason.append(map_.config().buses[b].uri);
    reason.append("): every frame failed with an I/O error for ");
    reason.append_int(kBusDownTicks);
    reason.append(" ticks (interface down?)");
    r.act_findings.add(reason.view());
  }
}

std::size_t ActStage::limit_and_encode(TickRecord& r) noexcept {
  const auto n = static_cast<std::size_t>(n_);
  const std::span<double> tau(r.tau_Nm.data(), n);
  const TorqueLimitReport report = limiter_.apply(tau);
  r.limited = true;
  r.saturation_onset_mask = report.saturated_mask & ~saturated_mask_;
  warn_saturation_onset(r, r.saturation_onset_mask);
  saturated_mask_ = report.saturated_mask;
  for (std::size_t k = 0; k < n; ++k) tau_sent_Nm_[k] = r.tau_Nm[k];
  if (report.non_finite_mask != 0) {
    ReasonText reason;
    reason.assign("joint ");
    int j = 0;
    while (!(report.non_finite_mask & (std::uint32_t{1} << j))) ++j;
    reason.append_int(j + 1);
    reason.append(" commanded torque is not finite (previous torque repeated)");
    r.act_findings.add(reason.view());
  }
  return map_.encode_torques(std::span<const double>(tau.data(), n), tx_);
}

void ActStage::warn_saturation_onset(const TickRecord& r, std::uint32_t onset) noexcept {
  for (int i = 0; i < n_; ++i) {
    if (!(onset & (std::uint32_t{1} << i))) continue;
    EventSample e;
    e.tick = static_cast<std::int64_t>(r.tick);
    e.kind = EventKind::kWarning;
    e.from_mode = e.mode = r.mode;
    e.reason.assign("joint ");
    e.reason.append_int(i + 1);
    e.reason.append(" saturated at its torque limit ");
    e.reason.append_number(limiter_.limit_Nm(i));
    e.reason.append(" N·m (reported, not a fault); predicted SFR margin ");
    e.reason.append_number(statistics_.last_margin_m());
    e.reason.append(" m, joint ");
    e.reason.append_int(statistics_.last_margin_joint());
    e.reason.append(" first");
    events_.try_push(e);
  }
}

}  // namespace stiffrt::firmware_rt
