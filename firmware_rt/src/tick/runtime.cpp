// Runtime: the public face of the pipeline (runtime_pipeline.hpp) —
// start-up, accessors and the summary.
#include "stiffrt/firmware_rt/tick/runtime.hpp"

#include <string>

#include "tick/runtime_pipeline.hpp"
#include "stiffrt/firmware_rt/reporting/can_recorder.hpp"
#include "stiffrt/firmware_rt/safety/feedback_integrity.hpp"

namespace stiffrt::firmware_rt {

Runtime::Runtime(const RuntimeConfig& config, const RuntimeOptions& options)
    : pipeline_(std::make_unique<Pipeline>(config, options)) {}
Runtime::~Runtime() = default;

bool Runtime::tick() noexcept { return pipeline_->tick_once(); }
void Runtime::run() noexcept {
  while (pipeline_->tick_once()) {
  }
}
void Runtime::request_stop() noexcept { pipeline_->safety.request_stop(); }
bool Runtime::stop_requested() const noexcept { return pipeline_->safety.stop_requested(); }

TelemetryRings& Runtime::telemetry_rings() noexcept { return *pipeline_->rings; }
CommandRing& Runtime::command_ring() noexcept { return *pipeline_->commands; }
StatusRing& Runtime::status_ring() noexcept { return *pipeline_->status; }
CommandLimits Runtime::command_limits() const {
  CommandLimits l;
  l.task_dim = pipeline_->model.task_dim();
  l.stiffness = pipeline_->config.limits.stiffness;
  return l;
}

Mode Runtime::mode() const noexcept { return pipeline_->safety.mode(); }
std::uint64_t Runtime::ticks() const noexcept { return pipeline_->tick; }
double Runtime::period_s() const noexcept { return static_cast<double>(pipeline_->period_ns) * 1e-9; }
Clock& Runtime::clock() noexcept { return *pipeline_->clock; }
const RuntimeConfig& Runtime::config() const noexcept { return pipeline_->config; }
const core::RobotModel& Runtime::model() const noexcept { return pipeline_->model; }
const core::Controller& Runtime::controller() const noexcept { return pipeline_->controller; }
const drivers::JointBusMap& Runtime::joint_map() const noexcept { return pipeline_->map; }
RobotLink& Runtime::link() noexcept { return *pipeline_->link; }
const TickTiming& Runtime::timing() const noexcept { return pipeline_->observe.timing(); }
std::span<const double> Runtime::last_command_Nm() const noexcept { return pipeline_->act.last_sent_Nm(); }
std::span<const double> Runtime::measured_q_rad() const noexcept {
  return {pipeline_->record.inputs.q_rad.data(), static_cast<std::size_t>(pipeline_->model.dof())};
}

std::string Runtime::start_refusal() const {
  const SafetyStage& s = pipeline_->safety;
  if (!s.start_refused()) return {};
  return describe_stiffness_refusal(pipeline_->config, pipeline_->controller, s.stiffness_in_force(),
                                    s.start_refusal_pose());
}

RunSummary Runtime::summary() const {
  const Pipeline& p = *pipeline_;
  RunSummary r;
  r.config = p.config.source_file;
  r.lockstep = p.options.lockstep;
  r.simulated = p.link->simulated();
  r.rate_hz = 1.0 / (static_cast<double>(p.period_ns) * 1e-9);
  r.ticks = p.tick;
  r.deadline_misses = p.observe.timing().deadline_misses();
  const FaultLog& faults = p.safety.faults();
  for (std::size_t i = 0; i < faults.count; ++i) {
    r.faults.push_back({faults.entries[i].tick, std::string(faults.entries[i].reason.view())});
  }
  r.faults_not_listed = faults.not_listed;
  r.final_mode = p.safety.mode_at_stop().value_or(p.safety.mode());
  r.end_mode = p.safety.mode();
  r.final_reason = std::string(p.safety.last_reason());
  const auto pct = [](const TimingHistogram& h) {
    return PercentilesUs{h.percentile(50.0), h.percentile(99.0), h.max_us()};
  };
  r.wake_latency_us = pct(p.observe.timing().wake_latency());
  r.step_us = pct(p.observe.compute_time());
  r.telemetry_dropped = p.rings->dropped();
  p.observe.statistics().fill(r);
  r.reanchor_bound_Nm = p.controller.config().reanchor_bound_Nm;
  r.stiffness_refused = p.safety.stiffness_refused();
  r.start_refusal = start_refusal();
  // The buses' and the joint map's input-integrity counters (the loop has
  // stopped, or the caller ticks it: read from the loop's thread).
  const FeedbackIntegrity integrity = feedback_integrity(p.map, p.link->buses());
  r.bus_rx_foreign = integrity.bus_rx_foreign;
  r.bus_rx_malformed = integrity.bus_rx_malformed;
  r.drive_error_replies = integrity.drive_error_replies;
  r.drive_over_temperature_replies = integrity.drive_over_temperature_replies;
  for (std::size_t j = 0; j < p.map.joint_count(); ++j) {
    const drivers::JointFeedback& f = p.map.feedback(j);
    if (f.received && f.has_status) {
      r.drive_temperatures.push_back({static_cast<int>(j) + 1, f.has_rotor_temperature, f.temperature_C,
                                      p.map.counters(j).max_temperature_C, f.rotor_temperature_C,
                                      p.map.counters(j).max_rotor_temperature_C});
    }
    r.feedback_position_jumps.push_back(p.map.counters(j).position_jumps);
    r.feedback_excess_replies.push_back(p.map.counters(j).excess_replies);
  }
  const auto& out = p.controller.output();
  if (out.has_disturbance_direction) {
    for (int i = 0; i < out.disturbance_direction.size(); ++i) r.disturbance_direction.push_back(out.disturbance_direction[i]);
  }
  // A joint without position limits (a URDF continuous joint: the model's
  // default of +-1e9 rad) never faults on position; the summary names it.
  for (int i = 0; i < p.model.dof(); ++i) {
    const core::JointLimits& l = p.model.joints[static_cast<std::size_t>(i)].limits;
    if (l.position_min <= -1e8 && l.position_max >= 1e8) r.continuous_joints.push_back(i + 1);
  }
  if (p.options.recorder != nullptr) {
    r.can_frames_recorded = p.options.recorder->written();
    r.can_frames_dropped = p.options.recorder->dropped();
  }
  return r;
}

}  // namespace stiffrt::firmware_rt
