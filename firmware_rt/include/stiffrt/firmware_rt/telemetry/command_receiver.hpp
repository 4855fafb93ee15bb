#pragma once
// Non-RT command thread: subscribes to the command channel, decodes and
// validates each message (command_validation.hpp), passes accepted commands
// to the RT loop through a CommandRing and reports every command — accepted
// or rejected, with the reason — as an event on the telemetry side. Only
// started when lcm.command_channel_enabled is true.
#include <lcm/lcm-cpp.hpp>

#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

#include "stiffrt/firmware_rt/safety/command_validation.hpp"
#include "stiffrt/firmware_rt/telemetry/events.hpp"

namespace stiffrt::firmware_rt {

class CommandReceiver {
 public:
  // accepted: consumed by the RT loop; events: consumed by the telemetry
  // thread (TelemetryRings::command_events). All must outlive the receiver.
  CommandReceiver(lcm::LCM& lcm, const std::string& channel, CommandLimits limits, CommandRing& accepted,
                  EventRing& events);
  ~CommandReceiver();
  CommandReceiver(const CommandReceiver&) = delete;
  CommandReceiver& operator=(const CommandReceiver&) = delete;

  // Handles what arrives within timeout_ms (0: only what is already queued).
  // Returns the number of LCM messages dispatched (any channel of this instance).
  int poll(int timeout_ms);

  void start();  // thread: poll(20 ms) until stop()
  void stop();

  std::uint64_t accepted_count() const noexcept { return accepted_count_.load(std::memory_order_relaxed); }
  std::uint64_t rejected_count() const noexcept { return rejected_count_.load(std::memory_order_relaxed); }

 private:
  static void on_raw(const lcm_recv_buf_t* buffer, const char* channel, void* self);
  void on_message(const void* data, std::uint32_t size, const char* channel);
  void emit(EventKind kind, const std::string& text);

  lcm::LCM& lcm_;
  lcm_subscription_t* subscription_ = nullptr;
  CommandLimits limits_;
  CommandRing& accepted_;
  EventRing& events_;
  std::atomic<std::uint64_t> accepted_count_{0}, rejected_count_{0};
  std::atomic<bool> running_{false};
  std::thread thread_;
};

}  // namespace stiffrt::firmware_rt
