// Bus URIs and the factory, the UDP bus on 127.0.0.1, and SocketCAN: frame
// conversions everywhere, live sockets only where the kernel has AF_CAN and
// vcan0 exists (skipped with the reason otherwise).
#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <net/if.h>
#include <sys/socket.h>
#include <time.h>
#include <poll.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include "alloc_counter.hpp"
#include "loopback_udp_socket.hpp"
#include "stiffrt/drivers/buses/bus_uri.hpp"
#include "stiffrt/drivers/buses/loopback_bus.hpp"
#include "stiffrt/drivers/buses/socketcan_bus.hpp"
#include "stiffrt/drivers/buses/udp_bus.hpp"

using namespace stiffrt::drivers;
using stiffrt::test_support::LoopbackUdpSocket;

namespace {
BusOpenFailure failure_of(const std::string& uri, std::string* message = nullptr) {
  try {
    open_bus(uri);
  } catch (const BusOpenError& e) {
    if (message) *message = e.what();
    return e.failure();
  }
  ADD_FAILURE() << uri << " opened";
  return BusOpenFailure::kSystem;
}

// Wait (bounded) until the socket has data; an event wait, not a timing sleep.
bool wait_readable(int fd) {
  pollfd p{fd, POLLIN, 0};
  return ::poll(&p, 1, 2000) == 1;
}

std::uint16_t test_port(int offset) { return static_cast<std::uint16_t>(21000 + (::getpid() % 4000) * 2 + offset); }
}  // namespace

TEST(BusUri, ParsesSchemesTargetsAndOptions) {
  auto u = parse_bus_uri("socketcan:vcan0?fd=1");
  EXPECT_EQ(u.scheme, "socketcan");
  EXPECT_EQ(u.target, "vcan0");
  ASSERT_EQ(u.params.size(), 1u);
  EXPECT_EQ(u.params[0].first, "fd");
  u = parse_bus_uri("udp://127.0.0.1:20000?remote=127.0.0.1:20001");
  EXPECT_EQ(u.scheme, "udp");
  EXPECT_EQ(u.target, "127.0.0.1:20000");
  EXPECT_EQ(u.params[0].second, "127.0.0.1:20001");
  EXPECT_EQ(parse_bus_uri("loopback:sim").target, "sim");
}

TEST(BusUri, WrongUrisSayWhatIsWrong) {
  const std::pair<std::string, std::string> cases[] = {
      {"can0", "unknown scheme"},
      {"socketcan:", "missing interface name"},
      {"loopback:", "missing bus name"},
      {"socketcan:vcan0?fd=2", "fd='2' must be 0 or 1"},
      {"socketcan:vcan0?speed=1", "unknown socketcan option 'speed'"},
      {"socketcan:vcan0?brs=1", "brs=1 needs fd=1"},
      {"socketcan:vcan0?fd=1&brs=yes", "brs='yes' must be 0 or 1"},
      {"socketcan:vcan0?filter=123", "must be ID:MASK"},
      {"socketcan:vcan0?filter=800:7FF", "filter id '800'"},
      {"udp://127.0.0.1:20000", "missing remote=HOST:PORT"},
      {"udp://127.0.0.1?remote=127.0.0.1:1", "must be HOST:PORT"},
      {"udp://127.0.0.1:99999?remote=127.0.0.1:1", "port '99999'"},
      {"udp://localhost:0?remote=127.0.0.1:1", "'localhost' is not an IPv4 address"},
      {"loopback:sim?capacity=0", "capacity must be > 0"},
      {"loopback:sim?fd", "must be KEY=VALUE"},
  };
  for (const auto& [uri, text] : cases) {
    std::string msg;
    EXPECT_EQ(failure_of(uri, &msg), BusOpenFailure::kBadUri) << uri;
    EXPECT_NE(msg.find(text), std::string::npos) << uri << ": " << msg;
    EXPECT_NE(msg.find(uri), std::string::npos) << msg;
  }
}

TEST(BusUri, MissingInterfaceIsReportedAsSuch) {
  std::string msg;
  EXPECT_EQ(failure_of("socketcan:nosuchcan7", &msg), BusOpenFailure::kNoInterface);
  EXPECT_NE(msg.find("no network interface 'nosuchcan7'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("ip link add dev nosuchcan7 type vcan"), std::string::npos) << msg;
}

// `lo` exists everywhere, so opening it reaches socket(PF_CAN): without AF_CAN
// that is a clear "no SocketCAN" error; with AF_CAN, binding a non-CAN device fails.
TEST(BusUri, KernelWithoutAfCanGivesAClearMessage) {
  std::string msg;
  const BusOpenFailure f = failure_of("socketcan:lo", &msg);
  if (f == BusOpenFailure::kNoAfCan) {
    EXPECT_NE(msg.find("this kernel has no SocketCAN"), std::string::npos) << msg;
    EXPECT_NE(msg.find("socketcan:lo"), std::string::npos) << msg;
  } else {
    EXPECT_EQ(f, BusOpenFailure::kSystem) << msg;
  }
}

TEST(BusUri, LoopbackUrisWithTheSameNameShareABus) {
  auto a = open_bus("loopback:uri-test");
  auto b = open_bus("loopback:uri-test");
  auto other = open_bus("loopback:uri-test-2");
  CanFrame f;
  f.id = 0x42;
  f.len = 1;
  ASSERT_EQ(a->send(f), SendStatus::kOk);
  std::array<CanFrame, 4> rx;
  EXPECT_EQ(b->receive(rx), 1u);
  EXPECT_EQ(rx[0].id, 0x42u);
  EXPECT_EQ(other->receive(rx), 0u);
}

TEST(UdpBus, FramesCrossBetweenTwoLocalSocketsInCannelloniPackets) {
  const auto pa = test_port(0), pb = test_port(1);
  auto a = open_bus("udp://127.0.0.1:" + std::to_string(pa) + "?remote=127.0.0.1:" + std::to_string(pb));
  auto b = open_bus("udp://127.0.0.1:" + std::to_string(pb) + "?remote=127.0.0.1:" + std::to_string(pa));
  b->set_bus_index(3);
  std::array<CanFrame, 14> tx{};
  for (std::size_t i = 0; i < tx.size(); ++i) {
    tx[i].id = static_cast<std::uint32_t>(0x100 + i);
    tx[i].len = 8;
    tx[i].data[0] = static_cast<std::uint8_t>(i);
  }
  tx[13].fd = true;
  tx[13].len = 64;
  for (const auto& f : tx) ASSERT_EQ(a->send(f), SendStatus::kOk);
  std::array<CanFrame, 32> rx{};
  std::size_t got = 0;
  auto& udp_b = dynamic_cast<UdpBus&>(*b);
  while (got < tx.size() && wait_readable(udp_b.native_handle())) {
    got += b->receive(std::span<CanFrame>(rx).subspan(got));
  }
  ASSERT_EQ(got, tx.size());
  for (std::size_t i = 0; i < tx.size(); ++i) {
    EXPECT_TRUE(same_on_wire(rx[i], tx[i])) << i;
    EXPECT_EQ(rx[i].bus, 3);
    EXPECT_GT(rx[i].timestamp_ns, 0);
  }
  EXPECT_EQ(a->stats().frames_out, 14u);
  EXPECT_EQ(b->stats().frames_in, 14u);
  EXPECT_EQ(udp_b.sequence_gaps(), 0u);
}

TEST(UdpBus, MalformedDatagramsAreCountedNotDelivered) {
  const auto pa = test_port(2), pb = test_port(3);
  auto b = open_bus("udp://127.0.0.1:" + std::to_string(pb) + "?remote=127.0.0.1:" + std::to_string(pa));
  auto& udp_b = dynamic_cast<UdpBus&>(*b);
  // A raw socket on the configured remote port stands in for a broken peer
  // (datagrams from any other port are dropped as foreign before decoding).
  LoopbackUdpSocket raw(pa);
  const std::uint8_t junk[] = {0x01, 0x00, 0x00, 0x00, 0x00};
  ASSERT_EQ(raw.send_to(pb, junk), 5);
  ASSERT_TRUE(wait_readable(udp_b.native_handle()));
  std::array<CanFrame, 4> rx{};
  EXPECT_EQ(b->receive(rx), 0u);
  EXPECT_EQ(b->stats().rx_malformed, 1u);
}

// A datagram flood into a tiny socket buffer: the kernel drops, SO_RXQ_OVFL
// reports it, and the bus counts it as rx_overflow: received + dropped = sent.
TEST(UdpBus, KernelDropsAreCountedAsRxOverflow) {
  UdpBusOptions o;
  o.local_port = test_port(6);
  o.remote_port = test_port(7);
  o.socket_rx_buffer_bytes = 1;  // the kernel rounds up to its minimum
  UdpBus b(o);
  LoopbackUdpSocket raw(o.remote_port);  // from the configured peer: others are dropped as foreign
  // One frame (id 0x001, no data) per packet.
  const std::uint8_t packet[] = {0x02, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x01, 0x00};
  constexpr std::uint64_t kSent = 500;
  for (std::uint64_t k = 0; k < kSent; ++k) {
    raw.send_to(o.local_port, packet);
  }
  ASSERT_TRUE(wait_readable(b.native_handle()));
  std::array<CanFrame, 16> rx{};
  std::uint64_t received = 0;
  while (const std::size_t n = b.receive(rx)) received += n;
  // The kernel reports the drop count (SO_RXQ_OVFL) on the datagrams queued
  // after the drops; the flooded ones were queued before them. So one more
  // datagram, sent once the queue is drained, carries the count.
  raw.send_to(o.local_port, packet);
  raw.close();
  ASSERT_TRUE(wait_readable(b.native_handle()));
  while (const std::size_t n = b.receive(rx)) received += n;
  EXPECT_EQ(b.stats().rx_malformed, 0u);
  EXPECT_LT(received, kSent + 1) << "no datagram was dropped: the flood did not overflow the 1-byte buffer";
  EXPECT_EQ(received + b.stats().rx_overflow, kSent + 1);
}

TEST(UdpBus, APacketLargerThanTheReceiveBufferCountsAsOverflow) {
  UdpBusOptions o;
  o.local_port = test_port(8);
  o.remote_port = test_port(9);
  o.rx_capacity = 2;
  UdpBus b(o);
  LoopbackUdpSocket raw(o.remote_port);  // from the configured peer: others are dropped as foreign
  // Three empty frames with ids 1, 2, 3.
  const std::uint8_t packet[] = {0x02, 0x00, 0x00, 0x00, 0x03, 0, 0, 0, 1, 0, 0, 0, 0, 2, 0, 0, 0, 0, 3, 0};
  ASSERT_EQ(raw.send_to(o.local_port, packet), static_cast<ssize_t>(sizeof packet));
  raw.close();
  ASSERT_TRUE(wait_readable(b.native_handle()));
  std::array<CanFrame, 4> rx{};
  EXPECT_EQ(b.receive(rx), 0u);
  EXPECT_EQ(b.stats().rx_overflow, 1u);
  EXPECT_EQ(b.stats().rx_malformed, 0u);
}

TEST(UdpBus, SendAndReceiveDoNotAllocate) {
  const auto pa = test_port(4), pb = test_port(5);
  auto a = open_bus("udp://127.0.0.1:" + std::to_string(pa) + "?remote=127.0.0.1:" + std::to_string(pb));
  auto b = open_bus("udp://127.0.0.1:" + std::to_string(pb) + "?remote=127.0.0.1:" + std::to_string(pa));
  CanFrame f;
  f.id = 1;
  f.len = 8;
  std::array<CanFrame, 16> rx{};
  stiffrt::test::AllocationCounter counter;
  for (int k = 0; k < 50; ++k) {
    a->send(f);
    b->receive(rx);
  }
  EXPECT_EQ(counter.count(), 0u);
}

TEST(SocketCanConvert, ClassicalExtendedRtrAndFdMatchTheKernelLayout) {
  std::array<std::uint8_t, kSocketCanFdMtu> buf{};
  CanFrame f;
  f.id = 0x1ABCDEF;
  f.extended = true;
  f.len = 3;
  f.data[0] = 9;
  ASSERT_EQ(to_socketcan(f, buf), sizeof(can_frame));
  can_frame k{};
  std::memcpy(&k, buf.data(), sizeof k);
  EXPECT_EQ(k.can_id, 0x1ABCDEFu | CAN_EFF_FLAG);
  EXPECT_EQ(k.len, 3);
  EXPECT_EQ(k.data[0], 9);

  CanFrame fd;
  fd.id = 0x123;
  fd.fd = true;
  fd.fd_flags = kFdFlagBrs;
  fd.len = 12;
  fd.data[11] = 0xEE;
  ASSERT_EQ(to_socketcan(fd, buf), sizeof(canfd_frame));
  canfd_frame kf{};
  std::memcpy(&kf, buf.data(), sizeof kf);
  EXPECT_EQ(kf.can_id, 0x123u);
  EXPECT_EQ(kf.len, 12);
  EXPECT_EQ(kf.flags & CANFD_BRS, CANFD_BRS);
  EXPECT_EQ(kf.data[11], 0xEE);
  CanFrame back;
  ASSERT_TRUE(from_socketcan(std::span<const std::uint8_t>(buf.data(), sizeof(canfd_frame)), back));
  EXPECT_TRUE(same_on_wire(back, fd));

  CanFrame rtr;
  rtr.id = 0x7FF;
  rtr.rtr = true;
  rtr.len = 2;
  ASSERT_EQ(to_socketcan(rtr, buf), sizeof(can_frame));
  std::memcpy(&k, buf.data(), sizeof k);
  EXPECT_EQ(k.can_id, 0x7FFu | CAN_RTR_FLAG);
}

TEST(SocketCanConvert, KernelErrorFramesAndBadReadsAreRecognised) {
  can_frame k{};
  k.can_id = CAN_ERR_FLAG | 0x004;
  k.len = 8;
  k.data[1] = 0x10;
  std::array<std::uint8_t, sizeof(can_frame)> bytes{};
  std::memcpy(bytes.data(), &k, sizeof k);
  CanFrame f;
  ASSERT_TRUE(from_socketcan(bytes, f));
  EXPECT_TRUE(f.error);
  EXPECT_EQ(f.id, 0x004u);
  BusStats s;
  apply_error_frame(f, s);
  EXPECT_EQ(s.state, BusState::kPassive);
  EXPECT_FALSE(from_socketcan(std::span<const std::uint8_t>(bytes.data(), 10), f));  // short read
  k.can_id = 0x10;
  k.len = 9;
  std::memcpy(bytes.data(), &k, sizeof k);
  EXPECT_FALSE(from_socketcan(bytes, f));
}

namespace {
// Opens vcan0 or says why the live test cannot run here.
std::unique_ptr<CanBus> open_live(const std::string& uri, std::string& why) {
  const int probe = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (probe < 0) {
    why = std::string("the kernel has no AF_CAN (socket(PF_CAN): ") + std::strerror(errno) + ")";
    return nullptr;
  }
  ::close(probe);
  try {
    return open_bus(uri);
  } catch (const BusOpenError& e) {
    if (e.failure() == BusOpenFailure::kNoAfCan || e.failure() == BusOpenFailure::kNoInterface) {
      why = e.what();
      return nullptr;
    }
    throw;
  }
}
}  // namespace

TEST(SocketCanLive, FramesCrossVcan0WithTimestamps) {
  std::string why;
  auto a = open_live("socketcan:vcan0", why);
  if (!a) GTEST_SKIP() << "no live SocketCAN here: " << why;
  auto b = open_live("socketcan:vcan0", why);
  CanFrame f;
  f.id = 0x321;
  f.len = 2;
  f.data[0] = 0xAA;
  ASSERT_EQ(a->send(f), SendStatus::kOk);
  ASSERT_TRUE(wait_readable(dynamic_cast<SocketCanBus&>(*b).native_handle()));
  std::array<CanFrame, 4> rx{};
  ASSERT_EQ(b->receive(rx), 1u);
  EXPECT_TRUE(same_on_wire(rx[0], f));
  EXPECT_GT(rx[0].timestamp_ns, 0);
  // The loop-facing calls on a real socket do not allocate either.
  stiffrt::test::AllocationCounter counter;
  for (int k = 0; k < 20; ++k) {
    a->send(f);
    b->receive(rx);
  }
  EXPECT_EQ(counter.count(), 0u);
}

TEST(SocketCanLive, FdFramesNeedFdAndFiltersDropOtherIds) {
  std::string why;
  auto a = open_live("socketcan:vcan0?fd=1", why);
  if (!a) GTEST_SKIP() << "no live SocketCAN here: " << why;
  auto b = open_live("socketcan:vcan0?fd=1&filter=100:7F0", why);
  auto classic = open_live("socketcan:vcan0", why);
  CanFrame fd;
  fd.id = 0x105;
  fd.fd = true;
  fd.len = 64;
  EXPECT_EQ(classic->send(fd), SendStatus::kInvalid);
  CanFrame other;
  other.id = 0x205;
  other.len = 1;
  ASSERT_EQ(a->send(other), SendStatus::kOk);
  ASSERT_EQ(a->send(fd), SendStatus::kOk);
  ASSERT_TRUE(wait_readable(dynamic_cast<SocketCanBus&>(*b).native_handle()));
  std::array<CanFrame, 4> rx{};
  ASSERT_EQ(b->receive(rx), 1u);
  EXPECT_TRUE(same_on_wire(rx[0], fd));
}

// Every received frame of a socket, read until it stays quiet (bounded wait).
namespace {
std::vector<CanFrame> drain(CanBus& bus, std::size_t want) {
  std::vector<CanFrame> got;
  std::array<CanFrame, 8> rx{};
  while (got.size() < want && wait_readable(dynamic_cast<SocketCanBus&>(bus).native_handle())) {
    const std::size_t n = bus.receive(rx);
    got.insert(got.end(), rx.begin(), rx.begin() + static_cast<std::ptrdiff_t>(n));
  }
  return got;
}

std::int64_t realtime_ns() {
  timespec ts{};
  ::clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}
}  // namespace

// Extended ids and remote requests (standard and extended, with and without a
// requested length) cross the kernel with their flags, in order.
TEST(SocketCanLive, ExtendedAndRtrFramesKeepTheirFlags) {
  std::string why;
  auto a = open_live("socketcan:vcan0", why);
  if (!a) GTEST_SKIP() << "no live SocketCAN here: " << why;
  auto b = open_live("socketcan:vcan0", why);
  std::vector<CanFrame> sent(4);
  sent[0].id = 0x1ABCDE12;
  sent[0].extended = true;
  sent[0].len = 8;
  for (std::uint8_t k = 0; k < 8; ++k) sent[0].data[k] = static_cast<std::uint8_t>(0xF0 + k);
  sent[1].id = 0x7FF;
  sent[1].rtr = true;
  sent[1].len = 3;
  sent[2].id = 0x00000001;
  sent[2].extended = true;
  sent[2].rtr = true;
  sent[3].id = 0x000;  // id 0, no data: the MIT reply id, smallest frame
  for (const auto& f : sent) ASSERT_EQ(a->send(f), SendStatus::kOk);
  const auto got = drain(*b, sent.size());
  ASSERT_EQ(got.size(), sent.size());
  for (std::size_t k = 0; k < sent.size(); ++k) EXPECT_TRUE(same_on_wire(got[k], sent[k])) << "frame " << k;
  EXPECT_TRUE(got[0].extended && !got[0].rtr);
  EXPECT_TRUE(got[1].rtr && !got[1].extended);
  EXPECT_EQ(got[1].len, 3);
  EXPECT_TRUE(got[2].rtr && got[2].extended);
}

// A socket with CAN_RAW_FD_FRAMES reads 16-byte (classical) and 72-byte (FD)
// frames from one interface and tells them apart by the read size; BRS and
// ESI survive, the kernel's FDF does not leak into fd_flags; a classical
// socket never sees the FD frame. vcan0 must have MTU 72 (the guest sets it).
TEST(SocketCanLive, FdSocketReadsBothMtusAndKeepsTheFlags) {
  std::string why;
  auto a = open_live("socketcan:vcan0?fd=1", why);
  if (!a) GTEST_SKIP() << "no live SocketCAN here: " << why;
  auto b = open_live("socketcan:vcan0?fd=1", why);
  auto classic = open_live("socketcan:vcan0", why);
  CanFrame cc;
  cc.id = 0x010;
  cc.len = 8;
  cc.data[7] = 0x55;
  CanFrame fd;
  fd.id = 0x011;
  fd.fd = true;
  fd.fd_flags = kFdFlagBrs | kFdFlagEsi;
  fd.len = 64;
  for (std::uint8_t k = 0; k < 64; ++k) fd.data[k] = k;
  CanFrame fd12 = fd;
  fd12.id = 0x012;
  fd12.fd_flags = 0;
  fd12.len = 12;
  ASSERT_EQ(a->send(cc), SendStatus::kOk);
  const SendStatus s = a->send(fd);
  ASSERT_EQ(s, SendStatus::kOk) << "vcan0 needs `ip link set vcan0 mtu 72` for CAN FD";
  ASSERT_EQ(a->send(fd12), SendStatus::kOk);
  const auto got = drain(*b, 3);
  ASSERT_EQ(got.size(), 3u);
  EXPECT_TRUE(same_on_wire(got[0], cc));
  EXPECT_FALSE(got[0].fd);
  EXPECT_TRUE(same_on_wire(got[1], fd));
  EXPECT_EQ(got[1].fd_flags, kFdFlagBrs | kFdFlagEsi);
  EXPECT_TRUE(same_on_wire(got[2], fd12));
  EXPECT_EQ(got[2].fd_flags, 0);
  const auto only_cc = drain(*classic, 3);  // waits out the bound for the two FD frames
  ASSERT_EQ(only_cc.size(), 1u);
  EXPECT_TRUE(same_on_wire(only_cc[0], cc));
}

// Receive timestamps are the kernel's CLOCK_REALTIME (SO_TIMESTAMP): each
// lies between the wall clock read before the send and after the read, and
// they do not go backwards.
TEST(SocketCanLive, ReceiveTimestampsAreRealtimeAndOrdered) {
  std::string why;
  auto a = open_live("socketcan:vcan0", why);
  if (!a) GTEST_SKIP() << "no live SocketCAN here: " << why;
  auto b = open_live("socketcan:vcan0", why);
  const std::int64_t before_ns = realtime_ns();
  CanFrame f;
  f.id = 0x020;
  f.len = 1;
  for (std::uint8_t k = 0; k < 10; ++k) {
    f.data[0] = k;
    ASSERT_EQ(a->send(f), SendStatus::kOk);
  }
  const auto got = drain(*b, 10);
  const std::int64_t after_ns = realtime_ns();
  ASSERT_EQ(got.size(), 10u);
  for (std::size_t k = 0; k < got.size(); ++k) {
    EXPECT_EQ(got[k].data[0], k);
    // SO_TIMESTAMP has microseconds: allow the truncation below `before`.
    EXPECT_GE(got[k].timestamp_ns, before_ns - 1000) << k;
    EXPECT_LE(got[k].timestamp_ns, after_ns) << k;
    if (k > 0) {
      EXPECT_GE(got[k].timestamp_ns, got[k - 1].timestamp_ns) << k;
    }
  }
}

// vcan has no controller, so it never makes an error frame itself; a frame
// with CAN_ERR_FLAG written by a process is delivered like one to sockets
// that asked for errors (CAN_RAW_ERR_FILTER), and the bus folds it into its
// statistics and state: controller class, RX passive.
TEST(SocketCanLive, InjectedErrorFramesReachTheErrorFilter) {
  std::string why;
  auto b = open_live("socketcan:vcan0", why);
  if (!b) GTEST_SKIP() << "no live SocketCAN here: " << why;
  SocketCanOptions no_errors;
  no_errors.error_frames = false;
  SocketCanBus quiet("vcan0", no_errors);
  const int raw = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  ASSERT_GE(raw, 0);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(if_nametoindex("vcan0"));
  ASSERT_EQ(::bind(raw, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  can_frame k{};
  k.can_id = CAN_ERR_FLAG | CAN_ERR_CRTL;
  k.len = CAN_ERR_DLC;
  k.data[1] = CAN_ERR_CRTL_RX_PASSIVE;
  ASSERT_EQ(::write(raw, &k, sizeof k), static_cast<ssize_t>(sizeof k)) << std::strerror(errno);
  ::close(raw);
  const auto got = drain(*b, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_TRUE(got[0].error);
  EXPECT_EQ(got[0].id, static_cast<std::uint32_t>(CAN_ERR_CRTL));
  EXPECT_EQ(b->stats().error_frames, 1u);
  EXPECT_EQ(b->stats().frames_in, 0u);
  EXPECT_EQ(b->stats().state, BusState::kPassive);
  EXPECT_TRUE(drain(quiet, 1).empty());  // no CAN_RAW_ERR_FILTER, no error frames
}

// A TX queue that fills, for real. vcan's own discipline is noqueue (it
// transmits synchronously), so it never returns ENOBUFS; under a qdisc that
// holds frames it does: when the qdisc drops on enqueue, af_can's can_send
// returns net_xmit_errno(NET_XMIT_DROP) = -ENOBUFS. The guest (tests/kernel)
// makes vcan2 with `tc qdisc replace dev vcan2 root tbf rate 10kbit burst 32
// limit 64`: a token bucket of two classical frames (16 bytes each in the
// kernel) and a queue of four, drained at about 78 frames/s. A burst of 40
// frames written back to back then overflows it. Each failed write is one
// ENOBUFS, counted in tx_queue_full and retried `tx_retry_budget` times
// without sleeping; a frame whose every attempt failed is dropped
// (kQueueFull, tx_dropped). The guest script compares tx_queue_full with the
// qdisc's own drop count (`tc -s qdisc`).
TEST(SocketCanLive, FullQdiscGivesEnobufsCountedRetriedThenDropped) {
  std::string why;
  if (!open_live("socketcan:vcan0", why)) GTEST_SKIP() << "no live SocketCAN here: " << why;
  if (if_nametoindex("vcan2") == 0) {
    GTEST_SKIP() << "no vcan2: make it with a queue that fills: ip link add dev vcan2 type vcan && ip link set vcan2 up "
                    "&& tc qdisc replace dev vcan2 root tbf rate 10kbit burst 32 limit 64";
  }
  SocketCanOptions options;
  options.tx_retry_budget = 2;
  SocketCanBus bus("vcan2", options);
  constexpr int kBurst = 40;
  int ok = 0;
  int full = 0;
  int first_full = -1;
  CanFrame f;
  f.id = 0x123;
  f.len = 8;
  for (int k = 0; k < kBurst; ++k) {
    f.data[0] = static_cast<std::uint8_t>(k);
    const SendStatus s = bus.send(f);
    ASSERT_TRUE(s == SendStatus::kOk || s == SendStatus::kQueueFull) << "frame " << k << ": " << static_cast<int>(s);
    if (s == SendStatus::kOk) ++ok;
    if (s == SendStatus::kQueueFull) {
      ++full;
      if (first_full < 0) first_full = k;
    }
  }
  const BusStats& st = bus.stats();
  std::printf("enobufs: frames_out=%llu tx_queue_full=%llu tx_dropped=%llu first_full=%d\n",
              static_cast<unsigned long long>(st.frames_out), static_cast<unsigned long long>(st.tx_queue_full),
              static_cast<unsigned long long>(st.tx_dropped), first_full);
  // The bucket and the queue hold 2 + 4 frames: at least those go out, and
  // at 78 frames/s the microseconds of this burst drain at most a few more.
  EXPECT_GE(ok, 6);
  EXPECT_LT(ok, kBurst / 2);
  EXPECT_GE(first_full, 6);
  EXPECT_EQ(st.frames_out, static_cast<std::uint64_t>(ok));
  EXPECT_EQ(st.tx_dropped, static_cast<std::uint64_t>(full));
  EXPECT_EQ(ok + full, kBurst);
  // Every dropped frame cost 1 + tx_retry_budget ENOBUFS; a frame that went
  // out after a retry adds fewer. No other error.
  EXPECT_GE(st.tx_queue_full, st.tx_dropped * 3);
  EXPECT_LE(st.tx_queue_full, st.tx_dropped * 3 + static_cast<std::uint64_t>(ok) * 2);
  EXPECT_EQ(st.io_errors, 0u);
}
