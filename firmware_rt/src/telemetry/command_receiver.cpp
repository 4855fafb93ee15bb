#include "stiffrt/firmware_rt/telemetry/command_receiver.hpp"

#include <time.h>

#include <cstdint>
#include <optional>
#include <stiffrt_lcm/command.hpp>

#include "stiffrt/firmware_rt/telemetry/lcm_datagram.hpp"

namespace stiffrt::firmware_rt {

namespace {

std::int64_t realtime_now_ns() {
  timespec t{};
  clock_gettime(CLOCK_REALTIME, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1000000000 + t.tv_nsec;
}

std::optional<CommandAuthenticator> make_authenticator(const CommandPolicy& policy) {
  if (policy.keys.empty()) return std::nullopt;
  return CommandAuthenticator(policy.keys, realtime_now_ns(), static_cast<std::int64_t>(policy.max_clock_ahead_s * 1e9));
}

// The task dimension m as it stands in the bytes (after the 8-byte type hash,
// int64 seq and int8 kind; big endian), or nullopt when the message is too
// short to hold it. Read before decoding because lcm-gen's decoder resizes
// its vectors to m (and m x m) before it checks the length: a negative m
// throws std::length_error out of the LCM callback, and a huge one allocates
// gigabytes.
std::optional<std::int32_t> task_dim_in_bytes(std::span<const std::uint8_t> bytes) {
  constexpr std::size_t kOffset = 8 + 8 + 1;
  if (bytes.size() < kOffset + 4) return std::nullopt;
  const auto* b = bytes.data() + kOffset;
  const std::uint32_t u = (std::uint32_t{b[0]} << 24) | (std::uint32_t{b[1]} << 16) | (std::uint32_t{b[2]} << 8) | b[3];
  return static_cast<std::int32_t>(u);
}

// Receives per poll() call at most this many datagrams, so that stop() is
// answered within one batch even under a flood.
constexpr int kDatagramsPerPoll = 256;

constexpr int kRefusalEventsPerSecond = 10;

}  // namespace

CommandReceiver::CommandReceiver(lcm::LCM& lcm, const std::string& channel, CommandLimits limits,
                                 CommandRing& accepted, EventRing& events, CommandPolicy policy)
    : lcm_(&lcm), channel_(channel), limits_(limits), accepted_(accepted), events_(events),
      policy_(std::move(policy)), authenticator_(make_authenticator(policy_)) {
  // Raw subscription: we decode ourselves so that undecodable bytes are
  // reported as a rejected command instead of vanishing inside LCM. The C API
  // is used on purpose: GCC's UBSan miscompiles the pointer-to-member call in
  // lcm-cpp's subscribe(channel, &Class::method, object) (it then calls
  // through a null object), which would break the dev (sanitizer) build.
  subscription_ = lcm_subscribe(lcm_->getUnderlyingLCM(), channel.c_str(), &CommandReceiver::on_raw, this);
}

CommandReceiver::CommandReceiver(std::unique_ptr<CommandSocket> socket, const std::string& channel,
                                 CommandLimits limits, CommandRing& accepted, EventRing& events, CommandPolicy policy)
    : socket_(std::move(socket)), channel_(channel), limits_(limits), accepted_(accepted), events_(events),
      policy_(std::move(policy)), authenticator_(make_authenticator(policy_)) {}

CommandReceiver::~CommandReceiver() {
  stop();
  if (subscription_ != nullptr) lcm_unsubscribe(lcm_->getUnderlyingLCM(), subscription_);
}

void CommandReceiver::on_raw(const lcm_recv_buf_t* buffer, const char* channel, void* self) {
  const std::span<const std::uint8_t> bytes(static_cast<const std::uint8_t*>(buffer->data), buffer->data_size);
  static_cast<CommandReceiver*>(self)->on_message(bytes, channel, CommandOrigin{true, "this process (memq)"});
}

void CommandReceiver::emit(EventKind kind, const std::string& text) {
  EventSample event;
  event.tick = -1;
  event.kind = kind;
  event.reason.assign(text);
  events_.try_push(event);
}

// Every refusal is counted; at most kRefusalEventsPerSecond of them become
// events, so that a flood from the network is not amplified onto the
// event channel (the counter on timing_stats still shows all of them).
void CommandReceiver::refuse(const std::string& text) {
  refused_count_.fetch_add(1, std::memory_order_relaxed);
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  if (now.tv_sec != refusal_second_) {
    refusal_second_ = now.tv_sec;
    refusal_events_this_second_ = 0;
  }
  if (refusal_events_this_second_ >= kRefusalEventsPerSecond) return;
  ++refusal_events_this_second_;
  emit(EventKind::kRejectedCommand, text);
}

void CommandReceiver::handle_datagram(const CommandDatagram& datagram) {
  const LcmDatagram d = parse_lcm_datagram(datagram.bytes);
  if (datagram.truncated || d.verdict != DatagramVerdict::kMessage) {
    // Counted, not reported one by one: a flood must not flood the events.
    malformed_datagrams_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  if (d.channel != channel_) return;  // telemetry and other LCM traffic on the group
  on_message(d.payload, channel_.c_str(), CommandOrigin{datagram.from_loopback, describe_source(datagram)});
}

// Who sent it decides whether it is read at all: a signed command must
// carry a valid tag and a new counter; an unsigned one is read only from
// this host, and only when the site allows that.
void CommandReceiver::on_message(std::span<const std::uint8_t> bytes, const char* channel, const CommandOrigin& origin) {
  const std::string head = std::string("command on ") + channel + " from " + origin.description + " refused: ";
  if (has_signed_command_hash(bytes)) {
    if (!authenticator_) {
      refuse(head + "signed, but no lcm.command_key_file is configured");
      return;
    }
    const auto verdict = authenticator_->check(bytes, channel, realtime_now_ns());
    if (!verdict.accepted) {
      refuse(head + verdict.refusal);
      return;
    }
    decode_and_queue(verdict.command, channel);
    return;
  }
  if (!origin.local) {
    refuse(head + "unsigned, from another host (only commands signed with a key of lcm.command_key_file are "
                  "accepted from the network)");
    return;
  }
  if (!policy_.unsigned_from_loopback) {
    refuse(head + "unsigned (lcm.command_unsigned_from_loopback is false: every command must be signed)");
    return;
  }
  decode_and_queue(bytes, channel);
}

void CommandReceiver::decode_and_queue(std::span<const std::uint8_t> bytes, const char* channel) {
  const auto reject_bytes = [&](const std::string& why) {
    rejected_count_.fetch_add(1, std::memory_order_relaxed);
    emit(EventKind::kRejectedCommand, std::string("command on ") + channel + " rejected: " + why);
  };
  const auto size = bytes.size();
  const auto m = task_dim_in_bytes(bytes);
  if (m && (*m < 0 || *m > kMaxTaskDim)) {
    reject_bytes("task dimension m = " + std::to_string(*m) + " in the message; expected 0.." +
                 std::to_string(kMaxTaskDim));
    return;
  }
  stiffrt_lcm::command message;
  if (!m || message.decode(bytes.data(), 0, static_cast<int>(size)) < 0) {
    reject_bytes("could not decode " + std::to_string(size) + " bytes as stiffrt_lcm.command (wrong type or truncated)");
    return;
  }
  if (message.getEncodedSize() != static_cast<int>(size)) {
    reject_bytes(std::to_string(size) + " bytes, but a stiffrt_lcm.command with m = " + std::to_string(message.m) +
                 " has " + std::to_string(message.getEncodedSize()) + " (wrong type or trailing bytes)");
    return;
  }
  const CommandCheck check = validate_command(message, limits_);
  if (!check.accepted) {
    rejected_count_.fetch_add(1, std::memory_order_relaxed);
    emit(EventKind::kRejectedCommand, check.rejection);
    return;
  }
  if (!accepted_.try_push(check.command)) {
    rejected_count_.fetch_add(1, std::memory_order_relaxed);
    emit(EventKind::kRejectedCommand, "command seq " + std::to_string(message.seq) +
                                          " rejected: the RT loop's command ring is full (" +
                                          std::to_string(kCommandRingCapacity) + " pending)");
    return;
  }
  accepted_count_.fetch_add(1, std::memory_order_relaxed);
  emit(EventKind::kAcceptedCommand, "command seq " + std::to_string(message.seq) + " (" +
                                        to_string(check.command.kind) + ") accepted");
}

int CommandReceiver::poll(int timeout_ms) {
  int handled = 0;
  if (socket_) {
    CommandDatagram datagram;
    while (handled < kDatagramsPerPoll && socket_->receive(handled == 0 ? timeout_ms : 0, datagram)) {
      handle_datagram(datagram);
      ++handled;
    }
    return handled;
  }
  for (;;) {
    const int r = lcm_->handleTimeout(handled == 0 ? timeout_ms : 0);
    if (r <= 0) break;
    ++handled;
  }
  return handled;
}

void CommandReceiver::start() {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this] {
    while (running_.load(std::memory_order_acquire)) poll(20);
  });
}

void CommandReceiver::stop() {
  if (!running_.exchange(false)) return;
  if (thread_.joinable()) thread_.join();
}

}  // namespace stiffrt::firmware_rt
