#include "stiffrt/firmware_rt/telemetry/telemetry_publisher.hpp"

#include <chrono>

#include "telemetry/lcm_conversions.hpp"
#include "stiffrt/firmware_rt/reporting/can_recorder.hpp"
#include "stiffrt/firmware_rt/telemetry/command_receiver.hpp"

namespace stiffrt::firmware_rt {

TelemetryPublisher::TelemetryPublisher(lcm::LCM* lcm, TelemetryRings& rings, ChannelNames channels)
    : lcm_(lcm), rings_(rings), channels_(std::move(channels)) {}

TelemetryPublisher::~TelemetryPublisher() { stop(); }

template <typename Message>
void TelemetryPublisher::send(const std::string& channel, const Message& message) {
  if (lcm_ == nullptr) {
    unpublished_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  if (lcm_->publish(channel, &message) == 0) {
    published_.fetch_add(1, std::memory_order_relaxed);
  } else {
    failures_.fetch_add(1, std::memory_order_relaxed);
  }
}

std::size_t TelemetryPublisher::drain_once() {
  std::size_t count = 0;
  // Events first: they are rare and matter most.
  // The loop's events first, so that the mode they carry is known before the
  // command thread's events are stamped with it: the command thread cannot
  // see the loop's mode, and left alone its events said "boot → boot".
  EventSample event;
  while (rings_.events.try_pop(event)) {
    loop_mode_ = event.mode;
    send(channels_.event, detail::to_lcm(event, event_seq_++));
    ++count;
  }
  while (rings_.command_events.try_pop(event)) {
    event.from_mode = loop_mode_;
    event.mode = loop_mode_;
    send(channels_.event, detail::to_lcm(event, event_seq_++));
    ++count;
  }
  TimingSample timing;
  while (rings_.timing.try_pop(timing)) {
    stiffrt_lcm::timing_stats m = detail::to_lcm(timing);
    m.telemetry_publish_failures = static_cast<std::int64_t>(failures_.load(std::memory_order_relaxed));
    if (const CanRecorder* r = recorder_.load(std::memory_order_acquire)) {
      m.can_record_written = static_cast<std::int64_t>(r->written());
      m.can_record_dropped = static_cast<std::int64_t>(r->dropped());
      m.can_record_write_errors = static_cast<std::int64_t>(r->write_errors());
    }
    if (const CommandReceiver* c = receiver_.load(std::memory_order_acquire)) {
      m.commands_accepted = static_cast<std::int64_t>(c->accepted_count());
      m.commands_rejected = static_cast<std::int64_t>(c->rejected_count());
    }
    send(channels_.timing, m);
    ++count;
  }
  JointStateSample joint;
  while (rings_.joint_state.try_pop(joint)) {
    loop_mode_ = joint.mode;
    send(channels_.joint_state, detail::to_lcm(joint));
    ++count;
  }
  CartesianStateSample cartesian;
  while (rings_.cartesian_state.try_pop(cartesian)) {
    send(channels_.cartesian_state, detail::to_lcm(cartesian));
    ++count;
  }
  return count;
}

void TelemetryPublisher::start() {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this] {
    while (running_.load(std::memory_order_acquire)) {
      if (drain_once() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    drain_once();
  });
}

void TelemetryPublisher::stop() {
  if (!running_.exchange(false)) return;
  if (thread_.joinable()) thread_.join();
}

}  // namespace stiffrt::firmware_rt
