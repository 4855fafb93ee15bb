// The per-tick path of the safety stage: no heap, no locks, no exceptions.
#include "tick/stages/safety_stage.hpp"

#include "stiffrt/firmware_rt/safety/mode_command.hpp"

namespace stiffrt::firmware_rt {


void FaultLog::add(std::int64_t tick, std::string_view reason) noexcept {
  if (count < entries.size()) {
    entries[count].tick = tick;
    entries[count].reason.assign(reason);
    ++count;
  } else {
    ++not_listed;
  }
}

SafetyStage::SafetyStage(const RuntimeConfig& config, const core::RobotModel& model, const SafetyTicks& ticks,
                         const WatchdogLimits& watchdog, EventRing& events, CommandRing& commands,
                         const drivers::JointBusMap& map, const TickTiming& timing, core::Controller& controller,
                         std::span<const double> last_sent_Nm)
    : ticks_(ticks),
      connect_timeout_s_(config.safety.connect_timeout_s),
      m_(model.task_dim()),
      machine_(&events),
      watchdog_(watchdog),
      commands_(commands),
      map_(map),
      timing_(timing),
      controller_(controller),
      fault_(config.safety.fault),
      last_sent_Nm_(last_sent_Nm),
      plausibility_(config.safety.plausibility_window_ticks, config.safety.plausibility_fault_ticks),
      events_(events),
      guard_(config, controller),
      kc_in_force_(controller.config().stiffness),
      kc_pending_(controller.config().stiffness),
      start_refusal_q_(core::JointVector::Zero(controller.dof())) {
  for (int i = 0; i < model.dof(); ++i) {
    tau_limit_Nm_[static_cast<std::size_t>(i)] = model.joints[static_cast<std::size_t>(i)].limits.torque_max_Nm;
  }
  fault_.max_step_Nm = config.limits.torque_rate_Nm_s * static_cast<double>(config.loop.period_ns()) * 1e-9;
}

void SafetyStage::start(TickRecord& r) noexcept {
  transition(r, Trigger::kStart, "drives enabled: sending enable frames, waiting for fresh feedback");
}

void SafetyStage::run(TickRecord& r) noexcept {
  plausibility_.update(map_, r.tick, controller_.dof());
  take_commands(r);
  if (ticks_.max_ticks > 0 && r.tick >= ticks_.max_ticks) request_stop();
  if (stop_phase_ == StopPhase::kNone && stop_requested()) begin_stop(r);

  const Mode mode = machine_.mode();
  // A ramp only makes sense while torque is being controlled: a fault (or a
  // reset to connect) during the ramp goes straight to disabling the drives.
  if (stop_phase_ == StopPhase::kRamp && mode != Mode::kHold && mode != Mode::kActive) {
    stop_phase_ = StopPhase::kDisable;
    disable_sent_ = 0;
  }
  r.stopping = stop_phase_ != StopPhase::kNone;
  if (stop_phase_ == StopPhase::kDisable) {
    // Drives leave motor mode, then the run ends in shutdown.
    r.action = TickAction::kDisable;
    if (++disable_sent_ >= kDisableRepeats) {
      transition(r, Trigger::kShutdown, "stop requested: torque ramped down, drives told to exit motor mode");
      stop_phase_ = StopPhase::kDone;
      finished_ = true;
    }
  } else if (mode == Mode::kConnect) {
    plan_connect(r);
  } else if (mode == Mode::kHold || mode == Mode::kActive) {
    plan_control(r);
  } else if (mode == Mode::kFault) {
    r.action = fault_action(r);
  }
  if (r.action == TickAction::kFaultTorque) write_fault_torque(r);
}

void SafetyStage::review(TickRecord& r) noexcept {
  if (r.control_findings.count == 0) return;
  for (std::size_t i = 0; i < r.control_findings.count; ++i) raise_fault(r, r.control_findings.reasons[i].view());
  r.action = fault_action(r);
  if (r.action == TickAction::kFaultTorque) write_fault_torque(r);
}

void SafetyStage::close(TickRecord& r) noexcept {
  // The frames are out: a fault act found takes effect from the next tick's action.
  for (std::size_t i = 0; i < r.act_findings.count; ++i) raise_fault(r, r.act_findings.reasons[i].view());
  if (is_control_torque(r.action)) after_torque(r);
}

void SafetyStage::write_fault_torque(TickRecord& r) noexcept {
  const auto n = static_cast<std::size_t>(controller_.dof());
  const std::span<double> tau(r.tau_Nm.data(), n);
  fault_torque(fault_, std::span<const double>(r.inputs.qd_rad_s.data(), n),
               std::span<const double>(tau_limit_Nm_.data(), n), tau);
  // From the torque last sent, at the rate the replay checks: the safety
  // action must never itself break a safety rule.
  limit_fault_step(fault_, last_sent_Nm_.first(n), tau);
}

void SafetyStage::take_commands(TickRecord& r) noexcept {
  ValidatedCommand cmd;
  while (commands_.try_pop(cmd)) {
    switch (cmd.kind) {
      case CommandKind::kSetStiffness:
        if (cmd.m != m_) break;  // validated against the same m; defensive only
        // The last one of the tick wins; it is checked after the loop, once.
        for (int row = 0; row < m_; ++row) {
          for (int c = 0; c < m_; ++c) kc_pending_(row, c) = cmd.stiffness[static_cast<std::size_t>(row * m_ + c)];
        }
        stiffness_pending_ = true;
        break;
      case CommandKind::kSetDisturbanceDirection:
        if (cmd.m != m_) break;
        for (int row = 0; row < m_; ++row) r.direction[row] = cmd.direction[static_cast<std::size_t>(row)];
        r.new_direction = true;
        break;
      case CommandKind::kRequestMode:
        if (cmd.mode == Mode::kShutdown) {
          // An operator shutdown takes the same path as SIGTERM: ramp, disable, shutdown.
          request_stop();
          break;
        }
        [[fallthrough]];
      case CommandKind::kReset: {
        if (cmd.kind == CommandKind::kRequestMode && cmd.mode == Mode::kHold) auto_activate_pending_ = false;
        if (cmd.kind == CommandKind::kRequestMode && cmd.mode == Mode::kActive && machine_.mode() == Mode::kHold) {
          apply_pending_stiffness(r);  // a Kc sent with the request counts
          if (!activation_holds(r, "request_mode active")) break;
        }
        const TransitionResult t = apply_mode_command(machine_, cmd, static_cast<std::int64_t>(r.tick));
        r.mode = machine_.mode();
        r.fault_count = machine_.fault_count();
        if (t.accepted) {
          last_reason_.assign("operator command ");
          last_reason_.append(to_string(cmd.kind));
          on_enter(r, t.from, t.to, last_reason_.view());
        }
        break;
      }
    }
  }
  apply_pending_stiffness(r);
}

void SafetyStage::apply_pending_stiffness(TickRecord& r) noexcept {
  if (!stiffness_pending_) return;
  stiffness_pending_ = false;
  const Mode mode = machine_.mode();
  // Without feedback (connect, fault) there is no pose to check at: the Kc
  // is taken and checked when the loop next enters active.
  if (mode == Mode::kHold || mode == Mode::kActive) {
    ReasonText why;
    if (!guard_.holds(r.inputs.q_rad, &controller_.equilibrium(), kc_pending_, why)) {
      report_refusal(r, "set_stiffness", why);
      return;
    }
  }
  kc_in_force_ = kc_pending_;
  r.stiffness = kc_pending_;
  r.new_stiffness = true;
}

bool SafetyStage::activation_holds(TickRecord& r, std::string_view what) noexcept {
  // Entering active captures x0 at this pose: e = 0, no load term.
  ReasonText why;
  if (guard_.holds(r.inputs.q_rad, nullptr, kc_in_force_, why)) return true;
  report_refusal(r, what, why);
  return false;
}

void SafetyStage::report_refusal(TickRecord& r, std::string_view what, const ReasonText& why) noexcept {
  ++stiffness_refused_;
  EventSample event;
  event.tick = static_cast<std::int64_t>(r.tick);
  event.kind = EventKind::kRejectedCommand;
  event.from_mode = machine_.mode();
  event.mode = machine_.mode();
  event.reason.assign(what);
  event.reason.append(" refused: ");
  event.reason.append(why.view());
  events_.try_push(event);
}

void SafetyStage::begin_stop(TickRecord& r) noexcept {
  const Mode mode = machine_.mode();
  mode_at_stop_ = mode;
  stop_tick_ = static_cast<std::int64_t>(r.tick);
  const bool torque = mode == Mode::kHold || mode == Mode::kActive;
  stop_phase_ = torque && ticks_.ramp > 0 ? StopPhase::kRamp : StopPhase::kDisable;
  disable_sent_ = 0;
}

void SafetyStage::plan_connect(TickRecord& r) noexcept {
  bool all_fresh = true;
  int first_stale = -1;
  for (int i = 0; i < controller_.dof(); ++i) {
    if (!r.fresh[static_cast<std::size_t>(i)]) {
      all_fresh = false;
      if (first_stale < 0) first_stale = i;
    }
  }
  if (all_fresh && map_.all_operational()) {
    transition(r, Trigger::kFeedbackFresh, "fresh feedback from every joint");
    r.action = TickAction::kHoldTorque;
    plan_ramp(r);
    return;
  }
  if (ticks_in_mode(r) >= ticks_.connect_timeout) {
    ReasonText reason;
    reason.assign("connect: ");
    if (first_stale >= 0) {
      reason.append("joint ");
      reason.append_int(first_stale + 1);
      reason.append(" has no fresh feedback");
    } else {
      reason.append("drives not operational");
    }
    reason.append(" after ");
    reason.append_number(connect_timeout_s_);
    reason.append(" s (safety.connect_timeout_s)");
    raise_fault(r, reason.view());
    r.action = fault_action(r);
    return;
  }
  r.action = TickAction::kEnable;
}

void SafetyStage::plan_control(TickRecord& r) noexcept {
  const auto n = static_cast<std::size_t>(controller_.dof());
  const JointFeedback feedback{std::span<const bool>(r.fresh.data(), n),
                               std::span<const double>(r.inputs.q_rad.data(), n),
                               std::span<const double>(r.inputs.qd_rad_s.data(), n),
                               std::span<const double>(r.inputs.tau_measured_Nm.data(), n)};
  const WatchdogVerdict verdict = watchdog_.check(feedback, timing_.consecutive_misses());
  if (verdict.fault) {
    raise_fault(r, verdict.reason.view());
    r.action = fault_action(r);
    return;
  }
  // A drive that reports an error code or overheats (8-byte MIT replies),
  // when its joint map entry says to fault on it (fault_on_drive_error,
  // max_temperature_C): counted by the map, acted on here.
  for (std::size_t k = 0; k < n; ++k) {
    if (!map_.drive_status_fault(k)) continue;
    const auto& f = map_.feedback(k);
    ReasonText reason;
    reason.assign("joint ");
    reason.append_int(static_cast<long long>(k) + 1);
    // The protocol's name for the state (Damiao: "over-current",
    // "disabled" while the loop expects the motor enabled).
    const std::string_view state = map_.protocol(k).status_name(f.error_code, f.status_word);
    if (!state.empty()) {
      reason.append(" drive reports ");
      reason.append(state);
      reason.append(" (status ");
      reason.append_int(f.status_word);
      reason.append(")");
    } else {
      reason.append(" drive reports error code ");
      reason.append_int(f.error_code);
    }
    reason.append(" at ");
    reason.append_number(f.temperature_C);
    if (f.has_rotor_temperature) {
      reason.append(" C (MOS), ");
      reason.append_number(f.rotor_temperature_C);
      reason.append(" C (rotor)");
    } else {
      reason.append(" C");
    }
    reason.append(" (joint map fault_on_drive_error / max_temperature_C)");
    raise_fault(r, reason.view());
    r.action = fault_action(r);
    return;
  }
  // Feedback that contradicts itself (positions the reported velocity does
  // not allow, more replies than the drive sends) in too many recent ticks.
  if (const int j = plausibility_.persistent_joint(static_cast<int>(n)); j >= 0) {
    const auto k = static_cast<std::size_t>(j);
    const drivers::JointCounters& c = map_.counters(k);
    ReasonText reason;
    reason.assign("joint ");
    reason.append_int(j + 1);
    reason.append(" feedback implausible in ");
    reason.append_int(plausibility_.flagged(j));
    reason.append(" of the last ");
    reason.append_int(plausibility_.window());
    reason.append(" ticks: ");
    reason.append_int(static_cast<long long>(c.position_jumps));
    reason.append(" position jumps beyond the reported velocity, ");
    reason.append_int(static_cast<long long>(c.excess_replies));
    reason.append(" excess replies (safety.plausibility_fault_ticks)");
    raise_fault(r, reason.view());
    r.action = fault_action(r);
    return;
  }
  r.action = machine_.mode() == Mode::kHold ? TickAction::kHoldTorque : TickAction::kActiveTorque;
  r.stale_mask = verdict.stale_mask;
  r.may_activate = true;
  plan_ramp(r);
}

void SafetyStage::plan_ramp(TickRecord& r) noexcept {
  if (stop_phase_ != StopPhase::kRamp) return;
  const double done = static_cast<double>(static_cast<std::int64_t>(r.tick) - stop_tick_);
  r.ramping = true;
  r.ramp_scale = std::max(0.0, 1.0 - done / static_cast<double>(ticks_.ramp));
  if (r.ramp_scale <= 0.0) {  // the ramp's last tick: the drives are disabled from the next one
    stop_phase_ = StopPhase::kDisable;
    disable_sent_ = 0;
  }
}

TickAction SafetyStage::fault_action(TickRecord& r) noexcept {
  if (ticks_in_mode(r) < ticks_.fault_action) return TickAction::kFaultTorque;
  if (disable_sent_ < kDisableRepeats) {
    ++disable_sent_;
    return TickAction::kDisable;
  }
  return TickAction::kNone;
}

void SafetyStage::raise_fault(TickRecord& r, std::string_view reason) noexcept {
  transition(r, Trigger::kFault, reason);
}

void SafetyStage::after_torque(TickRecord& r) noexcept {
  // Hold waits activate_after_s, then asks for active (once per hold entered from connect).
  if (r.may_activate && machine_.mode() == Mode::kHold && auto_activate_pending_ &&
      stop_phase_ == StopPhase::kNone && ticks_.activate_after >= 0 && ticks_in_mode(r) >= ticks_.activate_after) {
    auto_activate_pending_ = false;
    if (!activation_holds(r, "loop.activate_after_s: active")) {
      // The configured Kc cannot be held where the arm starts: a start-up
      // failure. The stiffness law never runs; the run stops from hold.
      if (!ever_active_) {
        start_refused_ = true;
        start_refusal_q_ = r.inputs.q_rad;
        last_reason_.assign("start refused: controller.stiffness is beyond the loop's stability bound at the start pose");
        request_stop();
      }
      return;
    }
    transition(r, Trigger::kRequestActive, "loop.activate_after_s elapsed in hold");
  }
}

void SafetyStage::transition(TickRecord& r, Trigger trigger, std::string_view reason) noexcept {
  const TransitionResult t = machine_.handle(trigger, reason, static_cast<std::int64_t>(r.tick));
  r.mode = machine_.mode();
  r.fault_count = machine_.fault_count();
  if (!t.accepted) return;  // the state machine emitted the rejection (or the latched fault) as an event
  last_reason_.assign(reason);
  on_enter(r, t.from, t.to, reason);
}

void SafetyStage::on_enter(TickRecord& r, Mode from, Mode to, std::string_view reason) noexcept {
  mode_entered_tick_ = static_cast<std::int64_t>(r.tick);
  switch (to) {
    case Mode::kConnect:
      // After start or reset: the drives are (re)enabled and every joint must
      // report fresh feedback again before any torque is commanded.
      watchdog_.reset();
      disable_sent_ = 0;
      r.drives_reenabled = true;
      break;
    case Mode::kHold:
      controller_.capture_equilibrium(r.inputs.q_rad);
      if (from == Mode::kConnect) auto_activate_pending_ = true;
      break;
    case Mode::kActive:
      // x0 := the pose now and eq. (3) re-anchored there: τc starts at zero,
      // so the first active torque equals the hold torque up to damping.
      controller_.capture_equilibrium(r.inputs.q_rad);
      r.entered_active = true;
      ever_active_ = true;
      break;
    case Mode::kFault:
      disable_sent_ = 0;
      faults_.add(static_cast<std::int64_t>(r.tick), reason);
      break;
    case Mode::kBoot:
    case Mode::kShutdown:
      break;
  }
}

}  // namespace stiffrt::firmware_rt
