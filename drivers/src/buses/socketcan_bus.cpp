#include "stiffrt/drivers/buses/socketcan_bus.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace stiffrt::drivers {
namespace {

static_assert(sizeof(can_frame) == kSocketCanMtu && sizeof(canfd_frame) == kSocketCanFdMtu);

std::string advice_vcan(const std::string& ifname) {
  return " (list interfaces: ip link show; a virtual bus: modprobe vcan; ip link add dev " + ifname +
         " type vcan; ip link set " + ifname + " up)";
}

}  // namespace

std::size_t to_socketcan(const CanFrame& f, std::span<std::uint8_t, kSocketCanFdMtu> out) noexcept {
  if (!is_valid(f) || f.error) return 0;
  canfd_frame k{};
  k.can_id = f.id | (f.extended ? CAN_EFF_FLAG : 0u) | (f.rtr ? CAN_RTR_FLAG : 0u);
  k.len = f.len;
  if (f.fd) k.flags = f.fd_flags | CANFD_FDF;
  if (!f.rtr) std::memcpy(k.data, f.data.data(), f.len);
  std::memcpy(out.data(), &k, sizeof k);
  return f.fd ? CANFD_MTU : CAN_MTU;
}

bool from_socketcan(std::span<const std::uint8_t> bytes, CanFrame& f) noexcept {
  if (bytes.size() != CAN_MTU && bytes.size() != CANFD_MTU) return false;
  canfd_frame k{};
  std::memcpy(&k, bytes.data(), bytes.size());
  const bool fd = bytes.size() == CANFD_MTU;
  f = CanFrame{};
  f.error = (k.can_id & CAN_ERR_FLAG) != 0;
  f.extended = !f.error && (k.can_id & CAN_EFF_FLAG) != 0;
  f.rtr = !f.error && !fd && (k.can_id & CAN_RTR_FLAG) != 0;
  f.id = f.error ? (k.can_id & CAN_ERR_MASK) : f.extended ? (k.can_id & CAN_EFF_MASK) : (k.can_id & CAN_SFF_MASK);
  f.fd = fd;
  f.fd_flags = fd ? static_cast<std::uint8_t>(k.flags & (CANFD_BRS | CANFD_ESI)) : 0;
  if (fd ? !is_valid_fd_length(k.len) : k.len > CAN_MAX_DLEN) return false;
  f.len = k.len;
  if (!f.rtr) std::memcpy(f.data.data(), k.data, f.len);
  return true;
}

SocketCanBus::SocketCanBus(std::string interface, SocketCanOptions options)
    : interface_(std::move(interface)), name_("socketcan:" + interface_), options_(std::move(options)) {
  if (interface_.empty() || interface_.size() >= IFNAMSIZ) {
    throw BusOpenError(BusOpenFailure::kBadUri, name_ + ": interface name must have 1.." +
                                                    std::to_string(IFNAMSIZ - 1) + " characters");
  }
  // The name check needs no CAN stack, so a typo is reported as such everywhere.
  const unsigned index = if_nametoindex(interface_.c_str());
  if (index == 0) {
    throw BusOpenError(BusOpenFailure::kNoInterface,
                       name_ + ": no network interface '" + interface_ + "'" + advice_vcan(interface_));
  }
  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) {
    const int e = errno;
    if (e == EAFNOSUPPORT) {
      throw BusOpenError(BusOpenFailure::kNoAfCan,
                         name_ + ": this kernel has no SocketCAN (socket(PF_CAN): " + std::strerror(e) +
                             "); load the modules (modprobe can can_raw) or use a udp:// or loopback: bus");
    }
    throw BusOpenError(BusOpenFailure::kSystem, name_ + ": socket(PF_CAN): " + std::strerror(e));
  }
  auto fail = [&](const char* what) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    throw BusOpenError(BusOpenFailure::kSystem, name_ + ": " + what + ": " + std::strerror(e));
  };
  if (options_.fd) {
    const int on = 1;
    if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) != 0) {
      fail("CAN FD (CAN_RAW_FD_FRAMES) not supported; open without ?fd=1");
    }
  }
  if (options_.error_frames) {
    const can_err_mask_t mask = CAN_ERR_MASK;
    if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &mask, sizeof mask) != 0) fail("CAN_RAW_ERR_FILTER");
  }
  if (!options_.filters.empty()) {
    std::vector<can_filter> filters;
    for (const CanFilter& cf : options_.filters) {
      can_filter k{};
      k.can_id = cf.id | (cf.extended ? CAN_EFF_FLAG : 0u) | (cf.invert ? CAN_INV_FILTER : 0u);
      // Match the EFF bit too, so a standard filter does not catch extended ids.
      k.can_mask = cf.mask | CAN_EFF_FLAG;
      filters.push_back(k);
    }
    if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
                   static_cast<socklen_t>(filters.size() * sizeof(can_filter))) != 0) {
      fail("CAN_RAW_FILTER");
    }
  }
  const int on = 1;
  if (setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMP, &on, sizeof on) != 0) fail("SO_TIMESTAMP");
  if (setsockopt(fd_, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on) != 0) fail("SO_RXQ_OVFL");
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) fail("bind");
}

SocketCanBus::~SocketCanBus() {
  if (fd_ >= 0) ::close(fd_);
}

SendStatus SocketCanBus::send(const CanFrame& frame) noexcept {
  if (frame.fd && !options_.fd) {
    ++stats_.tx_invalid;
    return SendStatus::kInvalid;
  }
  alignas(canfd_frame) std::uint8_t buf[kSocketCanFdMtu];
  const std::size_t n = to_socketcan(frame, std::span<std::uint8_t, kSocketCanFdMtu>(buf));
  if (n == 0) {
    ++stats_.tx_invalid;
    return SendStatus::kInvalid;
  }
  // A full queue answers at once (non-blocking): retry a bounded number of
  // times in this tick, never sleep. Advise txqueuelen 1000 when it happens.
  for (std::uint32_t attempt = 0; attempt <= options_.tx_retry_budget; ++attempt) {
    const ssize_t w = ::write(fd_, buf, n);
    if (w == static_cast<ssize_t>(n)) {
      ++stats_.frames_out;
      return SendStatus::kOk;
    }
    if (w < 0 && (errno == ENOBUFS || errno == EAGAIN)) {
      ++stats_.tx_queue_full;
      continue;
    }
    if (w < 0 && errno == EINTR) continue;
    ++stats_.io_errors;
    return SendStatus::kIoError;
  }
  ++stats_.tx_dropped;
  return SendStatus::kQueueFull;
}

std::size_t SocketCanBus::receive(std::span<CanFrame> out) noexcept {
  std::size_t n = 0;
  while (n < out.size()) {
    alignas(canfd_frame) std::uint8_t buf[kSocketCanFdMtu];
    iovec iov{buf, sizeof buf};
    alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timeval)) + CMSG_SPACE(sizeof(std::uint32_t))];
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof control;
    const ssize_t r = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
    if (r < 0) {
      if (errno == EINTR) continue;
      if (errno != EAGAIN && errno != EWOULDBLOCK) ++stats_.io_errors;
      break;
    }
    CanFrame& f = out[n];
    if (!from_socketcan(std::span<const std::uint8_t>(buf, static_cast<std::size_t>(r)), f)) {
      ++stats_.rx_malformed;
      continue;
    }
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level != SOL_SOCKET) continue;
      if (c->cmsg_type == SO_TIMESTAMP) {
        timeval tv{};
        std::memcpy(&tv, CMSG_DATA(c), sizeof tv);
        f.timestamp_ns = static_cast<std::int64_t>(tv.tv_sec) * 1'000'000'000 + static_cast<std::int64_t>(tv.tv_usec) * 1000;
      } else if (c->cmsg_type == SO_RXQ_OVFL) {
        std::uint32_t drops = 0;
        std::memcpy(&drops, CMSG_DATA(c), sizeof drops);
        stats_.rx_overflow += drops - kernel_drops_seen_;  // cumulative counter, wraps like the kernel's
        kernel_drops_seen_ = drops;
      }
    }
    f.bus = bus_index();
    if (f.error) {
      apply_error_frame(f, stats_);
    } else {
      ++stats_.frames_in;
    }
    ++n;
  }
  return n;
}

}  // namespace stiffrt::drivers
