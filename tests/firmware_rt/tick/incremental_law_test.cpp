// The demos run the incremental stiffness law, eq. (3), not the direct law
// in disguise: the runtime re-anchors τc to Jᵀ Kc e whenever the two differ
// by more than controller.reanchor_bound_Nm (0.05 N·m), which would mask a
// wrong increment. Over each demo's whole push (lockstep, simulated robot),
// the count of re-anchors stays at or near zero and the largest difference
// stays well inside the bound; the count reaches the summary and the LCM
// timing stream.
#include <gtest/gtest.h>

#include <string>

#include "lockstep_harness.hpp"
#include "stiffrt/firmware_rt/configuration/runtime_config.hpp"

namespace stiffrt::firmware_rt::test {
namespace {

struct Demo {
  std::string config;
  double seconds;  // through the push and the nullspace optimisation after it
};

class IncrementalLawOnDemo : public ::testing::TestWithParam<Demo> {};

// Stated bound: at most kMaxReanchors re-anchors per run, and the largest
// |τc,eq.(3) − Jᵀ Kc e| at most half the re-anchor bound.
constexpr std::uint64_t kMaxReanchors = 0;

TEST_P(IncrementalLawOnDemo, ReanchorsStayAtZeroOverThePush) {
  LockstepRun run(load_runtime_config(ready_config(GetParam().config)));
  const auto ticks = static_cast<std::uint64_t>(GetParam().seconds * run.runtime().config().loop.rate_hz);
  run.run_ticks(ticks);
  ASSERT_EQ(run.mode(), Mode::kActive);
  // The last timing sample the loop published carries the count so far.
  TimingSample sample, last;
  bool have_timing = false;
  while (run.runtime().telemetry_rings().timing.try_pop(sample)) {
    last = sample;
    have_timing = true;
  }
  run.stop();
  const RunSummary s = run.runtime().summary();
  ASSERT_GT(s.active_ticks, ticks / 2) << "the demo was not active long enough to say anything";
  EXPECT_EQ(s.reanchor_bound_Nm, 0.05);
  EXPECT_LE(s.reanchors, kMaxReanchors) << GetParam().config << ": largest difference "
                                        << s.incremental_difference_max_Nm << " N·m";
  EXPECT_GT(s.incremental_difference_max_Nm, 0.0);  // the increment and the direct law are computed apart
  EXPECT_LE(s.incremental_difference_max_Nm, 0.5 * s.reanchor_bound_Nm);
  ASSERT_TRUE(have_timing);
  EXPECT_LE(last.reanchors, s.reanchors);
  EXPECT_GT(last.tick, 0);
}

INSTANTIATE_TEST_SUITE_P(Demos, IncrementalLawOnDemo,
                         ::testing::Values(Demo{"demo_4link_sim.yaml", 6.0}, Demo{"demo_lwr4_sim.yaml", 8.0}),
                         [](const auto& info) { return info.param.config.substr(0, info.param.config.find('.')); });

}  // namespace
}  // namespace stiffrt::firmware_rt::test
