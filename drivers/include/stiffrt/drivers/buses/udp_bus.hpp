#pragma once
// A CAN bus carried in cannelloni packets over UDP, so that a simulator in
// another process (or a cannelloni bridge to a real bus) is just another bus.
// One frame per datagram on send (lowest latency); any number per datagram on
// receive. Non-blocking; no allocation after construction.
//
// Only the configured peer is heard: a socket filter (classic BPF, attached
// before bind) makes the kernel drop every datagram from another address or
// port before it takes room in the receive buffer, so a flood of foreign
// datagrams cannot crowd out the peer's replies. The socket's drop counter
// (SO_MEMINFO) is read on every receive(): new drops count as rx_foreign,
// or as rx_overflow when the queue is at least half full then (only the
// peer can fill it, so those are its datagrams lost to a full buffer; the
// split is by that state, not per datagram). One receive() reads
// at most kMaxDatagramsPerReceive datagrams, so not even the peer can hold
// the tick in it. Packets with more frames than rx_capacity count as
// rx_overflow; the peer's datagrams lost on the way (or to a full buffer)
// show as sequence_gaps().
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <netinet/in.h>

#include "stiffrt/drivers/buses/bus_error.hpp"
#include "stiffrt/drivers/buses/can_bus.hpp"

namespace stiffrt::drivers {

inline constexpr std::size_t kMaxDatagramsPerReceive = 64;

struct UdpBusOptions {
  std::string local_host = "127.0.0.1";
  std::uint16_t local_port = 0;      // 0: any free port (see local_port())
  std::string remote_host = "127.0.0.1";
  std::uint16_t remote_port = 0;
  bool fd = true;                    // accept/send CAN FD frames
  std::size_t rx_capacity = 512;     // frames decoded but not yet handed out
  std::uint32_t tx_retry_budget = 8;
  int socket_rx_buffer_bytes = 0;    // SO_RCVBUF; 0 keeps the system default
};

class UdpBus final : public CanBus {
 public:
  // Start-up: throws BusOpenError with the address and the cause.
  explicit UdpBus(UdpBusOptions options);
  ~UdpBus() override;

  SendStatus send(const CanFrame& frame) noexcept override;
  std::size_t receive(std::span<CanFrame> out) noexcept override;
  const BusStats& stats() const noexcept override { return stats_; }
  bool fd_enabled() const noexcept override { return options_.fd; }
  std::string_view name() const noexcept override { return name_; }
  std::uint16_t local_port() const noexcept { return bound_port_; }
  // The socket, for poll()/epoll in non-real-time code (never read from it).
  int native_handle() const noexcept { return fd_; }
  // Packets whose sequence number skipped ahead (lost datagrams on the way).
  std::uint64_t sequence_gaps() const noexcept { return sequence_gaps_; }

 private:
  UdpBusOptions options_;
  std::string name_;
  int fd_ = -1;
  sockaddr_in remote_{};
  std::uint16_t bound_port_ = 0;
  std::uint8_t tx_sequence_ = 0;
  bool have_rx_sequence_ = false;
  std::uint8_t rx_sequence_ = 0;
  std::uint64_t sequence_gaps_ = 0;
  std::uint32_t kernel_drops_seen_ = 0;
  std::vector<CanFrame> pending_;    // fixed capacity; frames of a decoded packet not yet read
  std::size_t pending_head_ = 0;
  std::size_t pending_count_ = 0;
  std::vector<std::uint8_t> packet_; // one datagram (65535 bytes)
  BusStats stats_;
};

}  // namespace stiffrt::drivers
