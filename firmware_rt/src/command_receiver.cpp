#include "stiffrt/firmware_rt/command_receiver.hpp"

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

void CommandReceiver::on_message(const void* data, std::uint32_t size, const char* channel) {
  stiffrt_lcm::command message;
  if (message.decode(data, 0, static_cast<int>(size)) < 0) {
    rejected_count_.fetch_add(1, std::memory_order_relaxed);
    emit(EventKind::kRejectedCommand, std::string("command on ") + channel + " rejected: could not decode " +
                                          std::to_string(size) +
                                          " bytes as stiffrt_lcm.command (wrong type or truncated)");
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
