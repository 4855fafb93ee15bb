#pragma once
// Non-RT telemetry thread: drains TelemetryRings and publishes each sample as
// its LCM message (joint_state, cartesian_state, timing_stats, event). With
// no LCM instance (running without telemetry) samples are drained and
// counted as unpublished so the rings never fill up.
//
// joint/cartesian/timing keep the sequence numbers the RT side stamped (a
// ring drop is a gap); events from both producers get one contiguous
// sequence here, and their drops are in dropped().
#include <lcm/lcm-cpp.hpp>

#include <atomic>
#include <cstdint>
#include <thread>

#include "stiffrt/firmware_rt/telemetry/channels.hpp"
#include "stiffrt/firmware_rt/telemetry/telemetry_samples.hpp"

namespace stiffrt::firmware_rt {

class CanRecorder;
class CommandReceiver;

class TelemetryPublisher {
 public:
  // lcm may be null. Neither lcm nor rings may go away before the publisher.
  TelemetryPublisher(lcm::LCM* lcm, TelemetryRings& rings, ChannelNames channels);
  ~TelemetryPublisher();
  TelemetryPublisher(const TelemetryPublisher&) = delete;
  TelemetryPublisher& operator=(const TelemetryPublisher&) = delete;

  // Publishes everything waiting in the rings; returns how many messages.
  std::size_t drain_once();

  // Background thread: drain, and when idle sleep ~1 ms (this is not the RT thread).
  void start();
  // Stops the thread after a final drain.
  void stop();

  std::uint64_t published() const noexcept { return published_.load(std::memory_order_relaxed); }
  std::uint64_t publish_failures() const noexcept { return failures_.load(std::memory_order_relaxed); }
  std::uint64_t unpublished() const noexcept { return unpublished_.load(std::memory_order_relaxed); }
  // Its counters go into every timing_stats message; set before start(),
  // the recorder outliving stop().
  void watch_recorder(const CanRecorder* recorder) noexcept { recorder_.store(recorder, std::memory_order_release); }
  // Its accepted/rejected counts, the same way (set before start()).
  void watch_commands(const CommandReceiver* receiver) noexcept {
    receiver_.store(receiver, std::memory_order_release);
  }
  std::uint64_t dropped() const noexcept { return rings_.dropped(); }

 private:
  template <typename Message>
  void send(const std::string& channel, const Message& message);

  lcm::LCM* lcm_;
  TelemetryRings& rings_;
  ChannelNames channels_;
  std::int64_t event_seq_ = 0;
  std::atomic<std::uint64_t> published_{0}, failures_{0}, unpublished_{0};
  std::atomic<const CanRecorder*> recorder_{nullptr};
  std::atomic<const CommandReceiver*> receiver_{nullptr};
  Mode loop_mode_ = Mode::kBoot;  // the loop's mode as its last event or joint state said
  std::atomic<bool> running_{false};
  std::thread thread_;
};

}  // namespace stiffrt::firmware_rt
