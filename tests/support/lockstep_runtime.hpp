// A Runtime in lockstep against its in-process simulated robot, as the loop
// tests build it, and ticking it until it reaches a mode. Header-only: the
// including test links stiffrt::firmware_rt_lib and stiffrt::sim_link.
#pragma once
#include "stiffrt/firmware_rt/tick/runtime.hpp"
#include "stiffrt/sim_link/simulated_link.hpp"

namespace stiffrt::test_support {

// Virtual time: the simulated robot is advanced by the loop's own ticks.
inline firmware_rt::RuntimeOptions lockstep_options() {
  firmware_rt::RuntimeOptions o;
  o.lockstep = true;
  o.make_link = sim_link::robot_link_factory();
  return o;
}

// Ticks until the mode is `target`, at most max_ticks (a loop that never
// gets there fails the test instead of hanging it); whether it got there.
inline bool run_until(firmware_rt::Runtime& rt, firmware_rt::Mode target, int max_ticks) {
  for (int i = 0; i < max_ticks && rt.mode() != target; ++i) {
    if (!rt.tick()) return false;
  }
  return rt.mode() == target;
}

}  // namespace stiffrt::test_support
