// The drives' temperatures on LCM: the OpenArm demo in lockstep (Damiao
// drives, simulated), its rings drained by the real publisher onto memq://,
// the joint_state messages decoded by LCM's generated code. The simulated
// drive reports MOS 32 + 10 l² and rotor 30 + 20 l² °C for the load
// l = τ / TMAX of the same reply (sim_bus/src/damiao_drive.cpp), each sent
// as a whole byte, so rotor − 30 = 2 (MOS − 32) up to that rounding and the
// MOS never reads below 32 (the demo's light push keeps l under 0.3: 32 and
// 30 °C, which a swap of the two fields would turn round); an MIT arm has no
// rotor temperature (NaN).
#include <gtest/gtest.h>

#include <cmath>
#include <lcm/lcm-cpp.hpp>
#include <stiffrt_lcm/joint_state.hpp>
#include <vector>

#include "lockstep_harness.hpp"
#include "stiffrt/firmware_rt/telemetry/channels.hpp"
#include "stiffrt/firmware_rt/telemetry/telemetry_publisher.hpp"

namespace stiffrt::firmware_rt::test {
namespace {

struct Collected {
  std::vector<stiffrt_lcm::joint_state> joints;
  void on(const lcm::ReceiveBuffer*, const std::string&, const stiffrt_lcm::joint_state* m) { joints.push_back(*m); }
};

// Runs `config` in lockstep for `ticks`, publishing its telemetry on memq.
std::vector<stiffrt_lcm::joint_state> joint_states(const std::string& config, int ticks) {
  lcm::LCM lcm("memq://");
  EXPECT_TRUE(lcm.good());
  const auto channels = ChannelNames::with_prefix("TEMP_");
  Collected got;
  lcm.subscribe(channels.joint_state, &Collected::on, &got);
  LockstepRun run(load_runtime_config(ready_config(config)));
  TelemetryPublisher publisher(&lcm, run.runtime().telemetry_rings(), channels);
  for (int k = 0; k < ticks && run.tick(); ++k) {
    if (k % 100 == 0) {
      publisher.drain_once();
      while (lcm.handleTimeout(0) > 0) {
      }
    }
  }
  publisher.drain_once();
  while (lcm.handleTimeout(0) > 0) {
  }
  return got.joints;
}

TEST(DriveTemperatureTelemetry, DamiaoMosAndRotorTemperaturesReachJointState) {
  const auto joints = joint_states("demo_openarm_sim.yaml", 3000);
  ASSERT_GT(joints.size(), 10u);
  int checked = 0;
  for (const auto& m : joints) {
    ASSERT_EQ(m.drive_temperature_C.size(), static_cast<std::size_t>(m.n));
    ASSERT_EQ(m.rotor_temperature_C.size(), static_cast<std::size_t>(m.n));
    if (m.stale[0] || m.tick < 100) continue;  // before the first replies
    for (int i = 0; i < m.n; ++i) {
      const double mos = m.drive_temperature_C[i], rotor = m.rotor_temperature_C[i];
      ASSERT_TRUE(std::isfinite(mos) && std::isfinite(rotor)) << "joint " << i + 1 << " tick " << m.tick;
      EXPECT_GE(mos, 32.0);  // the MOS field, not the rotor's 30 at no load, nor 0
      EXPECT_LE(mos, 42.0);
      EXPECT_NEAR(rotor - 30.0, 2.0 * (mos - 32.0), 3.0) << "joint " << i + 1 << " tick " << m.tick;
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
}

TEST(DriveTemperatureTelemetry, AnMitArmHasNoRotorTemperature) {
  const auto joints = joint_states("demo_4link_sim.yaml", 1000);
  ASSERT_GT(joints.size(), 10u);
  const auto& m = joints.back();
  ASSERT_EQ(m.rotor_temperature_C.size(), static_cast<std::size_t>(m.n));
  for (int i = 0; i < m.n; ++i) {
    EXPECT_TRUE(std::isnan(m.rotor_temperature_C[i])) << i;
    EXPECT_TRUE(std::isfinite(m.drive_temperature_C[i])) << i;
  }
}

}  // namespace
}  // namespace stiffrt::firmware_rt::test
