// The private-namespace harness: the re-executed test really runs in a fresh
// network namespace where a multicast datagram sent on loopback comes back,
// which is what LCM's udpm:// provider needs.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <string>

#include "private_netns.hpp"
#include "subprocess.hpp"

namespace {

// A group and port no LCM test uses, so nothing else can answer.
constexpr const char* kGroup = "239.255.76.99";
constexpr int kPort = 7699;

TEST(PrivateNetns, MulticastOnLoopbackComesBackInsideTheNamespace) {
  const auto netns = stiffrt::test::run_current_test_in_private_netns(STIFFRT_NETNS_RUN);
  if (netns.where == stiffrt::test::NetnsOutcome::kSkipped) GTEST_SKIP() << netns.reason;
  if (netns.where == stiffrt::test::NetnsOutcome::kOutside) {
    ASSERT_EQ(netns.exit_code, 0) << netns.output;
    return;
  }
  ASSERT_STREQ(std::getenv("STIFFRT_PRIVATE_NETNS"), "1");

  const int rx = socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(rx, 0);
  const int one = 1;
  setsockopt(rx, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
  sockaddr_in bind_addr{};
  bind_addr.sin_family = AF_INET;
  bind_addr.sin_port = htons(kPort);
  bind_addr.sin_addr.s_addr = htonl(INADDR_ANY);
  ASSERT_EQ(bind(rx, reinterpret_cast<sockaddr*>(&bind_addr), sizeof(bind_addr)), 0) << std::strerror(errno);
  ip_mreq join{};
  inet_pton(AF_INET, kGroup, &join.imr_multiaddr);
  join.imr_interface.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(setsockopt(rx, IPPROTO_IP, IP_ADD_MEMBERSHIP, &join, sizeof(join)), 0) << std::strerror(errno);

  const int tx = socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(tx, 0);
  const unsigned char ttl = 0;  // never leaves the host, as LCM's ttl=0
  setsockopt(tx, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof(ttl));
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(kPort);
  inet_pton(AF_INET, kGroup, &to.sin_addr);
  const char payload[] = "stiffrt-netns";
  // Without the 224.0.0.0/4 route this send fails with ENETUNREACH.
  ASSERT_EQ(sendto(tx, payload, sizeof(payload), 0, reinterpret_cast<sockaddr*>(&to), sizeof(to)),
            static_cast<ssize_t>(sizeof(payload)))
      << std::strerror(errno);

  pollfd p{rx, POLLIN, 0};
  ASSERT_EQ(poll(&p, 1, 5000), 1) << "the datagram did not come back on loopback";
  char got[64] = {};
  ASSERT_EQ(recv(rx, got, sizeof(got), 0), static_cast<ssize_t>(sizeof(payload)));
  EXPECT_STREQ(got, payload);
  close(tx);
  close(rx);
}

// The namespace is private: the host's interfaces are not in it, only lo.
TEST(PrivateNetns, NamespaceHoldsOnlyLoopback) {
  const auto netns = stiffrt::test::run_current_test_in_private_netns(STIFFRT_NETNS_RUN);
  if (netns.where == stiffrt::test::NetnsOutcome::kSkipped) GTEST_SKIP() << netns.reason;
  if (netns.where == stiffrt::test::NetnsOutcome::kOutside) {
    ASSERT_EQ(netns.exit_code, 0) << netns.output;
    return;
  }
  const auto links = stiffrt::test::read_file("/proc/net/dev");
  // Header lines, then one line per interface.
  int interfaces = 0;
  std::size_t at = 0;
  while ((at = links.find(':', at)) != std::string::npos) {
    ++interfaces;
    ++at;
  }
  EXPECT_EQ(interfaces, 1) << links;
  EXPECT_NE(links.find("lo:"), std::string::npos) << links;
}

}  // namespace
