#pragma once
// A UDP port on 127.0.0.1 that is free right now (bound, read back, released),
// for tests that start a process listening on it. Throws when no socket can
// be bound.
#include <cstdint>

namespace stiffrt::test {

std::uint16_t free_udp_port();

}  // namespace stiffrt::test
