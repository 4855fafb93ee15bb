// Runtime start-up, accessors and the summary. The per-tick path is in
// runtime_tick.cpp.
#include "stiffrt/firmware_rt/runtime.hpp"

#include <cmath>
#include <string>

#include "runtime_impl.hpp"
#include "stiffrt/core/model_loader.hpp"
#include "stiffrt/firmware_rt/controller_settings.hpp"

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
  if (static_cast<int>(map.joint_count()) != model.dof()) {
    throw ConfigError(c.source_file + ": joint_bus_map: " + std::to_string(map.joint_count()) +
                      " joints; expected one per joint of robot.model (" + std::to_string(model.dof()) + ")");
  }
  return map;
}

std::vector<double> limits_of(const core::RobotModel& model) {
  std::vector<double> v;
  for (const auto& j : model.joints) v.push_back(j.limits.torque_max_Nm);
  return v;
}

WatchdogLimits watchdog_limits(const RuntimeConfig& c, const core::RobotModel& model) {
  WatchdogLimits w;
  w.n = model.dof();
  w.stale_feedback_ticks = c.safety.stale_feedback_ticks;
  w.missed_deadline_burst = c.safety.missed_deadline_burst;
  for (int i = 0; i < w.n; ++i) {
    const auto& l = model.joints[static_cast<std::size_t>(i)].limits;
    w.q_min_rad[static_cast<std::size_t>(i)] = l.position_min;
    w.q_max_rad[static_cast<std::size_t>(i)] = l.position_max;
    w.qd_max_rad_s[static_cast<std::size_t>(i)] = l.velocity_max;
  }
  return w;
}

// The model's "no limit" is its default ±1e9 (a URDF continuous joint).
bool has_position_limit(const core::JointLimits& l) { return l.position_min > -1e8 || l.position_max < 1e8; }

std::int64_t seconds_to_ticks(double s, double period_s) {
  return s < 0.0 ? -1 : static_cast<std::int64_t>(std::llround(s / period_s));
}

}  // namespace

drivers::JointMapConfig load_joint_map_config(const RuntimeConfig& c) {
  if (!c.joint_bus_map_path.empty()) return drivers::load_joint_map(c.joint_bus_map_path);
  return drivers::parse_joint_map(c.joint_bus_map_yaml, c.source_file + " (joint_bus_map)");
}

Runtime::Impl::Impl(const RuntimeConfig& cfg, const RuntimeOptions& opt)
    : config(cfg),
      options(opt),
      model(load_model(cfg)),
      map(make_map(cfg, model)),
      controller(model, make_controller_config(cfg, model)),
      n(model.dof()),
      m(model.task_dim()),
      period_ns(cfg.loop.period_ns()),
      period_s(static_cast<double>(cfg.loop.period_ns()) * 1e-9),
      timing(cfg.loop.period_ns()),
      compute_hist(1.0, 5000),
      rings(std::make_unique<TelemetryRings>()),
      commands(std::make_unique<CommandRing>()),
      status(std::make_unique<StatusRing>()),
      producer(*rings),
      safety(&rings->events),
      watchdog(watchdog_limits(cfg, model)),
      limiter(limits_of(model), cfg.limits.torque_rate_Nm_s, static_cast<double>(cfg.loop.period_ns()) * 1e-9),
      hold_ws(model),
      hold_ldlt(model.dof()),
      hold_minv(core::JointMatrix::Identity(model.dof(), model.dof())) {
  link = std::make_unique<RobotLink>(config, map.config(), period_ns);
  for (int i = 0; i < n; ++i) tau_limit_Nm[static_cast<std::size_t>(i)] = model.joints[static_cast<std::size_t>(i)].limits.torque_max_Nm;
  connect_timeout_ticks = std::max<std::int64_t>(1, seconds_to_ticks(cfg.safety.connect_timeout_s, period_s));
  activate_after_ticks = seconds_to_ticks(cfg.loop.activate_after_s, period_s);
  fault_action_ticks = seconds_to_ticks(cfg.safety.fault_action_s, period_s);
  ramp_ticks = seconds_to_ticks(cfg.safety.shutdown_ramp_s, period_s);
  status_every_ticks = std::max<std::int64_t>(1, seconds_to_ticks(1.0 / opt.status_rate_hz, period_s));
  configured_direction = configured_disturbance_direction(cfg);
  if (configured_direction.size() != 0 && configured_direction.size() != m) {
    throw ConfigError(cfg.source_file + ": controller.disturbance_direction: " +
                      std::to_string(configured_direction.size()) + " entries; expected " + std::to_string(m));
  }
  clock = opt.lockstep ? static_cast<Clock*>(&virtual_clock) : static_cast<Clock*>(&real_clock);
  start_ns = clock->now_ns();
  schedule.emplace(*clock, period_ns, start_ns);

  // Every buffer the tick touches, at its final size.
  inputs.q_rad = core::JointVector::Zero(n);
  inputs.qd_rad_s = core::JointVector::Zero(n);
  inputs.tau_measured_Nm = core::JointVector::Zero(n);
  inputs.dt_s = period_s;
  stiffness_override = core::TaskMatrix::Zero(m, m);
  direction_override = core::TaskVector::Zero(m);
  sat_first_tick.fill(-1);
  if (map.frames_per_tick() > kTxFramesMax) {
    throw ConfigError(cfg.source_file + ": joint_bus_map: " + std::to_string(map.frames_per_tick()) +
                      " frames per tick; expected at most " + std::to_string(kTxFramesMax));
  }
  transition(Trigger::kStart, "drives enabled: sending enable frames, waiting for fresh feedback");
}

Runtime::Runtime(const RuntimeConfig& config, const RuntimeOptions& options)
    : impl_(std::make_unique<Impl>(config, options)) {}
Runtime::~Runtime() = default;

bool Runtime::tick() noexcept { return impl_->tick_once(); }
void Runtime::run() noexcept {
  while (impl_->tick_once()) {
  }
}
void Runtime::request_stop() noexcept { impl_->stop_requested.store(true, std::memory_order_relaxed); }
bool Runtime::stop_requested() const noexcept { return impl_->stop_requested.load(std::memory_order_relaxed); }

TelemetryRings& Runtime::telemetry_rings() noexcept { return *impl_->rings; }
CommandRing& Runtime::command_ring() noexcept { return *impl_->commands; }
StatusRing& Runtime::status_ring() noexcept { return *impl_->status; }
CommandLimits Runtime::command_limits() const {
  CommandLimits l;
  l.task_dim = impl_->m;
  l.stiffness = impl_->config.limits.stiffness;
  return l;
}

Mode Runtime::mode() const noexcept { return impl_->safety.mode(); }
std::uint64_t Runtime::ticks() const noexcept { return impl_->tick; }
double Runtime::period_s() const noexcept { return impl_->period_s; }
Clock& Runtime::clock() noexcept { return *impl_->clock; }
const RuntimeConfig& Runtime::config() const noexcept { return impl_->config; }
const core::RobotModel& Runtime::model() const noexcept { return impl_->model; }
const core::Controller& Runtime::controller() const noexcept { return impl_->controller; }
const drivers::JointBusMap& Runtime::joint_map() const noexcept { return impl_->map; }
RobotLink& Runtime::link() noexcept { return *impl_->link; }
const TickTiming& Runtime::timing() const noexcept { return impl_->timing; }
std::span<const double> Runtime::last_command_Nm() const noexcept {
  return {impl_->tau_prev.data(), static_cast<std::size_t>(impl_->n)};
}
std::span<const double> Runtime::measured_q_rad() const noexcept {
  return {impl_->q.data(), static_cast<std::size_t>(impl_->n)};
}

RunSummary Runtime::summary() const {
  const Impl& s = *impl_;
  RunSummary r;
  r.config = s.config.source_file;
  r.lockstep = s.options.lockstep;
  r.simulated = s.link->simulated();
  r.rate_hz = 1.0 / s.period_s;
  r.ticks = s.tick;
  r.deadline_misses = s.timing.deadline_misses();
  for (std::size_t i = 0; i < s.fault_count; ++i) {
    r.faults.push_back({s.faults[i].tick, std::string(s.faults[i].reason.view())});
  }
  r.faults_not_listed = s.faults_not_listed;
  r.final_mode = s.have_mode_at_stop ? s.mode_at_stop : s.safety.mode();
  r.end_mode = s.safety.mode();
  r.final_reason = std::string(s.last_reason.view());
  const auto pct = [](const TimingHistogram& h) {
    return PercentilesUs{h.percentile(50.0), h.percentile(99.0), h.max_us()};
  };
  r.wake_latency_us = pct(s.timing.wake_latency());
  r.step_us = pct(s.compute_hist);
  r.telemetry_dropped = s.rings->dropped();
  r.sigma_initial_m = s.sigma_initial;
  r.sigma_final_m = s.sigma_final;
  r.sfr_margin_initial_m = s.margin_initial;
  r.sfr_margin_final_m = s.margin_final;
  r.ee_error_max_m = s.ee_error_max;
  if (s.was_active) r.q_initial_rad.assign(s.q_initial.begin(), s.q_initial.begin() + s.n);
  if (s.was_active) r.q_final_rad.assign(s.q_final.begin(), s.q_final.begin() + s.n);
  const auto& out = s.controller.output();
  if (out.has_disturbance_direction) {
    for (int i = 0; i < out.disturbance_direction.size(); ++i) r.disturbance_direction.push_back(out.disturbance_direction[i]);
  }
  for (int i = 0; i < s.n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    r.saturations.push_back({i + 1, s.sat_ticks[k], s.sat_first_tick[k], s.sat_predicted_margin[k], s.sat_predicted_joint[k]});
  }
  r.active_ticks = s.active_ticks;
  for (int i = 0; i < s.n; ++i) {
    if (!has_position_limit(s.model.joints[static_cast<std::size_t>(i)].limits)) r.continuous_joints.push_back(i + 1);
  }
  if (s.options.recorder != nullptr) {
    r.can_frames_recorded = s.options.recorder->written();
    r.can_frames_dropped = s.options.recorder->dropped();
  }
  return r;
}

}  // namespace stiffrt::firmware_rt
