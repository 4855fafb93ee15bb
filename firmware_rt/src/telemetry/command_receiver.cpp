#include "stiffrt/firmware_rt/telemetry/command_receiver.hpp"

#include <cstdint>
#include <optional>
#include <stiffrt_lcm/command.hpp>

namespace stiffrt::firmware_rt {

CommandReceiver::CommandReceiver(lcm::LCM& lcm, const std::string& channel, CommandLimits limits,
                                 CommandRing& accepted, EventRing& events)
    : lcm_(lcm), limits_(limits), accepted_(accepted), events_(events) {
  // Raw subscription: we decode ourselves so that undecodable bytes are
  // reported as a rejected command instead of vanishing inside LCM. The C API
  // is used on purpose: GCC's UBSan miscompiles the pointer-to-member call in
  // lcm-cpp's subscribe(channel, &Class::method, object) (it then calls
  // through a null object), which would break the dev (sanitizer) build.
  subscription_ = lcm_subscribe(lcm_.getUnderlyingLCM(), channel.c_str(), &CommandReceiver::on_raw, this);
}

CommandReceiver::~CommandReceiver() {
  stop();
  if (subscription_ != nullptr) lcm_unsubscribe(lcm_.getUnderlyingLCM(), subscription_);
}

void CommandReceiver::on_raw(const lcm_recv_buf_t* buffer, const char* channel, void* self) {
  static_cast<CommandReceiver*>(self)->on_message(buffer->data, buffer->data_size, channel);
}

void CommandReceiver::emit(EventKind kind, const std::string& text) {
  EventSample event;
  event.tick = -1;
  event.kind = kind;
  event.reason.assign(text);
  events_.try_push(event);
}

namespace {

// The task dimension m as it stands in the bytes (after the 8-byte type hash,
// int64 seq and int8 kind; big endian), or nullopt when the message is too
// short to hold it. Read before decoding because lcm-gen's decoder resizes
// its vectors to m (and m x m) before it checks the length: a negative m
// throws std::length_error out of the LCM callback, and a huge one allocates
// gigabytes.
std::optional<std::int32_t> task_dim_in_bytes(const void* data, std::uint32_t size) {
  constexpr std::uint32_t kOffset = 8 + 8 + 1;
  if (size < kOffset + 4) return std::nullopt;
  const auto* b = static_cast<const std::uint8_t*>(data) + kOffset;
  const std::uint32_t u = (std::uint32_t{b[0]} << 24) | (std::uint32_t{b[1]} << 16) | (std::uint32_t{b[2]} << 8) | b[3];
  return static_cast<std::int32_t>(u);
}

}  // namespace

void CommandReceiver::on_message(const void* data, std::uint32_t size, const char* channel) {
  const auto reject_bytes = [&](const std::string& why) {
    rejected_count_.fetch_add(1, std::memory_order_relaxed);
    emit(EventKind::kRejectedCommand, std::string("command on ") + channel + " rejected: " + why);
  };
  const auto m = task_dim_in_bytes(data, size);
  if (m && (*m < 0 || *m > kMaxTaskDim)) {
    reject_bytes("task dimension m = " + std::to_string(*m) + " in the message; expected 0.." +
                 std::to_string(kMaxTaskDim));
    return;
  }
  stiffrt_lcm::command message;
  if (!m || message.decode(data, 0, static_cast<int>(size)) < 0) {
    reject_bytes("could not decode " + std::to_string(size) +
                 " bytes as stiffrt_lcm.command (wrong type or truncated)");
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
  int dispatched = 0;
  for (;;) {
    const int r = lcm_.handleTimeout(dispatched == 0 ? timeout_ms : 0);
    if (r <= 0) break;
    ++dispatched;
  }
  return dispatched;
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
