#pragma once
// The command path's own UDP receiver on the LCM group and port of a
// udpm:// URL. It hands out raw datagrams, never to liblcm (whose fragment
// reassembly a crafted datagram can crash, see lcm_datagram.hpp), and says
// for each whether it arrived on a loopback interface: the kernel puts only
// packets this host sent on `lo`, so that is "from this host" by
// construction (a spoofed 127.0.0.1 from outside is dropped as a martian
// and would arrive on the outside interface anyway).
#include <netinet/in.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace stiffrt::firmware_rt {

struct UdpmAddress {
  in_addr group{};
  std::uint16_t port = 0;  // host order
  int ttl = 0;
};

// udpm://GROUP:PORT?ttl=N (LCM's defaults 239.255.76.67, 7667, ttl 0 for
// what is left out); nullopt and why when the URL is not one.
std::optional<UdpmAddress> parse_udpm_url(const std::string& url, std::string& why);

struct CommandDatagram {
  std::span<const std::uint8_t> bytes;  // valid until the next receive()
  bool truncated = false;               // longer than the receive buffer
  bool from_loopback = false;           // arrived on a loopback interface
  sockaddr_in source{};
  int interface_index = 0;
};

// "10.0.0.2:40112 on veth0"
std::string describe_source(const CommandDatagram& datagram);

class CommandSocket {
 public:
  // Binds the group address and port (SO_REUSEADDR, like every LCM process
  // on the port) and joins the group on the default interface and on
  // loopback. Throws TelemetryStartError with the cause.
  explicit CommandSocket(const UdpmAddress& address);
  ~CommandSocket();
  CommandSocket(const CommandSocket&) = delete;
  CommandSocket& operator=(const CommandSocket&) = delete;

  // Waits up to timeout_ms (0: only what is queued) for one datagram.
  bool receive(int timeout_ms, CommandDatagram& out);

 private:
  bool is_loopback_interface(int index) const;
  int fd_ = -1;
  std::vector<std::uint8_t> buffer_;
  std::vector<int> loopback_indexes_;
};

// Sends datagrams to the group from one socket (one source port, as an LCM
// publisher does): via loopback when via_loopback (the only way an unsigned
// command is accepted), else the multicast route.
class GroupSender {
 public:
  GroupSender(const UdpmAddress& address, bool via_loopback);
  ~GroupSender();
  GroupSender(const GroupSender&) = delete;
  GroupSender& operator=(const GroupSender&) = delete;
  // "" or why it failed.
  std::string send(std::span<const std::uint8_t> datagram);

 private:
  UdpmAddress address_;
  int fd_ = -1;
  std::string setup_error_;
};

// One datagram from a socket of its own (the operator's tool).
std::string send_to_group(const UdpmAddress& address, std::span<const std::uint8_t> datagram, bool via_loopback);

}  // namespace stiffrt::firmware_rt
