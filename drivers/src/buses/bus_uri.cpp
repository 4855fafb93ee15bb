#include "stiffrt/drivers/buses/bus_uri.hpp"

#include <charconv>

#include "stiffrt/drivers/buses/loopback_bus.hpp"
#include "stiffrt/drivers/buses/socketcan_bus.hpp"
#include "stiffrt/drivers/buses/udp_bus.hpp"

namespace stiffrt::drivers {
namespace {

constexpr const char* kForms =
    "expected socketcan:IFACE[?fd=1&filter=ID:MASK,...&retries=N], "
    "udp://HOST:PORT?remote=HOST:PORT[&fd=0] or loopback:NAME[?capacity=N]";

[[noreturn]] void bad(std::string_view uri, const std::string& why) {
  throw BusOpenError(BusOpenFailure::kBadUri, "bus URI '" + std::string(uri) + "': " + why + "; " + kForms);
}

unsigned long long parse_number(std::string_view uri, std::string_view text, int base, unsigned long long max,
                                const std::string& what) {
  unsigned long long v = 0;
  const auto* end = text.data() + text.size();
  const auto [p, ec] = std::from_chars(text.data(), end, v, base);
  if (text.empty() || ec != std::errc() || p != end || v > max) {
    bad(uri, what + " '" + std::string(text) + "' is not a number in 0.." + std::to_string(max));
  }
  return v;
}

std::pair<std::string, std::uint16_t> host_port(std::string_view uri, std::string_view text, const std::string& what) {
  const auto colon = text.rfind(':');
  if (colon == std::string_view::npos || colon == 0) bad(uri, what + " '" + std::string(text) + "' must be HOST:PORT");
  const auto port = parse_number(uri, text.substr(colon + 1), 10, 65535, what + " port");
  return {std::string(text.substr(0, colon)), static_cast<std::uint16_t>(port)};
}

bool flag(std::string_view uri, const std::string& key, const std::string& value) {
  if (value == "1" || value == "true") return true;
  if (value == "0" || value == "false") return false;
  bad(uri, "option " + key + "='" + value + "' must be 0 or 1");
}

}  // namespace

BusUri parse_bus_uri(std::string_view uri) {
  BusUri u;
  std::string_view rest;
  if (uri.starts_with("socketcan:")) {
    u.scheme = "socketcan";
    rest = uri.substr(10);
  } else if (uri.starts_with("udp://")) {
    u.scheme = "udp";
    rest = uri.substr(6);
  } else if (uri.starts_with("loopback:")) {
    u.scheme = "loopback";
    rest = uri.substr(9);
  } else {
    bad(uri, "unknown scheme");
  }
  const auto q = rest.find('?');
  u.target = std::string(rest.substr(0, q));
  if (u.target.empty()) bad(uri, "missing " + std::string(u.scheme == "udp" ? "local HOST:PORT" : u.scheme == "socketcan" ? "interface name" : "bus name"));
  if (q != std::string_view::npos) {
    std::string_view query = rest.substr(q + 1);
    while (!query.empty()) {
      const auto amp = query.find('&');
      const std::string_view item = query.substr(0, amp);
      const auto eq = item.find('=');
      if (eq == std::string_view::npos || eq == 0) bad(uri, "option '" + std::string(item) + "' must be KEY=VALUE");
      u.params.emplace_back(std::string(item.substr(0, eq)), std::string(item.substr(eq + 1)));
      if (amp == std::string_view::npos) break;
      query.remove_prefix(amp + 1);
    }
  }
  return u;
}

std::unique_ptr<CanBus> open_bus(std::string_view uri) {
  const BusUri u = parse_bus_uri(uri);
  if (u.scheme == "socketcan") {
    SocketCanOptions o;
    for (const auto& [key, value] : u.params) {
      if (key == "fd") {
        o.fd = flag(uri, key, value);
      } else if (key == "retries") {
        o.tx_retry_budget = static_cast<std::uint32_t>(parse_number(uri, value, 10, 1000, "retries"));
      } else if (key == "filter") {
        std::string_view list = value;
        while (!list.empty()) {
          const auto comma = list.find(',');
          const std::string_view item = list.substr(0, comma);
          const auto colon = item.find(':');
          if (colon == std::string_view::npos) bad(uri, "filter '" + std::string(item) + "' must be ID:MASK in hex");
          CanFilter f;
          f.extended = colon == 8;
          const unsigned long long max = f.extended ? kExtendedIdMask : kStandardIdMask;
          f.id = static_cast<std::uint32_t>(parse_number(uri, item.substr(0, colon), 16, max, "filter id"));
          f.mask = static_cast<std::uint32_t>(parse_number(uri, item.substr(colon + 1), 16, max, "filter mask"));
          o.filters.push_back(f);
          if (comma == std::string_view::npos) break;
          list.remove_prefix(comma + 1);
        }
      } else {
        bad(uri, "unknown socketcan option '" + key + "' (fd, filter, retries)");
      }
    }
    auto bus = std::make_unique<SocketCanBus>(u.target, o);
    return bus;
  }
  if (u.scheme == "udp") {
    UdpBusOptions o;
    std::tie(o.local_host, o.local_port) = host_port(uri, u.target, "local address");
    bool have_remote = false;
    for (const auto& [key, value] : u.params) {
      if (key == "remote") {
        std::tie(o.remote_host, o.remote_port) = host_port(uri, value, "remote address");
        have_remote = true;
      } else if (key == "fd") {
        o.fd = flag(uri, key, value);
      } else {
        bad(uri, "unknown udp option '" + key + "' (remote, fd)");
      }
    }
    if (!have_remote) bad(uri, "missing remote=HOST:PORT");
    return std::make_unique<UdpBus>(o);
  }
  LoopbackOptions o;
  for (const auto& [key, value] : u.params) {
    if (key == "capacity") {
      o.rx_capacity = static_cast<std::size_t>(parse_number(uri, value, 10, 1'000'000, "capacity"));
      if (o.rx_capacity == 0) bad(uri, "capacity must be > 0");
    } else {
      bad(uri, "unknown loopback option '" + key + "' (capacity)");
    }
  }
  return loopback_network(u.target, o)->open_node();
}

}  // namespace stiffrt::drivers
