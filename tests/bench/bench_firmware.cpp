// Costs of the firmware_rt pieces the 1 kHz loop calls every tick (ring
// push/pop, timing record, state machine, schedule) and of the non-RT work
// (command validation, LCM conversion + publish). Asserts nothing.
#include <benchmark/benchmark.h>

#include <atomic>
#include <lcm/lcm-cpp.hpp>
#include <memory>
#include <stiffrt_lcm/command.hpp>
#include <thread>

#include "stiffrt/firmware_rt/tick/clock.hpp"
#include "stiffrt/firmware_rt/safety/command_validation.hpp"
#include "stiffrt/firmware_rt/safety/safety_state_machine.hpp"
#include "stiffrt/firmware_rt/tick/spsc_ring.hpp"
#include "stiffrt/firmware_rt/telemetry/telemetry_publisher.hpp"
#include "stiffrt/firmware_rt/tick/tick_timing.hpp"

namespace fw = stiffrt::firmware_rt;

static void BM_RingPushPopSameThread(benchmark::State& state) {
  auto ring = std::make_unique<fw::SpscRing<fw::JointStateSample, 1024>>();
  fw::JointStateSample sample, out;
  for (auto _ : state) {
    ring->try_push(sample);
    ring->try_pop(out);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_RingPushPopSameThread);

// Producer cost while another thread consumes (the RT side's real situation).
static void BM_RingPushWithConsumerThread(benchmark::State& state) {
  auto ring = std::make_unique<fw::SpscRing<std::uint64_t, 4096>>();
  std::atomic<bool> stop{false};
  std::thread consumer([&] {
    std::uint64_t v = 0;
    while (!stop.load(std::memory_order_relaxed)) ring->try_pop(v);
  });
  std::uint64_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(ring->try_push(i++));
  stop = true;
  consumer.join();
  state.counters["dropped"] = static_cast<double>(ring->dropped());
}
BENCHMARK(BM_RingPushWithConsumerThread);

static void BM_TickTimingRecord(benchmark::State& state) {
  fw::TickTiming timing(1'000'000);
  std::int64_t t = 0;
  for (auto _ : state) {
    timing.record(fw::PeriodicSchedule::Wake{t, t + 5'000 + (t & 0xFFF), 0}, t + 60'000);
    t += 1'000'000;
  }
}
BENCHMARK(BM_TickTimingRecord);

static void BM_TimingSummaryP99(benchmark::State& state) {
  fw::TickTiming timing(1'000'000);
  for (int i = 0; i < 100000; ++i) timing.record(fw::PeriodicSchedule::Wake{0, 1000LL * (i % 300), 0}, 50'000);
  for (auto _ : state) benchmark::DoNotOptimize(timing.summary());
}
BENCHMARK(BM_TimingSummaryP99);

static void BM_StateMachineRejectedRequest(benchmark::State& state) {
  auto events = std::make_unique<fw::EventRing>();
  fw::SafetyStateMachine sm(events.get());
  fw::EventSample e;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sm.handle(fw::Trigger::kReset, "bench", 0));
    events->try_pop(e);
  }
}
BENCHMARK(BM_StateMachineRejectedRequest);

static void BM_VirtualScheduleWaitNext(benchmark::State& state) {
  fw::VirtualClock clock;
  fw::PeriodicSchedule schedule(clock, 1'000'000, 0);
  for (auto _ : state) benchmark::DoNotOptimize(schedule.wait_next());
}
BENCHMARK(BM_VirtualScheduleWaitNext);

static void BM_ValidateStiffnessCommand6x6(benchmark::State& state) {
  stiffrt_lcm::command c;
  c.seq = 1;
  c.kind = stiffrt_lcm::command::KIND_SET_STIFFNESS;
  c.m = 6;
  c.stiffness.assign(6, std::vector<double>(6, 1.0));
  for (int i = 0; i < 6; ++i) c.stiffness[i][i] = 500.0;
  c.direction.assign(6, 0.0);
  fw::CommandLimits limits{6, {}};
  for (auto _ : state) benchmark::DoNotOptimize(fw::validate_command(c, limits));
}
BENCHMARK(BM_ValidateStiffnessCommand6x6);

// Telemetry thread cost per joint-state message, LCM encode + memq publish.
static void BM_PublishJointStateMemq(benchmark::State& state) {
  lcm::LCM lcm("memq://");
  auto rings = std::make_unique<fw::TelemetryRings>();
  fw::TelemetryProducer producer(*rings);
  fw::TelemetryPublisher publisher(&lcm, *rings, fw::ChannelNames::with_prefix("B_"));
  fw::JointStateSample j;
  j.n = 7;
  for (auto _ : state) {
    producer.push(j);
    publisher.drain_once();
    lcm.handleTimeout(0);  // drop the queued message (no subscriber)
  }
}
BENCHMARK(BM_PublishJointStateMemq);
