// Start-up of the pipeline and the tick. Nothing in tick_once (and the
// stages it calls) allocates, locks, throws or prints
// (tests/firmware_rt/runtime_loop_test.cpp counts the heap).
#include "tick/runtime_pipeline.hpp"

#include <algorithm>
#include <sstream>

#include <cmath>
#include <string>

#include <chrono>
#include <cstdio>
#include <thread>

#include "stiffrt/core/model/model_loader.hpp"
#include "stiffrt/drivers/protocols/damiao/damiao_check.hpp"
#include "stiffrt/firmware_rt/configuration/controller_settings.hpp"

namespace stiffrt::firmware_rt {
namespace {

core::RobotModel load_model(const RuntimeConfig& c) {
  core::ChainChoice choice;
  choice.base_link = c.robot_base_link;
  choice.tip_link = c.robot_tip_link;
  choice.base_origin = c.source_file + ": robot.base_link";
  choice.tip_origin = c.source_file + ": robot.tip_link";
  core::RobotModel model = core::load_robot_model(c.robot_model_path, choice);
  if (model.dof() > kMaxJoints) {
    throw ConfigError(c.source_file + ": robot.model: " + std::to_string(model.dof()) +
                      " joints; expected at most " + std::to_string(kMaxJoints));
  }
  return model;
}

drivers::JointBusMap make_map(const RuntimeConfig& c, const core::RobotModel& model) {
  drivers::JointBusMap map(load_joint_map_config(c));
  map.set_position_jump_tolerance(c.safety.position_jump_tolerance_rad);
  // Replies of a backlog are honest for as long as the loop tolerates the silence.
  map.set_reply_backlog_ticks(static_cast<std::uint32_t>(std::max(0, c.safety.stale_feedback_ticks)));
  if (static_cast<int>(map.joint_count()) != model.dof()) {
    throw ConfigError(c.source_file + ": joint_bus_map: " + std::to_string(map.joint_count()) +
                      " joints; expected one per joint of robot.model (" + std::to_string(model.dof()) + ")");
  }
  if (map.frames_per_tick() > kTxFramesMax) {
    throw ConfigError(c.source_file + ": joint_bus_map: " + std::to_string(map.frames_per_tick()) +
                      " frames per tick; expected at most " + std::to_string(kTxFramesMax));
  }
  return map;
}

std::unique_ptr<RobotLink> make_link(const RuntimeOptions& o, const RuntimeConfig& c, const drivers::JointBusMap& map) {
  const RobotLinkFactory& factory = o.make_link ? o.make_link : RobotLinkFactory(&open_hardware_link);
  return factory(c, map.config(), c.loop.period_ns());
}

TorqueLimiter make_limiter(const RuntimeConfig& c, const core::RobotModel& model) {
  std::vector<double> limits;
  for (const auto& j : model.joints) limits.push_back(j.limits.torque_max_Nm);
  return TorqueLimiter(limits, c.limits.torque_rate_Nm_s, static_cast<double>(c.loop.period_ns()) * 1e-9);
}

WatchdogLimits watchdog_limits(const RuntimeConfig& c, const core::RobotModel& model) {
  WatchdogLimits w;
  w.n = model.dof();
  w.stale_feedback_ticks = c.safety.stale_feedback_ticks;
  w.missed_deadline_burst = c.safety.missed_deadline_burst;
  for (int i = 0; i < w.n; ++i) {
    const auto& l = model.joints[static_cast<std::size_t>(i)].limits;
    w.q_min_rad[static_cast<std::size_t>(i)] = l.position_min - c.safety.position_limit_margin_rad;
    w.q_max_rad[static_cast<std::size_t>(i)] = l.position_max + c.safety.position_limit_margin_rad;
    w.qd_max_rad_s[static_cast<std::size_t>(i)] = l.velocity_max;
  }
  return w;
}

std::int64_t seconds_to_ticks(double s, double period_s) {
  return s < 0.0 ? -1 : static_cast<std::int64_t>(std::llround(s / period_s));
}

SafetyTicks safety_ticks(const RuntimeConfig& c, const RuntimeOptions& o) {
  const double period_s = static_cast<double>(c.loop.period_ns()) * 1e-9;
  SafetyTicks t;
  t.connect_timeout = std::max<std::int64_t>(1, seconds_to_ticks(c.safety.connect_timeout_s, period_s));
  t.activate_after = seconds_to_ticks(c.loop.activate_after_s, period_s);
  t.fault_action = seconds_to_ticks(c.safety.fault_action_s, period_s);
  t.ramp = seconds_to_ticks(c.safety.shutdown_ramp_s, period_s);
  t.max_ticks = o.max_ticks;
  return t;
}

std::int64_t status_every_ticks(const RuntimeConfig& c, const RuntimeOptions& o) {
  const double period_s = static_cast<double>(c.loop.period_ns()) * 1e-9;
  return std::max<std::int64_t>(1, seconds_to_ticks(1.0 / o.status_rate_hz, period_s));
}

TickRecord sized_record(const core::RobotModel& model) {
  TickRecord r;
  const int n = model.dof();
  const int m = model.task_dim();
  r.inputs.q_rad = core::JointVector::Zero(n);
  r.inputs.qd_rad_s = core::JointVector::Zero(n);
  r.inputs.tau_measured_Nm = core::JointVector::Zero(n);
  r.stiffness = core::TaskMatrix::Zero(m, m);
  r.direction = core::TaskVector::Zero(m);
  return r;
}

// Start-up, before the loop's first tick: the Damiao motors are asked what
// they are (register reads, bounded rounds and retries) and the run refused
// when they differ from the joint map. The simulated robot answers one round
// per simulated tick; real buses get about a millisecond per round.
void verify_drives(const drivers::JointMapConfig& joint_map, RobotLink& link) {
  const auto pump = [&link] {
    if (link.simulated()) {
      link.on_tick();
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  };
  for (const auto& w : drivers::damiao::verify_damiao_motors(joint_map, link.buses(), pump)) {
    std::fprintf(stderr, "stiffrt: warning: %s -> %s\n", w.what.c_str(), w.fix.c_str());
  }
}

}  // namespace

drivers::JointMapConfig load_joint_map_config(const RuntimeConfig& c) {
  drivers::JointMapConfig m = !c.joint_bus_map_path.empty()
                                  ? drivers::load_joint_map(c.joint_bus_map_path)
                                  : drivers::parse_joint_map(c.joint_bus_map_yaml, c.source_file + " (joint_bus_map)");
  // The bus budget (JointBusMap) is checked at the map's tick rate: a map
  // at 100 Hz passed at 17.5 % and then ran at 1000 Hz, 175 % of the bus.
  // One rate for both, or the budget means nothing.
  if (std::abs(m.tick_rate_hz - c.loop.rate_hz) > 1e-9 * c.loop.rate_hz) {
    std::ostringstream os;
    os << m.source << ": tick_rate_hz: " << m.tick_rate_hz << " Hz differs from loop.rate_hz " << c.loop.rate_hz
       << " Hz in " << c.source_file << "; expected the loop's rate (the bus budget is checked at it)";
    throw ConfigError(os.str());
  }
  return m;
}

Runtime::Pipeline::Pipeline(const RuntimeConfig& cfg, const RuntimeOptions& opt)
    : config(cfg),
      options(opt),
      model(load_model(cfg)),
      map(make_map(cfg, model)),
      controller(model, make_controller_config(cfg, model)),
      link(make_link(opt, cfg, map)),
      rings(std::make_unique<TelemetryRings>()),
      commands(std::make_unique<CommandRing>()),
      status(std::make_unique<StatusRing>()),
      period_ns(cfg.loop.period_ns()),
      clock(opt.lockstep ? static_cast<Clock*>(&virtual_clock) : static_cast<Clock*>(&real_clock)),
      record(sized_record(model)),
      observe(cfg.lcm, period_ns, status_every_ticks(cfg, opt), *clock, *rings, *status, controller, map, *link,
              model.dof(), model.task_dim()),
      act(*link, map, opt.recorder, make_limiter(cfg, model), observe.statistics(), rings->events, model.dof()),
      safety(cfg, model, safety_ticks(cfg, opt), watchdog_limits(cfg, model), rings->events, *commands, map,
             observe.timing(), controller, act.last_sent_Nm()),
      control(cfg, model, controller, act.last_sent_Nm()),
      read(*link, map, opt.recorder, model.dof()) {
  record.inputs.dt_s = static_cast<double>(period_ns) * 1e-9;
  if (opt.verify_drives) verify_drives(map.config(), *link);
  start_ns = clock->now_ns();
  schedule.emplace(*clock, period_ns, start_ns);
  safety.start(record);
}

bool Runtime::Pipeline::tick_once() noexcept {
  if (safety.finished()) return false;
  if (tick == 0) {
    // The schedule starts with the first tick, not at construction: the
    // start-up between the two (LCM, threads, RT setup) is not a missed deadline.
    start_ns = clock->now_ns();
    schedule.emplace(*clock, period_ns, start_ns);
  }
  TickRecord& r = record;
  r.begin(tick);
  r.wake = schedule->wait_next();
  r.cpu_start_ns = real_clock.now_ns();
  r.t_s = static_cast<double>(r.wake.woke_ns - start_ns) * 1e-9;

  // One way down the record: each stage reads what the ones above it wrote.
  read.run(r);        // drain the buses, decode, freshness
  safety.run(r);      // commands, the stop, the watchdogs → the tick's action (and the fault torque)
  control.run(r);     // the action's torque (hold, active); a controller fault → r.control_findings
  safety.review(r);   // control's findings → fault now, the fault action and torque instead
  act.run(r);         // limit, encode, send; a non-finite torque or a bus down → r.act_findings
  safety.close(r);    // act's findings → fault; hold → active once the hold torque went out
  observe.run(r);     // timing, telemetry, run statistics

  // The simulated robot (if any) answers this tick's frames; its replies are read next tick.
  link->on_tick();
  ++tick;
  return !safety.finished();
}

}  // namespace stiffrt::firmware_rt
