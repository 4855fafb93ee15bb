// LCM command decoder: any bytes on the command channel are decoded,
// validated and either queued as a command the loop can apply (finite, unit
// direction; SPD Kc within the bounds) or rejected with an event - never a
// crash, an exception out of the LCM callback or a huge allocation. Driven
// through CommandReceiver on an in-process LCM (memq://).
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <memory>

#include <lcm/lcm-cpp.hpp>

#include "stiffrt/firmware_rt/telemetry/command_receiver.hpp"

using namespace stiffrt::firmware_rt;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static lcm::LCM lcm("memq://");
  static auto commands = std::make_unique<CommandRing>();
  static auto events = std::make_unique<EventRing>();
  static CommandLimits limits = [] {
    CommandLimits l;
    l.task_dim = 2;
    return l;
  }();
  static CommandReceiver receiver(lcm, "FUZZ_COMMAND", limits, *commands, *events);
  if (!lcm.good()) std::abort();
  lcm.publish("FUZZ_COMMAND", data, static_cast<unsigned int>(size));
  while (lcm.handleTimeout(0) > 0) {
  }
  ValidatedCommand c;
  while (commands->try_pop(c)) {
    if (c.kind == CommandKind::kSetDisturbanceDirection) {
      double n2 = 0.0;
      for (int i = 0; i < c.m; ++i) n2 += c.direction[static_cast<std::size_t>(i)] * c.direction[static_cast<std::size_t>(i)];
      if (!std::isfinite(n2) || std::abs(n2 - 1.0) > 1e-9) std::abort();  // the loop gets a unit vector
    }
    if (c.kind == CommandKind::kSetStiffness && stiffness_problem(c.stiffness_matrix(), limits.stiffness)) std::abort();
  }
  EventSample e;
  while (events->try_pop(e)) {
  }
  return 0;
}
