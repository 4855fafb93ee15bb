#include "stiffrt/firmware_rt/telemetry/lcm_start.hpp"

#include <fstream>
#include <sstream>

#include "stiffrt/firmware_rt/configuration/runtime_config.hpp"

namespace stiffrt::firmware_rt {

namespace {

std::uint32_t parse_route_hex(const std::string& hex) {
  // /proc/net/route prints the address as the host-order value of the
  // network-order bytes; on little-endian hosts "000000E0" is 224.0.0.0.
  const auto raw = static_cast<std::uint32_t>(std::stoul(hex, nullptr, 16));
  const std::uint32_t b0 = raw & 0xFFu, b1 = (raw >> 8) & 0xFFu, b2 = (raw >> 16) & 0xFFu, b3 = raw >> 24;
  return (b0 << 24) | (b1 << 16) | (b2 << 8) | b3;  // dotted-quad order, first octet high
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

bool routes_cover_multicast(const std::string& table) {
  std::istringstream lines(table);
  std::string line;
  std::getline(lines, line);  // header
  constexpr std::uint32_t kMulticast = 0xE0000000u;  // 224.0.0.0
  while (std::getline(lines, line)) {
    std::istringstream fields(line);
    std::string iface, dest, gateway, flags, refcnt, use, metric, mask;
    if (!(fields >> iface >> dest >> gateway >> flags >> refcnt >> use >> metric >> mask)) continue;
    try {
      const std::uint32_t d = parse_route_hex(dest);
      const std::uint32_t m = parse_route_hex(mask);
      const bool up = (std::stoul(flags, nullptr, 16) & 0x1u) != 0;  // RTF_UP
      // The route's prefix must contain all of 224.0.0.0/4: mask no longer than /4.
      if (up && (m & 0x0FFFFFFFu) == 0 && (d & m) == (kMulticast & m)) return true;
    } catch (const std::exception&) {
      continue;
    }
  }
  return false;
}

std::string explain_lcm_failure(const std::string& url, const std::string& route_table) {
  const std::string head = "LCM could not start on '" + url + "'";
  const std::string tail = "; or set lcm.allow_without_telemetry: true to run without telemetry";
  const auto scheme_end = url.find("://");
  const std::string provider = scheme_end == std::string::npos ? std::string() : url.substr(0, scheme_end);
  if (provider != "udpm" && provider != "memq" && provider != "file" && provider != "tcpq" && provider != "mpudpm") {
    return head + ": unknown LCM provider '" + provider +
           "'. Fix: use a URL like udpm://239.255.76.67:7667?ttl=0 or memq:// (lcm.url or --lcm-url)" + tail;
  }
  if (provider == "udpm" && !routes_cover_multicast(route_table)) {
    return head +
           ": no multicast route (the routing table has no route for 224.0.0.0/4, so udpm cannot send). "
           "Fix: sudo ip route add 224.0.0.0/4 dev lo   (local only; use your network interface instead of lo "
           "to reach other machines)" +
           tail;
  }
  return head + ": lcm_create failed (LCM printed the reason above: check the address, port and interface in the URL)" +
         tail;
}

LcmStart start_lcm(const LcmConfig& config) {
  LcmStart result;
  auto lcm = std::make_unique<lcm::LCM>(config.url);
  if (lcm->good()) {
    result.lcm = std::move(lcm);
    return result;
  }
  const std::string why = explain_lcm_failure(config.url, read_text("/proc/net/route"));
  if (!config.allow_without_telemetry) throw TelemetryStartError(why);
  result.warning = why + " -- continuing WITHOUT telemetry (lcm.allow_without_telemetry: true)";
  return result;
}

}  // namespace stiffrt::firmware_rt
