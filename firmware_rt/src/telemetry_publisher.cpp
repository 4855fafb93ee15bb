#include "stiffrt/firmware_rt/telemetry_publisher.hpp"

#include <chrono>

#include "lcm_conversions.hpp"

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
  EventSample event;
  for (EventRing* ring : {&rings_.events, &rings_.command_events}) {
    while (ring->try_pop(event)) {
      send(channels_.event, detail::to_lcm(event, event_seq_++));
      ++count;
    }
  }
  TimingSample timing;
  while (rings_.timing.try_pop(timing)) {
    send(channels_.timing, detail::to_lcm(timing));
    ++count;
  }
  JointStateSample joint;
  while (rings_.joint_state.try_pop(joint)) {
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
