#pragma once
// Bus URIs, as written in configs and on the command line:
//   socketcan:can0                      raw SocketCAN socket on can0
//   socketcan:vcan0?fd=1                ... with CAN FD
//   socketcan:can0?filter=123:7FF,00000200:1FFFFF00&retries=16
//                                       receive filters id:mask (hex; 8 digits =
//                                       extended id), TX retry budget
//   udp://127.0.0.1:20000?remote=127.0.0.1:20001[&fd=0]
//                                       cannelloni over UDP, local then remote
//   loopback:sim[?capacity=1024]        in-process named bus
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "stiffrt/drivers/buses/bus_error.hpp"
#include "stiffrt/drivers/buses/can_bus.hpp"

namespace stiffrt::drivers {

struct BusUri {
  std::string scheme;  // "socketcan", "udp", "loopback"
  std::string target;  // interface, local host:port, or bus name
  std::vector<std::pair<std::string, std::string>> params;
};

// Throws BusOpenError(kBadUri) naming the URI, what is wrong and the forms accepted.
BusUri parse_bus_uri(std::string_view uri);

// Start-up: opens the bus a URI names. Throws BusOpenError: kBadUri for a
// wrong URI, kNoInterface for a missing interface, kNoAfCan where the kernel
// has no SocketCAN, kSystem otherwise.
std::unique_ptr<CanBus> open_bus(std::string_view uri);

}  // namespace stiffrt::drivers
