#include "stiffrt/firmware_rt/telemetry/telemetry_services.hpp"

#include "stiffrt/firmware_rt/telemetry/channels.hpp"
#include "stiffrt/firmware_rt/telemetry/command_auth.hpp"
#include "stiffrt/firmware_rt/telemetry/command_socket.hpp"

namespace stiffrt::firmware_rt {

namespace {

CommandPolicy command_policy(const LcmConfig& config) {
  CommandPolicy policy;
  policy.unsigned_from_loopback = config.command_unsigned_from_loopback;
  policy.max_clock_ahead_s = config.command_max_clock_ahead_s;
  if (!config.command_key_file.empty()) {
    try {
      policy.keys = load_command_keys(config.command_key_file);
    } catch (const CommandKeyError& e) {
      throw TelemetryStartError(std::string("lcm.command_key_file: ") + e.what());
    }
  }
  return policy;
}

bool is_memq(const std::string& url) { return url.rfind("memq://", 0) == 0; }

UdpmAddress command_address(const std::string& url) {
  std::string why;
  const auto address = parse_udpm_url(url, why);
  if (!address) {
    throw TelemetryStartError("lcm.command_channel_enabled: commands are received only on a udpm:// or memq:// URL; " +
                              why);
  }
  return *address;
}

// udpm: the receiver's own socket on the group (liblcm never receives);
// memq: liblcm in-process. Other providers would hand network bytes to
// liblcm, so the command channel refuses them.
std::unique_ptr<CommandReceiver> make_receiver(const LcmConfig& config, lcm::LCM& lcm, const std::string& channel,
                                               const CommandLimits& limits, CommandRing& commands, EventRing& events) {
  CommandPolicy policy = command_policy(config);
  if (is_memq(config.url)) {
    return std::make_unique<CommandReceiver>(lcm, channel, limits, commands, events, std::move(policy));
  }
  return std::make_unique<CommandReceiver>(std::make_unique<CommandSocket>(command_address(config.url)), channel, limits,
                                           commands, events, std::move(policy));
}

}  // namespace

TelemetryServices::TelemetryServices(LcmConfig config, const std::string& url_override, TelemetryRings& rings,
                                     CommandRing& commands, const CommandLimits& limits)
    : config_(std::move(config)) {
  if (!url_override.empty()) config_.url = url_override;
  // Before LCM starts: its failure on another provider must not hide why
  // commands cannot be read there.
  if (config_.command_channel_enabled && !is_memq(config_.url)) command_address(config_.url);
  start_ = start_lcm(config_);
  const ChannelNames channels = ChannelNames::with_prefix(config_.channel_prefix);
  publisher_ = std::make_unique<TelemetryPublisher>(start_.lcm.get(), rings, channels);
  if (config_.command_channel_enabled && start_.lcm) {
    receiver_ = make_receiver(config_, *start_.lcm, channels.command, limits, commands, rings.command_events);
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
