#include "stiffrt/drivers/buses/udp_bus.hpp"

#include <arpa/inet.h>
#include <linux/filter.h>
#include <linux/sock_diag.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

#include "stiffrt/drivers/buses/cannelloni.hpp"

namespace stiffrt::drivers {
namespace {
sockaddr_in make_address(const std::string& host, std::uint16_t port, const std::string& what, const std::string& name) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  if (inet_pton(AF_INET, host.c_str(), &a.sin_addr) != 1) {
    throw BusOpenError(BusOpenFailure::kBadUri, name + ": " + what + " '" + host + "' is not an IPv4 address");
  }
  return a;
}
// The kernel keeps only the configured peer's datagrams (classic BPF on the
// socket, run before a datagram is queued): a flood from any other address
// or port is dropped there and never takes room in the receive buffer, so
// the peer's replies keep their place whatever else arrives. Loads are in
// host order (BPF converts); offset 0 is the UDP header, the IPv4 source
// address is read through SKF_NET_OFF.
void attach_peer_filter(int fd, const sockaddr_in& peer) {
  sock_filter code[] = {
      BPF_STMT(BPF_LD | BPF_H | BPF_ABS, 0),  // UDP source port
      BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, ntohs(peer.sin_port), 0, 3),
      BPF_STMT(BPF_LD | BPF_W | BPF_ABS, static_cast<std::uint32_t>(SKF_NET_OFF) + 12),  // IPv4 source
      BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, ntohl(peer.sin_addr.s_addr), 0, 1),
      BPF_STMT(BPF_RET | BPF_K, 0xffffffffu),  // the peer: keep all of it
      BPF_STMT(BPF_RET | BPF_K, 0),            // anyone else: drop (counted in the socket's drops)
  };
  sock_fprog program{static_cast<unsigned short>(sizeof code / sizeof code[0]), code};
  if (::setsockopt(fd, SOL_SOCKET, SO_ATTACH_FILTER, &program, sizeof program) != 0) {
    throw BusOpenError(BusOpenFailure::kSystem, std::string("SO_ATTACH_FILTER: ") + std::strerror(errno));
  }
}

// The socket's drop counter (filtered, or the buffer full), cumulative, and
// whether the receive queue is at least half full now; `last` when the
// kernel does not say (the count then waits, never jumps).
struct SocketDrops {
  std::uint32_t total = 0;
  bool queue_filling = false;
};
SocketDrops socket_drops(int fd, std::uint32_t last) noexcept {
  std::uint32_t info[SK_MEMINFO_VARS] = {};
  socklen_t len = sizeof info;
  if (::getsockopt(fd, SOL_SOCKET, SO_MEMINFO, info, &len) != 0 || len <= SK_MEMINFO_DROPS * sizeof(std::uint32_t)) {
    return {last, false};
  }
  return {info[SK_MEMINFO_DROPS], 2ull * info[SK_MEMINFO_RMEM_ALLOC] >= info[SK_MEMINFO_RCVBUF]};
}

}  // namespace

UdpBus::UdpBus(UdpBusOptions options) : options_(std::move(options)) {
  name_ = "udp://" + options_.local_host + ":" + std::to_string(options_.local_port) + "?remote=" +
          options_.remote_host + ":" + std::to_string(options_.remote_port);
  if (options_.remote_port == 0) throw BusOpenError(BusOpenFailure::kBadUri, name_ + ": remote port must be 1..65535");
  if (options_.rx_capacity == 0) throw BusOpenError(BusOpenFailure::kBadUri, name_ + ": rx_capacity must be > 0");
  const sockaddr_in local = make_address(options_.local_host, options_.local_port, "local address", name_);
  remote_ = make_address(options_.remote_host, options_.remote_port, "remote address", name_);
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw BusOpenError(BusOpenFailure::kSystem, name_ + ": socket: " + std::strerror(errno));
  if (options_.socket_rx_buffer_bytes > 0 &&
      ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &options_.socket_rx_buffer_bytes, sizeof(int)) != 0) {
    const int e = errno;
    ::close(fd_);
    throw BusOpenError(BusOpenFailure::kSystem, name_ + ": setsockopt: " + std::strerror(e));
  }
  try {
    attach_peer_filter(fd_, remote_);  // before bind: no foreign datagram is ever queued
  } catch (const BusOpenError& e) {
    ::close(fd_);
    throw BusOpenError(BusOpenFailure::kSystem, name_ + ": " + e.what());
  }
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0) {
    const int e = errno;
    ::close(fd_);
    throw BusOpenError(BusOpenFailure::kSystem, name_ + ": bind " + options_.local_host + ":" +
                                                    std::to_string(options_.local_port) + ": " + std::strerror(e));
  }
  sockaddr_in bound{};
  socklen_t len = sizeof bound;
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&bound), &len);
  bound_port_ = ntohs(bound.sin_port);
  pending_.resize(options_.rx_capacity);
  packet_.resize(65535);
}

UdpBus::~UdpBus() {
  if (fd_ >= 0) ::close(fd_);
}

SendStatus UdpBus::send(const CanFrame& frame) noexcept {
  if ((frame.fd && !options_.fd) || frame.error) {
    ++stats_.tx_invalid;
    return SendStatus::kInvalid;
  }
  std::uint8_t buf[kCannelloniHeaderBytes + kCannelloniMaxFrameBytes];
  const std::size_t n = cannelloni_encode(std::span<const CanFrame>(&frame, 1), tx_sequence_, buf);
  if (n == 0) {
    ++stats_.tx_invalid;
    return SendStatus::kInvalid;
  }
  for (std::uint32_t attempt = 0; attempt <= options_.tx_retry_budget; ++attempt) {
    const ssize_t w = ::sendto(fd_, buf, n, MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(&remote_), sizeof remote_);
    if (w == static_cast<ssize_t>(n)) {
      ++tx_sequence_;
      ++stats_.frames_out;
      return SendStatus::kOk;
    }
    if (w < 0 && (errno == ENOBUFS || errno == EAGAIN || errno == EWOULDBLOCK)) {
      ++stats_.tx_queue_full;
      continue;
    }
    if (w < 0 && errno == EINTR) continue;
    // ECONNREFUSED from an earlier datagram (no peer yet) is not our frame's fault.
    if (w < 0 && errno == ECONNREFUSED) continue;
    ++stats_.io_errors;
    return SendStatus::kIoError;
  }
  ++stats_.tx_dropped;
  return SendStatus::kQueueFull;
}

std::size_t UdpBus::receive(std::span<CanFrame> out) noexcept {
  // Datagrams the kernel dropped since the last call.
  // Only the peer can fill the queue now, so new drops while it is at least
  // half full are the peer's datagrams lost to a full buffer (rx_overflow);
  // otherwise they are the filter's (rx_foreign).
  const SocketDrops drops = socket_drops(fd_, kernel_drops_seen_);
  const std::uint32_t fresh = drops.total - kernel_drops_seen_;  // cumulative in the kernel, wraps like it
  (drops.queue_filling ? stats_.rx_overflow : stats_.rx_foreign) += fresh;
  kernel_drops_seen_ = drops.total;
  std::size_t n = 0;
  // A budget per call: even the peer cannot hold the tick in this loop.
  std::size_t datagrams = 0;
  while (n < out.size()) {
    if (pending_count_ > 0) {
      out[n] = pending_[pending_head_];
      out[n].bus = bus_index();
      pending_head_ = (pending_head_ + 1) % pending_.size();
      --pending_count_;
      if (out[n].error) {
        apply_error_frame(out[n], stats_);
      } else {
        ++stats_.frames_in;
      }
      ++n;
      continue;
    }
    if (datagrams == kMaxDatagramsPerReceive) break;
    iovec iov{packet_.data(), packet_.size()};
    msghdr msg{};
    sockaddr_in from{};
    msg.msg_name = &from;
    msg.msg_namelen = sizeof from;
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    const ssize_t r = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
    if (r < 0) {
      if (errno == EINTR) continue;
      if (errno == ECONNREFUSED) continue;  // ICMP from an earlier send; not data
      if (errno != EAGAIN && errno != EWOULDBLOCK) ++stats_.io_errors;
      break;
    }
    ++datagrams;
    // Only the configured peer speaks for the drives. The kernel filter has
    // dropped everyone else already; this check stays for a datagram queued
    // before the filter or a filter the kernel did not run.
    if (msg.msg_namelen < sizeof from || from.sin_family != AF_INET ||
        from.sin_addr.s_addr != remote_.sin_addr.s_addr || from.sin_port != remote_.sin_port) {
      ++stats_.rx_foreign;
      continue;
    }
    timespec now{};
    clock_gettime(CLOCK_REALTIME, &now);
    const CannelloniDecoded d =
        cannelloni_decode(std::span<const std::uint8_t>(packet_.data(), static_cast<std::size_t>(r)), pending_);
    if (!d.ok()) {
      if (d.error == kCannelloniTooManyFrames) {
        ++stats_.rx_overflow;
      } else {
        ++stats_.rx_malformed;
      }
      continue;
    }
    if (have_rx_sequence_ && d.sequence != static_cast<std::uint8_t>(rx_sequence_ + 1)) ++sequence_gaps_;
    have_rx_sequence_ = true;
    rx_sequence_ = d.sequence;
    const std::int64_t stamp = static_cast<std::int64_t>(now.tv_sec) * 1'000'000'000 + now.tv_nsec;
    for (std::size_t k = 0; k < d.frames; ++k) {
      if (pending_[k].fd && !options_.fd) {
        ++stats_.rx_malformed;
        continue;
      }
      pending_[pending_count_] = pending_[k];
      pending_[pending_count_].timestamp_ns = stamp;
      ++pending_count_;
    }
    pending_head_ = 0;
  }
  return n;
}

}  // namespace stiffrt::drivers
