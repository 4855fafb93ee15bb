#include "stiffrt/firmware_rt/telemetry/telemetry_services.hpp"

#include "stiffrt/firmware_rt/telemetry/channels.hpp"

namespace stiffrt::firmware_rt {

TelemetryServices::TelemetryServices(LcmConfig config, const std::string& url_override, TelemetryRings& rings,
                                     CommandRing& commands, const CommandLimits& limits)
    : config_(std::move(config)) {
  if (!url_override.empty()) config_.url = url_override;
  start_ = start_lcm(config_);
  const ChannelNames channels = ChannelNames::with_prefix(config_.channel_prefix);
  publisher_ = std::make_unique<TelemetryPublisher>(start_.lcm.get(), rings, channels);
  if (config_.command_channel_enabled && start_.lcm) {
    receiver_ = std::make_unique<CommandReceiver>(*start_.lcm, channels.command, limits, commands, rings.command_events);
    publisher_->watch_commands(receiver_.get());  // stopped before the receiver goes (stop())
  }
}

TelemetryServices::~TelemetryServices() { stop(); }

void TelemetryServices::start() {
  publisher_->start();
  if (receiver_) receiver_->start();
}

void TelemetryServices::stop() {
  if (receiver_) receiver_->stop();
  if (publisher_) publisher_->stop();
}

}  // namespace stiffrt::firmware_rt
