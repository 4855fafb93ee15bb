#pragma once
// The non-RT side of a run's LCM traffic in one object: LCM started with a
// diagnosis (lcm_start.hpp), the telemetry publisher thread draining the
// runtime's rings, and — when lcm.command_channel_enabled — the command
// receiver thread feeding the runtime's command ring. Start-up may throw
// TelemetryStartError (cause and fix) unless lcm.allow_without_telemetry.
#include <memory>
#include <optional>
#include <string>

#include "stiffrt/firmware_rt/telemetry/command_receiver.hpp"
#include "stiffrt/firmware_rt/telemetry/lcm_start.hpp"
#include "stiffrt/firmware_rt/configuration/runtime_config.hpp"
#include "stiffrt/firmware_rt/telemetry/telemetry_publisher.hpp"

namespace stiffrt::firmware_rt {

class TelemetryServices {
 public:
  // url_override (--lcm-url) replaces lcm.url when not empty.
  TelemetryServices(LcmConfig config, const std::string& url_override, TelemetryRings& rings, CommandRing& commands,
                    const CommandLimits& limits);
  ~TelemetryServices();
  TelemetryServices(const TelemetryServices&) = delete;
  TelemetryServices& operator=(const TelemetryServices&) = delete;

  void start();  // both threads
  void stop();   // receiver first, then a final telemetry drain

  // Why LCM is off (empty when it runs).
  const std::string& warning() const noexcept { return start_.warning; }
  const std::string& url() const noexcept { return config_.url; }
  std::uint64_t published() const noexcept { return publisher_->published(); }
  std::uint64_t dropped() const noexcept { return publisher_->dropped(); }
  std::uint64_t publish_failures() const noexcept { return publisher_->publish_failures(); }
  std::uint64_t unpublished() const noexcept { return publisher_->unpublished(); }
  std::uint64_t commands_accepted() const noexcept { return receiver_ ? receiver_->accepted_count() : 0; }
  std::uint64_t commands_rejected() const noexcept { return receiver_ ? receiver_->rejected_count() : 0; }
  // Counters the publisher adds to every timing_stats message (the CAN
  // recorder's); the watched object must outlive the services' threads.
  void watch_recorder(const CanRecorder* recorder) noexcept { publisher_->watch_recorder(recorder); }
  bool commands_enabled() const noexcept { return receiver_ != nullptr; }

 private:
  LcmConfig config_;
  LcmStart start_;
  std::unique_ptr<TelemetryPublisher> publisher_;
  std::unique_ptr<CommandReceiver> receiver_;
};

}  // namespace stiffrt::firmware_rt
