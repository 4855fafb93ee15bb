// A plain UDP socket on 127.0.0.1 that stands in for a bus peer the tests
// control: a broken peer sending junk, a flood, an intruder from another
// port. Binding it to the port a UdpBus expects its remote on makes its
// datagrams the peer's (the bus drops others as foreign). Header-only.
#pragma once
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>

namespace stiffrt::test_support {

class LoopbackUdpSocket {
 public:
  // Bound to 127.0.0.1:want (0: an ephemeral port); throws when it cannot be.
  explicit LoopbackUdpSocket(std::uint16_t want = 0) : fd_(::socket(AF_INET, SOCK_DGRAM, 0)) {
    sockaddr_in a = address(want);
    if (fd_ < 0 || ::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
      throw std::runtime_error("test setup: cannot bind a UDP socket to 127.0.0.1:" + std::to_string(want));
    }
    socklen_t len = sizeof a;
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
  }
  ~LoopbackUdpSocket() { close(); }
  LoopbackUdpSocket(const LoopbackUdpSocket&) = delete;
  LoopbackUdpSocket& operator=(const LoopbackUdpSocket&) = delete;

  int fd() const noexcept { return fd_; }
  std::uint16_t port() const noexcept { return port_; }

  // One datagram to 127.0.0.1:to; what sendto returned.
  ssize_t send_to(std::uint16_t to, std::span<const std::uint8_t> bytes) const {
    const sockaddr_in a = address(to);
    return ::sendto(fd_, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&a), sizeof a);
  }

  void close() noexcept {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  static sockaddr_in address(std::uint16_t port) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    return a;
  }

  int fd_;
  std::uint16_t port_ = 0;
};

}  // namespace stiffrt::test_support
