#pragma once
// Non-RT command thread: receives the command channel, decides whether the
// sender may command the robot (telemetry/command_auth.hpp), decodes and
// validates each command (command_validation.hpp), passes accepted commands
// to the RT loop through a CommandRing and reports every command — accepted,
// rejected or refused, with the reason — as an event on the telemetry side.
// Only started when lcm.command_channel_enabled is true.
//
// Two transports. On udpm:// the receiver reads the group with a socket of
// its own (telemetry/command_socket.hpp) and accepts only complete LCM small
// messages: liblcm never sees a byte from the network (its 1.3.1 fragment
// reassembly can be crashed by one crafted datagram). On memq:// (one
// process: tests, fuzzing) it subscribes through liblcm, and the sender is
// this process.
#include <lcm/lcm-cpp.hpp>

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "stiffrt/firmware_rt/safety/command_validation.hpp"
#include "stiffrt/firmware_rt/telemetry/events.hpp"
#include "stiffrt/firmware_rt/telemetry/command_auth.hpp"
#include "stiffrt/firmware_rt/telemetry/command_socket.hpp"

namespace stiffrt::firmware_rt {

// Who may command (lcm.command_* in the config).
struct CommandPolicy {
  // Unsigned commands from this host (loopback; memq: this process).
  bool unsigned_from_loopback = true;
  // Keys for signed commands; empty: signed commands are refused too.
  std::vector<CommandKey> keys;
  double max_clock_ahead_s = 10.0;
};

// Where a message came from, as the transport knows it.
struct CommandOrigin {
  bool local = false;       // this host (loopback) or this process (memq)
  std::string description;  // for refusals: "10.0.0.2:40112 on veth0"
};

class CommandReceiver {
 public:
  // accepted: consumed by the RT loop; events: consumed by the telemetry
  // thread (TelemetryRings::command_events). All must outlive the receiver.
  // In-process transport (memq://): lcm delivers, the sender is local.
  CommandReceiver(lcm::LCM& lcm, const std::string& channel, CommandLimits limits, CommandRing& accepted,
                  EventRing& events, CommandPolicy policy = {});
  // Network transport (udpm://): the receiver's own socket.
  CommandReceiver(std::unique_ptr<CommandSocket> socket, const std::string& channel, CommandLimits limits,
                  CommandRing& accepted, EventRing& events, CommandPolicy policy = {});
  ~CommandReceiver();
  CommandReceiver(const CommandReceiver&) = delete;
  CommandReceiver& operator=(const CommandReceiver&) = delete;

  // Handles what arrives within timeout_ms (0: only what is already queued).
  // Returns the number of messages (memq) or datagrams (udpm) handled.
  int poll(int timeout_ms);

  void start();  // thread: poll(20 ms) until stop()
  void stop();

  // One datagram as the socket received it (poll() calls this; the fuzz
  // target too, where it cannot open a network namespace).
  void handle_datagram(const CommandDatagram& datagram);
  // One command message as it arrived (the transports call this; tests too).
  void on_message(std::span<const std::uint8_t> bytes, const char* channel, const CommandOrigin& origin);

  std::uint64_t accepted_count() const noexcept { return accepted_count_.load(std::memory_order_relaxed); }
  // Well-formed and from an allowed sender, but an invalid command.
  std::uint64_t rejected_count() const noexcept { return rejected_count_.load(std::memory_order_relaxed); }
  // Not from an allowed sender: unsigned from the network, unknown key, bad
  // signature, replayed or stale counter.
  std::uint64_t refused_count() const noexcept { return refused_count_.load(std::memory_order_relaxed); }
  // Datagrams on the command group/port that are not a complete LCM small
  // message (fragments, truncated, oversize, bad magic or channel).
  std::uint64_t malformed_datagram_count() const noexcept {
    return malformed_datagrams_.load(std::memory_order_relaxed);
  }

 private:
  static void on_raw(const lcm_recv_buf_t* buffer, const char* channel, void* self);
  void decode_and_queue(std::span<const std::uint8_t> bytes, const char* channel);
  void emit(EventKind kind, const std::string& text);
  void refuse(const std::string& text);

  lcm::LCM* lcm_ = nullptr;
  lcm_subscription_t* subscription_ = nullptr;
  std::unique_ptr<CommandSocket> socket_;
  std::string channel_;
  CommandLimits limits_;
  CommandRing& accepted_;
  EventRing& events_;
  CommandPolicy policy_;
  std::optional<CommandAuthenticator> authenticator_;
  std::atomic<std::uint64_t> accepted_count_{0}, rejected_count_{0}, refused_count_{0}, malformed_datagrams_{0};
  std::int64_t refusal_second_ = -1;  // CLOCK_MONOTONIC second of the last refusal event
  int refusal_events_this_second_ = 0;
  std::atomic<bool> running_{false};
  std::thread thread_;
};

}  // namespace stiffrt::firmware_rt
