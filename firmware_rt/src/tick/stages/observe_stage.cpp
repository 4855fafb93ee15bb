// The per-tick path of the observe stage: no heap, no locks, no exceptions;
// the rings drop (and count) when full.
#include "tick/stages/observe_stage.hpp"

#include <algorithm>

#include "stiffrt/firmware_rt/safety/feedback_integrity.hpp"
#include <cmath>

namespace stiffrt::firmware_rt {
namespace {

double finite_or_zero(double v) { return std::isfinite(v) ? v : 0.0; }

}  // namespace

ObserveStage::ObserveStage(const LcmConfig& lcm, std::int64_t period_ns, std::int64_t status_every_ticks,
                           Clock& loop_clock, TelemetryRings& rings, StatusRing& status,
                           const core::Controller& controller, const drivers::JointBusMap& map,
                           RobotLink& link, int n, int m)
    : joint_state_decimation_(lcm.joint_state_decimation),
      cartesian_state_decimation_(lcm.cartesian_state_decimation),
      timing_period_ticks_(lcm.timing_period_ticks),
      status_every_ticks_(status_every_ticks),
      loop_clock_(loop_clock),
      timing_(period_ns),
      compute_us_(1.0, 5000),
      producer_(rings),
      status_(status),
      controller_(controller),
      map_(map),
      link_(link),
      statistics_(n),
      n_(n),
      m_(m) {}

void ObserveStage::run(TickRecord& r) noexcept {
  statistics_.on_tick(r);
  publish(r);
  timing_.record(r.wake, loop_clock_.now_ns());
  compute_us_.record(static_cast<double>(cpu_clock_.now_ns() - r.cpu_start_ns) * 1e-3);
}

void ObserveStage::publish(const TickRecord& r) noexcept {
  const auto ticks = static_cast<std::int64_t>(r.tick);
  if (ticks % joint_state_decimation_ == 0) {
    JointStateSample s;
    s.tick = ticks;
    s.t_s = r.t_s;
    s.mode = r.mode;
    s.n = n_;
    for (int i = 0; i < n_; ++i) {
      const auto k = static_cast<std::size_t>(i);
      s.q_rad[k] = r.inputs.q_rad[i];
      s.qd_rad_s[k] = r.inputs.qd_rad_s[i];
      s.tau_meas_Nm[k] = r.inputs.tau_measured_Nm[i];
      s.tau_cmd_Nm[k] = r.tau_sent_Nm[k];
      s.saturated[k] = (r.saturated_mask & (std::uint32_t{1} << i)) != 0;
      s.stale[k] = !r.fresh[k];
      s.drive_temperature_C[k] = r.drive_temperature_C[k];
      s.rotor_temperature_C[k] = r.rotor_temperature_C[k];
    }
    producer_.push(s);
  }
  if (r.mode == Mode::kActive && ticks % cartesian_state_decimation_ == 0) publish_cartesian(r);
  if (ticks > 0 && ticks % timing_period_ticks_ == 0) {
    TimingSample s;
    s.tick = ticks;
    s.t_s = r.t_s;
    s.timing = timing_.summary();
    // Compute time from CLOCK_MONOTONIC (the loop clock is virtual in lockstep).
    s.timing.compute_p50_us = compute_us_.percentile(50.0);
    s.timing.compute_p99_us = compute_us_.percentile(99.0);
    s.timing.compute_max_us = compute_us_.max_us();
    s.reanchors = statistics_.reanchors();
    s.integrity = feedback_integrity(map_, link_.buses());
    producer_.push(s);
  }
  if (ticks % status_every_ticks_ == 0) {
    StatusSnapshot s;
    s.tick = ticks;
    s.t_s = r.t_s;
    s.mode = r.mode;
    s.wake_p99_us = timing_.wake_latency().percentile(99.0);
    s.compute_p99_us = compute_us_.percentile(99.0);
    s.deadline_misses = timing_.deadline_misses();
    s.sigma_m = statistics_.last_sigma_m();
    s.sfr_margin_m = statistics_.last_margin_m();
    s.saturating_joint = statistics_.last_margin_joint();
    s.saturated_mask = r.saturated_mask;
    s.saturated_ticks = statistics_.saturated_ticks();
    s.faults = r.fault_count;
    status_.try_push(s);
  }
}

void ObserveStage::publish_cartesian(const TickRecord& r) noexcept {
  const core::ControllerOutput& out = controller_.output();
  const core::EquilibriumPose& x0 = controller_.equilibrium();
  CartesianStateSample s;
  s.tick = static_cast<std::int64_t>(r.tick);
  s.t_s = r.t_s;
  s.m = m_;
  const int rows = std::min(3, m_);
  for (int i = 0; i < m_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    // Translation rows: positions; rotation rows: x0 = 0 and x = the
    // rotation vector of x relative to x0 (= -e), world frame.
    s.x0[k] = i < rows ? x0.position_m[i] : 0.0;
    s.x[k] = s.x0[k] - out.error[i];
    s.error[k] = out.error[i];
    s.f[k] = out.force[i];
    s.disturbance_dir[k] = out.has_disturbance_direction ? out.disturbance_direction[i] : 0.0;
    s.sfe_semi_axes_m[k] = out.sfe.semi_axes_m.size() > i ? finite_or_zero(out.sfe.semi_axes_m[i]) : 0.0;
    for (int j = 0; j < m_; ++j) {
      s.sfe_axes[k][static_cast<std::size_t>(j)] = out.sfe.axes.cols() > i ? out.sfe.axes(j, i) : 0.0;
    }
  }
  s.sigma_m = out.sigma_m;
  s.sfr_margin_m = out.sfr_margin.margin_m;
  s.saturating_joint = out.sfr_margin.joint + 1;
  producer_.push(s);
}

}  // namespace stiffrt::firmware_rt
