#include "stiffrt/firmware_rt/telemetry/command_socket.hpp"

#include <arpa/inet.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <regex>

#include "stiffrt/firmware_rt/telemetry/lcm_start.hpp"

namespace stiffrt::firmware_rt {

namespace {

// Large enough for any UDP datagram, so an oversize one is seen whole
// (and refused by size) instead of silently cut.
constexpr std::size_t kReceiveBufferBytes = 65536;

std::vector<int> loopback_interface_indexes() {
  std::vector<int> indexes;
  struct if_nameindex* names = if_nameindex();
  if (names == nullptr) return indexes;
  const int probe = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  for (struct if_nameindex* n = names; probe >= 0 && n->if_index != 0; ++n) {
    ifreq request{};
    std::strncpy(request.ifr_name, n->if_name, IFNAMSIZ - 1);
    if (ioctl(probe, SIOCGIFFLAGS, &request) == 0 && (request.ifr_flags & IFF_LOOPBACK) != 0) {
      indexes.push_back(static_cast<int>(n->if_index));
    }
  }
  if (probe >= 0) close(probe);
  if_freenameindex(names);
  return indexes;
}

[[noreturn]] void fail(const UdpmAddress& a, const std::string& what) {
  char group[INET_ADDRSTRLEN] = "?";
  inet_ntop(AF_INET, &a.group, group, sizeof group);
  throw TelemetryStartError("command receiver on " + std::string(group) + ":" + std::to_string(a.port) + ": " + what +
                            ": " + std::strerror(errno));
}

}  // namespace

std::optional<UdpmAddress> parse_udpm_url(const std::string& url, std::string& why) {
  static const std::regex kUdpm(R"(^udpm://([0-9.]*)(?::([0-9]{1,5}))?(?:\?(.*))?$)");
  std::smatch m;
  if (!std::regex_match(url, m, kUdpm)) {
    why = "'" + url + "' is not udpm://GROUP:PORT?OPTIONS";
    return std::nullopt;
  }
  UdpmAddress a;
  const std::string group = m[1].matched && m[1].length() > 0 ? m[1].str() : "239.255.76.67";
  if (inet_pton(AF_INET, group.c_str(), &a.group) != 1 || !IN_MULTICAST(ntohl(a.group.s_addr))) {
    why = "'" + group + "' in '" + url + "' is not an IPv4 multicast group (224.0.0.0/4)";
    return std::nullopt;
  }
  const long port = m[2].matched ? std::stol(m[2].str()) : 7667;
  if (port < 1 || port > 65535) {
    why = "port " + std::to_string(port) + " in '" + url + "'; expected 1..65535";
    return std::nullopt;
  }
  a.port = static_cast<std::uint16_t>(port);
  static const std::regex kTtl(R"((?:^|&)ttl=([0-9]{1,3})(?:&|$))");
  const std::string options = m[3].str();
  if (std::smatch t; std::regex_search(options, t, kTtl)) a.ttl = std::min(255, std::stoi(t[1].str()));
  return a;
}

std::string describe_source(const CommandDatagram& d) {
  char address[INET_ADDRSTRLEN] = "?";
  inet_ntop(AF_INET, &d.source.sin_addr, address, sizeof address);
  char name[IF_NAMESIZE] = "";
  const bool named = d.interface_index > 0 && if_indextoname(static_cast<unsigned>(d.interface_index), name) != nullptr;
  return std::string(address) + ":" + std::to_string(ntohs(d.source.sin_port)) + " on " +
         (named ? std::string(name) : "interface " + std::to_string(d.interface_index));
}

CommandSocket::CommandSocket(const UdpmAddress& address)
    : buffer_(kReceiveBufferBytes), loopback_indexes_(loopback_interface_indexes()) {
  fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd_ < 0) fail(address, "socket");
  const int one = 1;
  if (setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one) != 0) fail(address, "SO_REUSEADDR");
  if (setsockopt(fd_, IPPROTO_IP, IP_PKTINFO, &one, sizeof one) != 0) fail(address, "IP_PKTINFO");
  // Bound to the group itself: a unicast datagram to this host's port is not
  // a command and is never delivered to this socket.
  sockaddr_in bound{};
  bound.sin_family = AF_INET;
  bound.sin_addr = address.group;
  bound.sin_port = htons(address.port);
  if (bind(fd_, reinterpret_cast<const sockaddr*>(&bound), sizeof bound) != 0) fail(address, "bind");
  ip_mreqn join{};
  join.imr_multiaddr = address.group;
  if (setsockopt(fd_, IPPROTO_IP, IP_ADD_MEMBERSHIP, &join, sizeof join) != 0) fail(address, "join the group");
  // Also on loopback, where the command tool sends from this host; already
  // joined when the multicast route is on lo (EADDRINUSE).
  for (const int index : loopback_indexes_) {
    join.imr_ifindex = index;
    if (setsockopt(fd_, IPPROTO_IP, IP_ADD_MEMBERSHIP, &join, sizeof join) != 0 && errno != EADDRINUSE) {
      fail(address, "join the group on loopback");
    }
  }
}

CommandSocket::~CommandSocket() {
  if (fd_ >= 0) close(fd_);
}

bool CommandSocket::is_loopback_interface(int index) const {
  for (const int i : loopback_indexes_) {
    if (i == index) return true;
  }
  return false;
}

bool CommandSocket::receive(int timeout_ms, CommandDatagram& out) {
  if (timeout_ms > 0) {
    pollfd p{fd_, POLLIN, 0};
    if (poll(&p, 1, timeout_ms) <= 0) return false;
  }
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(in_pktinfo))];
  iovec io{buffer_.data(), buffer_.size()};
  msghdr message{};
  message.msg_name = &out.source;
  message.msg_namelen = sizeof out.source;
  message.msg_iov = &io;
  message.msg_iovlen = 1;
  message.msg_control = control;
  message.msg_controllen = sizeof control;
  const ssize_t n = recvmsg(fd_, &message, MSG_DONTWAIT);
  if (n < 0) return false;
  out.bytes = std::span<const std::uint8_t>(buffer_.data(), static_cast<std::size_t>(n));
  out.truncated = (message.msg_flags & MSG_TRUNC) != 0;
  out.interface_index = 0;
  for (cmsghdr* c = CMSG_FIRSTHDR(&message); c != nullptr; c = CMSG_NXTHDR(&message, c)) {
    if (c->cmsg_level == IPPROTO_IP && c->cmsg_type == IP_PKTINFO) {
      in_pktinfo info{};
      std::memcpy(&info, CMSG_DATA(c), sizeof info);
      out.interface_index = info.ipi_ifindex;
    }
  }
  out.from_loopback = out.interface_index != 0 && is_loopback_interface(out.interface_index);
  return true;
}

GroupSender::GroupSender(const UdpmAddress& address, bool via_loopback) : address_(address) {
  fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) {
    setup_error_ = std::string("socket: ") + std::strerror(errno);
    return;
  }
  const auto ttl = static_cast<unsigned char>(address.ttl);
  if (setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof ttl) != 0) {
    setup_error_ = std::string("IP_MULTICAST_TTL: ") + std::strerror(errno);
    return;
  }
  if (!via_loopback) return;
  const auto loopbacks = loopback_interface_indexes();
  if (loopbacks.empty()) {
    setup_error_ = "no loopback interface";
    return;
  }
  ip_mreqn via{};
  via.imr_ifindex = loopbacks.front();
  if (setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_IF, &via, sizeof via) != 0) {
    setup_error_ = std::string("IP_MULTICAST_IF loopback: ") + std::strerror(errno);
  }
}

GroupSender::~GroupSender() {
  if (fd_ >= 0) close(fd_);
}

std::string GroupSender::send(std::span<const std::uint8_t> datagram) {
  if (!setup_error_.empty()) return setup_error_;
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_addr = address_.group;
  to.sin_port = htons(address_.port);
  const ssize_t sent = sendto(fd_, datagram.data(), datagram.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
  if (sent != static_cast<ssize_t>(datagram.size())) return std::string("sendto: ") + std::strerror(errno);
  return "";
}

std::string send_to_group(const UdpmAddress& address, std::span<const std::uint8_t> datagram, bool via_loopback) {
  GroupSender sender(address, via_loopback);
  return sender.send(datagram);
}

}  // namespace stiffrt::firmware_rt
