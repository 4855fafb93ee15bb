// The command path as the network reaches it: each input is one UDP
// datagram sent to the LCM group and read by CommandReceiver's own socket
// (CommandSocket), then the datagram reader, the signed-command check (a key
// is configured) and the command decoder. Whatever the bytes, never a crash,
// a read past the datagram or an exception; only a complete small message on
// the command channel can become a command, and the loop gets only valid
// ones. The target makes a private network namespace of its own (as root:
// unshare(CLONE_NEWNET), loopback up, a multicast route on lo); where it
// cannot, it hands the same bytes to the receiver's datagram entry point.
#include <arpa/inet.h>
#include <net/if.h>
#include <net/route.h>
#include <netinet/in.h>
#include <sched.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <lcm/lcm-cpp.hpp>
#include <memory>

#include "stiffrt/firmware_rt/telemetry/command_receiver.hpp"
#include "stiffrt/firmware_rt/telemetry/command_socket.hpp"

using namespace stiffrt::firmware_rt;

namespace {

// Loopback up with a route for 224.0.0.0/4, inside a new network namespace.
bool private_loopback_multicast() {
  if (unshare(CLONE_NEWNET) != 0) return false;
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) return false;
  ifreq up{};
  std::strncpy(up.ifr_name, "lo", IFNAMSIZ - 1);
  bool ok = ioctl(fd, SIOCGIFFLAGS, &up) == 0;
  up.ifr_flags |= IFF_UP | IFF_MULTICAST;
  ok = ok && ioctl(fd, SIOCSIFFLAGS, &up) == 0;
  rtentry route{};
  auto* dst = reinterpret_cast<sockaddr_in*>(&route.rt_dst);
  auto* mask = reinterpret_cast<sockaddr_in*>(&route.rt_genmask);
  dst->sin_family = mask->sin_family = AF_INET;
  dst->sin_addr.s_addr = htonl(0xE0000000u);
  mask->sin_addr.s_addr = htonl(0xF0000000u);
  char device[] = "lo";
  route.rt_dev = device;
  route.rt_flags = RTF_UP;
  ok = ok && ioctl(fd, SIOCADDRT, &route) == 0;
  close(fd);
  return ok;
}

struct Harness {
  UdpmAddress address;
  std::unique_ptr<CommandRing> commands = std::make_unique<CommandRing>();
  std::unique_ptr<EventRing> events = std::make_unique<EventRing>();
  CommandLimits limits{2, StiffnessBounds{}};
  std::unique_ptr<lcm::LCM> in_process;  // only without a namespace (the receiver needs a transport)
  std::unique_ptr<GroupSender> sender;   // null: datagrams handed to the receiver directly
  std::unique_ptr<CommandReceiver> receiver;

  Harness() {
    std::string why;
    address = *parse_udpm_url("udpm://239.255.76.67:7667?ttl=0", why);
    CommandPolicy policy;
    policy.keys = parse_command_keys("fuzz " + std::string(64, '5') + "\n", "fuzz");
    if (private_loopback_multicast()) {
      receiver = std::make_unique<CommandReceiver>(std::make_unique<CommandSocket>(address), "FUZZ_COMMAND", limits,
                                                   *commands, *events, std::move(policy));
      sender = std::make_unique<GroupSender>(address, true);
    } else {
      in_process = std::make_unique<lcm::LCM>("memq://");
      receiver = std::make_unique<CommandReceiver>(*in_process, "FUZZ_COMMAND", limits, *commands, *events,
                                                   std::move(policy));
    }
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Harness h;
  const std::size_t sent = std::min<std::size_t>(size, 65507);  // the UDP maximum
  if (h.sender) {
    if (!h.sender->send({data, sent}).empty()) std::abort();
    for (int tries = 0; tries < 50 && h.receiver->poll(100) == 0; ++tries) {
    }
  } else {
    CommandDatagram d;
    d.bytes = {data, sent};
    h.receiver->handle_datagram(d);
  }
  ValidatedCommand c;
  while (h.commands->try_pop(c)) {
    if (c.kind == CommandKind::kSetDisturbanceDirection) {
      double n2 = 0.0;
      for (int i = 0; i < c.m; ++i) n2 += c.direction[static_cast<std::size_t>(i)] * c.direction[static_cast<std::size_t>(i)];
      if (!std::isfinite(n2) || std::abs(n2 - 1.0) > 1e-9) std::abort();
    }
    if (c.kind == CommandKind::kSetStiffness && stiffness_problem(c.stiffness_matrix(), h.limits.stiffness)) std::abort();
  }
  EventSample e;
  while (h.events->try_pop(e)) {
  }
  return 0;
}
