#pragma once
// What a Runtime is made of: the robot model, the joint map, the link to
// the robot, the controller, the loop clock and the rings the non-RT threads
// serve (shared resources, constant in size after start-up), and the five
// stages of a tick, each owning its state (see tick_once):
//
//   read → safety → control → (safety review) → act → (safety close) → observe
//
// The safety stage runs three times a tick, each time on what the stage
// above it wrote: it is the only stage that changes the mode, and no stage
// calls another (docs/architecture.md, "One tick, top to bottom").
//
// fed by one TickRecord. Every member is sized in the constructor; nothing
// grows afterwards.
#include <memory>
#include <optional>

#include "tick/stages/act_stage.hpp"
#include "tick/stages/control_stage.hpp"
#include "tick/stages/observe_stage.hpp"
#include "tick/stages/read_stage.hpp"
#include "tick/stages/safety_stage.hpp"
#include "stiffrt/core/control/controller.hpp"
#include "stiffrt/drivers/joint_map/joint_bus_map.hpp"
#include "stiffrt/firmware_rt/tick/clock.hpp"
#include "stiffrt/firmware_rt/tick/robot_link.hpp"
#include "stiffrt/firmware_rt/tick/runtime.hpp"
#include "tick/tick_record.hpp"

namespace stiffrt::firmware_rt {

struct Runtime::Pipeline {
  Pipeline(const RuntimeConfig& config, const RuntimeOptions& options);

  // One period: wait for the deadline, then the five stages. RT-safe.
  bool tick_once() noexcept;

  // --- shared resources
  RuntimeConfig config;
  RuntimeOptions options;
  core::RobotModel model;
  drivers::JointBusMap map;
  core::Controller controller;
  std::unique_ptr<RobotLink> link;
  std::unique_ptr<TelemetryRings> rings;
  std::unique_ptr<CommandRing> commands;
  std::unique_ptr<StatusRing> status;

  // --- the loop clock
  std::int64_t period_ns = 0;
  MonotonicClock real_clock;
  VirtualClock virtual_clock;
  Clock* clock = nullptr;
  std::optional<PeriodicSchedule> schedule;
  std::int64_t start_ns = 0;
  std::uint64_t tick = 0;  // ticks run so far

  // --- the tick (stages in construction order; tick_once runs them in pipeline order)
  TickRecord record;
  ObserveStage observe;
  ActStage act;  // before safety: the safety stage reads the torque last sent (fault torque)
  SafetyStage safety;
  ControlStage control;
  ReadStage read;
};

}  // namespace stiffrt::firmware_rt
