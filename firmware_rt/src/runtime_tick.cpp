// The per-tick path of Runtime. Nothing in this file allocates, locks,
// throws or prints: fixed buffers, SPSC rings, counters, and the safety state
// machine (tests/firmware_rt/runtime_loop_test.cpp counts the heap).
#include <algorithm>
#include <cmath>

#include "runtime_impl.hpp"
#include "stiffrt/core/dynamics.hpp"
#include "stiffrt/firmware_rt/fault_action.hpp"
#include "stiffrt/firmware_rt/mode_command.hpp"

namespace stiffrt::firmware_rt {
namespace {

constexpr std::uint32_t bit(int joint_index) { return std::uint32_t{1} << joint_index; }

double finite_or_zero(double v) { return std::isfinite(v) ? v : 0.0; }

}  // namespace

bool Runtime::Impl::tick_once() noexcept {
  if (finished) return false;
  if (tick == 0) {
    // The schedule starts with the first tick, not at construction: the
    // start-up between the two (LCM, threads, RT setup) is not a missed deadline.
    start_ns = clock->now_ns();
    schedule.emplace(*clock, period_ns, start_ns);
  }
  const PeriodicSchedule::Wake wake = schedule->wait_next();
  const std::int64_t cpu_start_ns = real_clock.now_ns();
  const std::int64_t now_ns = wake.woke_ns;

  drain_buses(now_ns);
  read_feedback();
  take_commands();
  if (options.max_ticks > 0 && tick >= options.max_ticks) stop_requested.store(true, std::memory_order_relaxed);
  handle_stop_request();

  std::size_t frames = 0;
  const Mode mode = safety.mode();
  // A ramp only makes sense while torque is being controlled: a fault (or a
  // reset to connect) during the ramp goes straight to disabling the drives.
  if (stop_phase == StopPhase::kRamp && mode != Mode::kHold && mode != Mode::kActive) {
    stop_phase = StopPhase::kDisable;
    disable_sent = 0;
  }
  if (stop_phase == StopPhase::kDisable) {
    // Drives leave motor mode, then the run ends in shutdown.
    frames = map.disable_frames(tx);
    tau_prev.fill(0.0);  // the drives apply no torque outside motor mode
    if (++disable_sent >= kDisableRepeats) {
      transition(Trigger::kShutdown, "stop requested: torque ramped down, drives told to exit motor mode");
      stop_phase = StopPhase::kDone;
      finished = true;
    }
  } else if (mode == Mode::kConnect) {
    frames = connect_frames();
  } else if (mode == Mode::kHold || mode == Mode::kActive) {
    const JointFeedback feedback{std::span<const bool>(fresh.data(), static_cast<std::size_t>(n)),
                                 std::span<const double>(q.data(), static_cast<std::size_t>(n)),
                                 std::span<const double>(qd.data(), static_cast<std::size_t>(n)),
                                 std::span<const double>(tau_meas.data(), static_cast<std::size_t>(n))};
    const WatchdogVerdict verdict = watchdog.check(feedback, timing.consecutive_misses());
    if (verdict.fault) {
      transition(Trigger::kFault, verdict.reason.view());
      frames = fault_frames();
    } else {
      bool ok = true;
      if (mode == Mode::kHold) {
        hold_torque();
      } else {
        ok = active_torque();
      }
      if (!ok) {
        frames = fault_frames();
      } else {
        // A joint without fresh feedback keeps its last torque (the watchdog
        // faults once that has lasted safety.stale_feedback_ticks).
        for (int i = 0; i < n; ++i) {
          if (verdict.stale_mask & bit(i)) tau_cmd[static_cast<std::size_t>(i)] = tau_prev[static_cast<std::size_t>(i)];
        }
        frames = torque_frames();
      }
    }
    // Hold waits activate_after_s, then asks for active (once per hold entered from connect).
    if (safety.mode() == Mode::kHold && auto_activate_pending && stop_phase == StopPhase::kNone &&
        activate_after_ticks >= 0 && static_cast<std::int64_t>(tick) - mode_entered_tick >= activate_after_ticks) {
      auto_activate_pending = false;
      transition(Trigger::kRequestActive, "loop.activate_after_s elapsed in hold");
    }
  } else if (mode == Mode::kFault) {
    frames = fault_frames();
  }
  send(frames, now_ns);
  publish(now_ns);

  timing.record(wake, clock->now_ns());
  compute_hist.record(static_cast<double>(real_clock.now_ns() - cpu_start_ns) * 1e-3);
  // The simulated robot answers this tick's frames; its replies are read next tick.
  link->after_tick();
  ++tick;
  return !finished;
}

void Runtime::Impl::drain_buses(std::int64_t now_ns) noexcept {
  for (;;) {
    const std::size_t count = link->buses().receive(rx);
    if (count == 0) break;
    const std::span<const drivers::CanFrame> got(rx.data(), count);
    map.decode(got, tick);
    if (options.recorder != nullptr) options.recorder->record(got, drivers::Direction::kRx, now_ns);
    if (count < rx.size()) break;
  }
  map.update_freshness(tick);
}

void Runtime::Impl::read_feedback() noexcept {
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const drivers::JointFeedback& f = map.feedback(k);
    fresh[k] = map.fresh(k, tick);
    q[k] = f.position_rad;
    qd[k] = f.velocity_rad_s;
    tau_meas[k] = f.torque_Nm;
    inputs.q_rad[i] = q[k];
    inputs.qd_rad_s[i] = qd[k];
    inputs.tau_measured_Nm[i] = tau_meas[k];
  }
}

void Runtime::Impl::take_commands() noexcept {
  ValidatedCommand cmd;
  while (commands->try_pop(cmd)) {
    switch (cmd.kind) {
      case CommandKind::kSetStiffness:
        if (cmd.m != m) break;  // validated against the same m; defensive only
        for (int r = 0; r < m; ++r) {
          for (int c = 0; c < m; ++c) stiffness_override(r, c) = cmd.stiffness[static_cast<std::size_t>(r * m + c)];
        }
        have_stiffness_override = true;
        break;
      case CommandKind::kSetDisturbanceDirection:
        if (cmd.m != m) break;
        for (int r = 0; r < m; ++r) direction_override[r] = cmd.direction[static_cast<std::size_t>(r)];
        have_direction_override = true;
        break;
      case CommandKind::kRequestMode:
        if (cmd.mode == Mode::kShutdown) {
          // An operator shutdown takes the same path as SIGTERM: ramp, disable, shutdown.
          stop_requested.store(true, std::memory_order_relaxed);
          break;
        }
        [[fallthrough]];
      case CommandKind::kReset: {
        if (cmd.kind == CommandKind::kRequestMode && cmd.mode == Mode::kHold) auto_activate_pending = false;
        const TransitionResult r = apply_mode_command(safety, cmd, static_cast<std::int64_t>(tick));
        if (r.accepted) {
          last_reason.assign("operator command ");
          last_reason.append(to_string(cmd.kind));
          on_enter(r.from, r.to, last_reason.view());
        }
        break;
      }
    }
  }
}

void Runtime::Impl::handle_stop_request() noexcept {
  if (stop_phase != StopPhase::kNone || !stop_requested.load(std::memory_order_relaxed)) return;
  const Mode mode = safety.mode();
  mode_at_stop = mode;
  have_mode_at_stop = true;
  stop_phase_tick = static_cast<std::int64_t>(tick);
  stop_phase = (mode == Mode::kHold || mode == Mode::kActive) && ramp_ticks > 0 ? StopPhase::kRamp : StopPhase::kDisable;
  disable_sent = 0;
}

void Runtime::Impl::transition(Trigger trigger, std::string_view reason) noexcept {
  const TransitionResult r = safety.handle(trigger, reason, static_cast<std::int64_t>(tick));
  if (!r.accepted) return;  // the state machine emitted the rejection (or the latched fault) as an event
  last_reason.assign(reason);
  on_enter(r.from, r.to, reason);
}

void Runtime::Impl::on_enter(Mode from, Mode to, std::string_view reason) noexcept {
  (void)from;
  mode_entered_tick = static_cast<std::int64_t>(tick);
  switch (to) {
    case Mode::kConnect:
      // After start or reset: the drives are (re)enabled and every joint must
      // report fresh feedback again before any torque is commanded.
      watchdog.reset();
      disable_sent = 0;
      tau_prev.fill(0.0);
      limiter.set_previous(std::span<const double>(tau_prev.data(), static_cast<std::size_t>(n)));
      break;
    case Mode::kHold:
      controller.capture_equilibrium(inputs.q_rad);
      if (from == Mode::kConnect) auto_activate_pending = true;
      break;
    case Mode::kActive:
      // x0 := the pose now and eq. (3) re-anchored there: τc starts at zero,
      // so the first active torque equals the hold torque up to damping.
      controller.capture_equilibrium(inputs.q_rad);
      if (!was_active) {
        for (int i = 0; i < n; ++i) q_initial[static_cast<std::size_t>(i)] = q[static_cast<std::size_t>(i)];
      }
      break;
    case Mode::kFault:
      disable_sent = 0;
      if (fault_count < faults.size()) {
        faults[fault_count].tick = static_cast<std::int64_t>(tick);
        faults[fault_count].reason.assign(reason);
        ++fault_count;
      } else {
        ++faults_not_listed;
      }
      break;
    case Mode::kBoot:
    case Mode::kShutdown:
      break;
  }
}

std::size_t Runtime::Impl::connect_frames() noexcept {
  bool all_fresh = true;
  int first_stale = -1;
  for (int i = 0; i < n; ++i) {
    if (!fresh[static_cast<std::size_t>(i)]) {
      all_fresh = false;
      if (first_stale < 0) first_stale = i;
    }
  }
  if (all_fresh && map.all_operational()) {
    transition(Trigger::kFeedbackFresh, "fresh feedback from every joint");
    hold_torque();
    return torque_frames();
  }
  if (static_cast<std::int64_t>(tick) - mode_entered_tick >= connect_timeout_ticks) {
    ReasonText r;
    r.assign("connect: ");
    if (first_stale >= 0) {
      r.append("joint ");
      r.append_int(first_stale + 1);
      r.append(" has no fresh feedback");
    } else {
      r.append("drives not operational");
    }
    r.append(" after ");
    r.append_number(config.safety.connect_timeout_s);
    r.append(" s (safety.connect_timeout_s)");
    transition(Trigger::kFault, r.view());
    return fault_frames();
  }
  return map.enable_frames(tx, tick);
}

void Runtime::Impl::hold_torque() noexcept {
  // Gravity compensation + joint damping scaled by the inertia each joint
  // sees with the others free, 1 / (M⁻¹)_ii: light wrist joints, whose
  // effective inertia is far below M_ii, get little damping (stable at the
  // loop rate), heavy joints firm damping.
  core::forward_kinematics(model, inputs.q_rad, hold_ws);
  core::mass_matrix_and_gravity(model, hold_ws);
  hold_ldlt.compute(hold_ws.M);
  hold_minv.setIdentity(n, n);
  hold_ldlt.solveInPlace(hold_minv);
  const double rate = config.safety.hold_damping_per_s;
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double g = config.controller.gravity_compensation ? hold_ws.g[i] : 0.0;
    const double inertia = hold_minv(i, i) > 0.0 ? 1.0 / hold_minv(i, i) : 0.0;
    tau_cmd[k] = g - rate * inertia * qd[k];
    tau_gravity[k] = g;
  }
}

bool Runtime::Impl::active_torque() noexcept {
  if (have_stiffness_override) {
    inputs.stiffness = stiffness_override;
  } else {
    inputs.stiffness.reset();
  }
  if (have_direction_override) {
    inputs.disturbance_direction = direction_override;
  } else if (configured_direction.size() == m) {
    inputs.disturbance_direction = configured_direction;
  } else {
    inputs.disturbance_direction.reset();
  }
  const core::ControllerOutput& out = controller.step(inputs);
  if (core::is_fault(out.status)) {
    ReasonText r;
    r.assign("controller: ");
    r.append(core::to_string(out.status));
    transition(Trigger::kFault, r.view());
    return false;
  }
  for (int i = 0; i < n; ++i) tau_cmd[static_cast<std::size_t>(i)] = out.tau_command_Nm[i];

  for (int i = 0; i < n; ++i) tau_gravity[static_cast<std::size_t>(i)] = out.tau_gravity_Nm[i];
  const double margin = out.sfr_margin.margin_m;
  const int margin_joint = out.sfr_margin.joint + 1;
  const int rows = std::min(3, m);
  const double displacement = out.error.head(rows).norm();
  was_active = true;
  // σ is measured along the disturbance direction, which an estimating
  // controller only knows once the push has moved the tool past its
  // threshold: the initial σ is the first one with a direction.
  if (!have_sigma_initial && out.has_disturbance_direction) {
    have_sigma_initial = true;
    sigma_initial = out.sigma_m;
  }
  // The margin is predicted along the displacement x − x0 = −e, which has no
  // meaningful direction before the push: the initial margin is the first
  // one with a displacement of at least kMarginDisplacement_m and, when the
  // disturbance direction is known, within ~30° of it.
  bool along_push = true;
  if (out.has_disturbance_direction && displacement > 0.0) {
    const double d_norm = out.disturbance_direction.head(rows).norm();
    along_push = d_norm > 0.0 && -out.error.head(rows).dot(out.disturbance_direction.head(rows)) >=
                                     0.866 * displacement * d_norm;
  }
  if (!have_margin_initial && displacement >= kMarginDisplacement_m && along_push) {
    have_margin_initial = true;
    margin_initial = margin;
  }
  ++active_ticks;
  if (stop_phase == StopPhase::kNone) {  // "final" = before the stop ramp unloads the arm
    sigma_final = out.sigma_m;
    margin_final = margin;
    ee_error_max = std::max(ee_error_max, displacement);
    for (int i = 0; i < n; ++i) q_final[static_cast<std::size_t>(i)] = q[static_cast<std::size_t>(i)];
  }
  margin_before_tick_m = last_margin_m;
  margin_before_tick_joint = last_margin_joint;
  last_margin_m = margin;
  last_margin_joint = margin_joint;
  last_sigma_m = out.sigma_m;
  return true;
}

std::size_t Runtime::Impl::torque_frames() noexcept {
  if (stop_phase == StopPhase::kRamp) {
    const double done = static_cast<double>(static_cast<std::int64_t>(tick) - stop_phase_tick);
    stop_scale = std::max(0.0, 1.0 - done / static_cast<double>(ramp_ticks));
    // The control torque ramps into the hold torque (gravity compensation
    // and joint damping), which stays until the drives are disabled (real
    // drives then hold with their brakes): the ramp never drops the arm, and
    // an arm the environment still pushes yields slowly instead of spinning
    // up its light wrist once the stiffness is gone.
    // (In hold, tau_cmd already is the hold torque.)
    if (safety.mode() == Mode::kActive) {
      tau_ramp_from = tau_cmd;
      hold_torque();  // tau_cmd := g − D q̇
      for (int i = 0; i < n; ++i) {
        const auto k = static_cast<std::size_t>(i);
        tau_cmd[k] += stop_scale * (tau_ramp_from[k] - tau_cmd[k]);
      }
    }
    if (stop_scale <= 0.0) {
      stop_phase = StopPhase::kDisable;
      disable_sent = 0;
    }
  }
  const std::span<double> tau(tau_cmd.data(), static_cast<std::size_t>(n));
  const TorqueLimitReport report = limiter.apply(tau);
  note_saturation(report.saturated_mask);
  for (int i = 0; i < n; ++i) tau_prev[static_cast<std::size_t>(i)] = tau_cmd[static_cast<std::size_t>(i)];
  if (report.non_finite_mask != 0) {
    ReasonText r;
    r.assign("joint ");
    int j = 0;
    while (!(report.non_finite_mask & bit(j))) ++j;
    r.append_int(j + 1);
    r.append(" commanded torque is not finite (previous torque repeated)");
    transition(Trigger::kFault, r.view());
  }
  return map.encode_torques(std::span<const double>(tau_cmd.data(), static_cast<std::size_t>(n)), tx);
}

std::size_t Runtime::Impl::fault_frames() noexcept {
  const std::int64_t in_fault = static_cast<std::int64_t>(tick) - mode_entered_tick;
  if (in_fault < fault_action_ticks) {
    const auto span_n = [this](auto& a) { return std::span(a.data(), static_cast<std::size_t>(n)); };
    fault_torque(config.safety.fault, span_n(qd), span_n(tau_limit_Nm), span_n(tau_cmd));
    for (int i = 0; i < n; ++i) tau_prev[static_cast<std::size_t>(i)] = tau_cmd[static_cast<std::size_t>(i)];
    limiter.set_previous(span_n(tau_prev));
    saturated_mask = 0;
    return map.encode_torques(span_n(tau_cmd), tx);
  }
  if (disable_sent < kDisableRepeats) {
    ++disable_sent;
    tau_prev.fill(0.0);
    return map.disable_frames(tx);
  }
  return 0;
}

void Runtime::Impl::note_saturation(std::uint32_t mask) noexcept {
  for (int i = 0; i < n; ++i) {
    if (!(mask & bit(i))) continue;
    const auto k = static_cast<std::size_t>(i);
    ++sat_ticks[k];
    if (saturated_mask & bit(i)) continue;  // still saturated: reported at its onset
    if (sat_first_tick[k] < 0) sat_first_tick[k] = static_cast<std::int64_t>(tick);
    sat_predicted_margin[k] = margin_before_tick_m;
    sat_predicted_joint[k] = margin_before_tick_joint;
    EventSample e;
    e.tick = static_cast<std::int64_t>(tick);
    e.kind = EventKind::kWarning;
    e.from_mode = e.mode = safety.mode();
    e.reason.assign("joint ");
    e.reason.append_int(i + 1);
    e.reason.append(" saturated at its torque limit ");
    e.reason.append_number(tau_limit_Nm[k]);
    e.reason.append(" N·m (reported, not a fault); predicted SFR margin ");
    e.reason.append_number(margin_before_tick_m);
    e.reason.append(" m, joint ");
    e.reason.append_int(margin_before_tick_joint);
    e.reason.append(" first");
    rings->events.try_push(e);
  }
  if (mask != 0) ++saturated_ticks;
  saturated_mask = mask;
}

void Runtime::Impl::send(std::size_t count, std::int64_t now_ns) noexcept {
  if (count == 0) return;
  const std::span<const drivers::CanFrame> frames(tx.data(), count);
  link->buses().send(frames);
  if (options.recorder != nullptr) options.recorder->record(frames, drivers::Direction::kTx, now_ns);
}

void Runtime::Impl::publish(std::int64_t now_ns) noexcept {
  const double t_s = static_cast<double>(now_ns - start_ns) * 1e-9;
  const auto ticks = static_cast<std::int64_t>(tick);
  const Mode mode = safety.mode();
  if (ticks % config.lcm.joint_state_decimation == 0) {
    JointStateSample s;
    s.tick = ticks;
    s.t_s = t_s;
    s.mode = mode;
    s.n = n;
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      s.q_rad[k] = q[k];
      s.qd_rad_s[k] = qd[k];
      s.tau_meas_Nm[k] = tau_meas[k];
      s.tau_cmd_Nm[k] = tau_prev[k];
      s.saturated[k] = (saturated_mask & bit(i)) != 0;
      s.stale[k] = !fresh[k];
    }
    producer.push(s);
  }
  if (mode == Mode::kActive && ticks % config.lcm.cartesian_state_decimation == 0) {
    const core::ControllerOutput& out = controller.output();
    const core::EquilibriumPose& x0 = controller.equilibrium();
    CartesianStateSample s;
    s.tick = ticks;
    s.t_s = t_s;
    s.m = m;
    const int rows = std::min(3, m);
    for (int i = 0; i < m; ++i) {
      const auto k = static_cast<std::size_t>(i);
      // Translation rows: positions; rotation rows: x0 = 0 and x = the
      // rotation vector of x relative to x0 (= -e), world frame.
      s.x0[k] = i < rows ? x0.position_m[i] : 0.0;
      s.x[k] = s.x0[k] - out.error[i];
      s.error[k] = out.error[i];
      s.f[k] = out.force[i];
      s.disturbance_dir[k] = out.has_disturbance_direction ? out.disturbance_direction[i] : 0.0;
      s.sfe_semi_axes_m[k] = out.sfe.semi_axes_m.size() > i ? finite_or_zero(out.sfe.semi_axes_m[i]) : 0.0;
      for (int j = 0; j < m; ++j) {
        s.sfe_axes[k][static_cast<std::size_t>(j)] = out.sfe.axes.cols() > i ? out.sfe.axes(j, i) : 0.0;
      }
    }
    s.sigma_m = out.sigma_m;
    s.sfr_margin_m = out.sfr_margin.margin_m;
    s.saturating_joint = out.sfr_margin.joint + 1;
    producer.push(s);
  }
  if (ticks > 0 && ticks % config.lcm.timing_period_ticks == 0) {
    TimingSample s;
    s.tick = ticks;
    s.t_s = t_s;
    s.timing = timing.summary();
    // Compute time from CLOCK_MONOTONIC (the loop clock is virtual in lockstep).
    s.timing.compute_p50_us = compute_hist.percentile(50.0);
    s.timing.compute_p99_us = compute_hist.percentile(99.0);
    s.timing.compute_max_us = compute_hist.max_us();
    producer.push(s);
  }
  if (ticks % status_every_ticks == 0) {
    StatusSnapshot s;
    s.tick = ticks;
    s.t_s = t_s;
    s.mode = mode;
    s.wake_p99_us = timing.wake_latency().percentile(99.0);
    s.compute_p99_us = compute_hist.percentile(99.0);
    s.deadline_misses = timing.deadline_misses();
    s.sigma_m = last_sigma_m;
    s.sfr_margin_m = last_margin_m;
    s.saturating_joint = last_margin_joint;
    s.saturated_mask = saturated_mask;
    s.saturated_ticks = saturated_ticks;
    s.faults = safety.fault_count();
    status->try_push(s);
  }
}

}  // namespace stiffrt::firmware_rt
