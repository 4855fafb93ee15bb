#include <gtest/gtest.h>

#include <lcm/lcm-cpp.hpp>
#include <memory>
#include <stiffrt_lcm/cartesian_state.hpp>
#include <stiffrt_lcm/event.hpp>
#include <stiffrt_lcm/joint_state.hpp>
#include <stiffrt_lcm/timing_stats.hpp>
#include <vector>

#include "alloc_counter.hpp"
#include "stiffrt/firmware_rt/telemetry/lcm_start.hpp"
#include "stiffrt/firmware_rt/configuration/runtime_config.hpp"
#include "stiffrt/firmware_rt/safety/safety_state_machine.hpp"
#include "stiffrt/firmware_rt/telemetry/telemetry_publisher.hpp"

namespace stiffrt::firmware_rt {
namespace {

// Collects what arrives on the telemetry channels of an in-process LCM.
struct Listener {
  std::vector<stiffrt_lcm::joint_state> joints;
  std::vector<stiffrt_lcm::cartesian_state> cartesians;
  std::vector<stiffrt_lcm::timing_stats> timings;
  std::vector<stiffrt_lcm::event> events;

  // subscribeFunction (plain function + context), not the pointer-to-member
  // overload: GCC's UBSan miscompiles that one (see command_receiver.cpp).
  template <typename M>
  static void collect(const lcm::ReceiveBuffer*, const std::string&, const M* m, std::vector<M>* out) {
    out->push_back(*m);
  }
  void subscribe(lcm::LCM& lcm, const ChannelNames& ch) {
    lcm.subscribeFunction(ch.joint_state, &collect<stiffrt_lcm::joint_state>, &joints);
    lcm.subscribeFunction(ch.cartesian_state, &collect<stiffrt_lcm::cartesian_state>, &cartesians);
    lcm.subscribeFunction(ch.timing, &collect<stiffrt_lcm::timing_stats>, &timings);
    lcm.subscribeFunction(ch.event, &collect<stiffrt_lcm::event>, &events);
  }
};

void handle_all(lcm::LCM& lcm) {
  while (lcm.handleTimeout(0) > 0) {
  }
}

// RT-style producer -> ring -> publisher -> memq LCM -> subscriber: every
// message arrives with the content it was given and contiguous sequence numbers.
TEST(TelemetryPublisher, MemqRoundTripContiguousSequences) {
  lcm::LCM lcm("memq://");
  ASSERT_TRUE(lcm.good());
  const auto channels = ChannelNames::with_prefix("T_");
  Listener listener;
  listener.subscribe(lcm, channels);

  auto rings = std::make_unique<TelemetryRings>();
  TelemetryProducer producer(*rings);
  SafetyStateMachine sm(&producer.events());
  TelemetryPublisher publisher(&lcm, *rings, channels);

  constexpr int kTicks = 300;
  for (int rounds = 0; rounds < 3; ++rounds) {  // several drains, sequences continue across them
    for (int k = 0; k < kTicks; ++k) {
      const int tick = rounds * kTicks + k;
      JointStateSample j;
      j.tick = tick;
      j.t_s = tick * 1e-3;
      j.mode = sm.mode();
      j.n = 7;
      for (int i = 0; i < 7; ++i) {
        j.q_rad[i] = 0.1 * i + tick;
        j.tau_cmd_Nm[i] = -i;
        j.saturated[i] = (i == 3);
      }
      ASSERT_TRUE(producer.push(j));
      if (tick % 10 == 0) {
        CartesianStateSample c;
        c.tick = tick;
        c.m = 3;
        c.sigma_m = 0.01 * tick;
        c.sfe_axes[2][1] = 1.0;
        c.saturating_joint = 4;
        ASSERT_TRUE(producer.push(c));
      }
      if (tick % 100 == 0) {
        TimingSample t;
        t.tick = tick;
        t.timing.ticks = static_cast<std::uint64_t>(tick);
        ASSERT_TRUE(producer.push(t));
      }
    }
    sm.handle(rounds == 0 ? Trigger::kStart : Trigger::kFeedbackFresh, "round", rounds * kTicks);
    publisher.drain_once();
    handle_all(lcm);
  }

  ASSERT_EQ(listener.joints.size(), 3u * kTicks);
  for (std::size_t i = 0; i < listener.joints.size(); ++i) {
    const auto& j = listener.joints[i];
    ASSERT_EQ(j.seq, static_cast<std::int64_t>(i));
    ASSERT_EQ(j.tick, static_cast<std::int64_t>(i));
    ASSERT_EQ(j.n, 7);
    ASSERT_EQ(j.q_rad.size(), 7u);
    EXPECT_DOUBLE_EQ(j.q_rad[2], 0.2 + static_cast<double>(i));
    EXPECT_EQ(j.tau_cmd_Nm[5], -5.0);
    EXPECT_TRUE(j.saturated[3]);
    EXPECT_FALSE(j.saturated[2]);
  }
  ASSERT_EQ(listener.cartesians.size(), 3u * kTicks / 10);
  for (std::size_t i = 0; i < listener.cartesians.size(); ++i) {
    EXPECT_EQ(listener.cartesians[i].seq, static_cast<std::int64_t>(i));
    EXPECT_EQ(listener.cartesians[i].sfe_axes.size(), 3u);
    EXPECT_EQ(listener.cartesians[i].sfe_axes[2][1], 1.0);
    EXPECT_EQ(listener.cartesians[i].saturating_joint, 4);
  }
  ASSERT_EQ(listener.timings.size(), 9u);
  for (std::size_t i = 0; i < listener.timings.size(); ++i) EXPECT_EQ(listener.timings[i].seq, static_cast<std::int64_t>(i));
  ASSERT_EQ(listener.events.size(), 3u);  // start, feedback_fresh, and a rejected second feedback_fresh
  for (std::size_t i = 0; i < listener.events.size(); ++i) EXPECT_EQ(listener.events[i].seq, static_cast<std::int64_t>(i));
  EXPECT_EQ(listener.events[0].kind, stiffrt_lcm::event::KIND_TRANSITION);
  EXPECT_EQ(listener.events[0].mode, stiffrt_lcm::event::MODE_CONNECT);
  EXPECT_EQ(listener.events[1].mode, stiffrt_lcm::event::MODE_HOLD);
  EXPECT_EQ(listener.events[2].kind, stiffrt_lcm::event::KIND_REJECTED_REQUEST);
  EXPECT_EQ(publisher.published(), 900u + 90u + 9u + 3u);
  EXPECT_EQ(publisher.dropped(), 0u);
}

// When the RT side outpaces the publisher, samples are dropped and counted,
// the producer never blocks, and the drop shows as a sequence gap.
TEST(TelemetryPublisher, FullRingDropsAreCountedAndVisibleAsGap) {
  lcm::LCM lcm("memq://");
  const auto channels = ChannelNames::with_prefix("T_");
  Listener listener;
  listener.subscribe(lcm, channels);
  auto rings = std::make_unique<TelemetryRings>();
  TelemetryProducer producer(*rings);
  TelemetryPublisher publisher(&lcm, *rings, channels);

  const std::size_t capacity = decltype(rings->joint_state)::kCapacity;
  for (std::size_t k = 0; k < capacity + 10; ++k) {
    JointStateSample j;
    j.n = 1;
    producer.push(j);
  }
  EXPECT_EQ(publisher.dropped(), 10u);
  publisher.drain_once();
  JointStateSample j;
  j.n = 1;
  producer.push(j);  // seq capacity + 10
  publisher.drain_once();
  handle_all(lcm);
  ASSERT_EQ(listener.joints.size(), capacity + 1);
  EXPECT_EQ(listener.joints[capacity - 1].seq, static_cast<std::int64_t>(capacity - 1));
  EXPECT_EQ(listener.joints[capacity].seq, static_cast<std::int64_t>(capacity + 10));  // the gap of 10
}

// The RT side of telemetry (stamping and pushing) does not allocate.
TEST(TelemetryProducer, PushDoesNotAllocate) {
  auto rings = std::make_unique<TelemetryRings>();
  TelemetryProducer producer(*rings);
  JointStateSample j;
  CartesianStateSample c;
  TimingSample t;
  test::AllocationCounter counter;
  for (int k = 0; k < 2000; ++k) {  // also past full
    producer.push(j);
    producer.push(c);
    producer.push(t);
  }
  EXPECT_EQ(counter.count(), 0u);
}

// Without LCM (telemetry disabled) samples are drained and counted, not kept.
TEST(TelemetryPublisher, WithoutLcmDrainsAndCountsUnpublished) {
  auto rings = std::make_unique<TelemetryRings>();
  TelemetryProducer producer(*rings);
  TelemetryPublisher publisher(nullptr, *rings, ChannelNames::with_prefix(""));
  JointStateSample j;
  for (int k = 0; k < 5; ++k) producer.push(j);
  EXPECT_EQ(publisher.drain_once(), 5u);
  EXPECT_EQ(publisher.unpublished(), 5u);
  EXPECT_EQ(publisher.published(), 0u);
  EXPECT_EQ(rings->joint_state.size_approx(), 0u);
}

// The background thread publishes everything produced before stop().
TEST(TelemetryPublisher, ThreadPublishesEverythingBeforeStop) {
  lcm::LCM lcm("memq://");
  const auto channels = ChannelNames::with_prefix("T_");
  Listener listener;
  listener.subscribe(lcm, channels);
  auto rings = std::make_unique<TelemetryRings>();
  TelemetryProducer producer(*rings);
  TelemetryPublisher publisher(&lcm, *rings, channels);
  publisher.start();
  std::uint64_t accepted = 0;
  for (int k = 0; k < 5000; ++k) {
    JointStateSample j;
    j.n = 2;
    accepted += producer.push(j) ? 1 : 0;
  }
  publisher.stop();
  handle_all(lcm);
  EXPECT_EQ(listener.joints.size(), accepted);
  EXPECT_EQ(accepted + publisher.dropped(), 5000u);
  for (std::size_t i = 1; i < listener.joints.size(); ++i) EXPECT_GT(listener.joints[i].seq, listener.joints[i - 1].seq);
}

constexpr const char* kRouteHeader =
    "Iface\tDestination\tGateway \tFlags\tRefCnt\tUse\tMetric\tMask\t\tMTU\tWindow\tIRTT\n";

// Route table parsing: a multicast route or a default route carries 224.0.0.0/4; a /24 does not.
TEST(LcmStart, MulticastRouteDetection) {
  const std::string only_lan = std::string(kRouteHeader) + "eth0\t0001A8C0\t00000000\t0001\t0\t0\t0\t00FFFFFF\t0\t0\t0\n";
  const std::string multicast = only_lan + "lo\t000000E0\t00000000\t0001\t0\t0\t0\t000000F0\t0\t0\t0\n";
  const std::string with_default = only_lan + "eth0\t00000000\t0101A8C0\t0003\t0\t0\t0\t00000000\t0\t0\t0\n";
  const std::string down_multicast = only_lan + "lo\t000000E0\t00000000\t0000\t0\t0\t0\t000000F0\t0\t0\t0\n";
  EXPECT_FALSE(routes_cover_multicast(only_lan));
  EXPECT_TRUE(routes_cover_multicast(multicast));
  EXPECT_TRUE(routes_cover_multicast(with_default));
  EXPECT_FALSE(routes_cover_multicast(down_multicast));
  EXPECT_FALSE(routes_cover_multicast(""));
}

// The failure text names the cause and the exact fix.
TEST(LcmStart, ExplainsNoMulticastRouteAndUnknownProvider) {
  const std::string no_route = std::string(kRouteHeader) + "eth0\t0001A8C0\t00000000\t0001\t0\t0\t0\t00FFFFFF\t0\t0\t0\n";
  const auto udpm = explain_lcm_failure("udpm://239.255.76.67:7667?ttl=0", no_route);
  EXPECT_NE(udpm.find("no multicast route"), std::string::npos) << udpm;
  EXPECT_NE(udpm.find("sudo ip route add 224.0.0.0/4 dev lo"), std::string::npos) << udpm;
  EXPECT_NE(udpm.find("lcm.allow_without_telemetry: true"), std::string::npos) << udpm;
  const auto bogus = explain_lcm_failure("bogus://x", no_route);
  EXPECT_NE(bogus.find("unknown LCM provider 'bogus'"), std::string::npos) << bogus;
}

// A URL LCM cannot open stops start-up, unless the config allows running without telemetry.
TEST(LcmStart, FailureStopsStartupUnlessAllowed) {
  LcmConfig config;
  config.url = "bogus://nowhere";
  config.allow_without_telemetry = false;
  try {
    start_lcm(config);
    FAIL() << "bogus URL accepted";
  } catch (const TelemetryStartError& e) {
    EXPECT_NE(std::string(e.what()).find("LCM could not start on 'bogus://nowhere'"), std::string::npos);
  }
  config.allow_without_telemetry = true;
  const auto started = start_lcm(config);
  EXPECT_EQ(started.lcm, nullptr);
  EXPECT_NE(started.warning.find("WITHOUT telemetry"), std::string::npos);
  config.url = "memq://";
  EXPECT_NE(start_lcm(config).lcm, nullptr);
}

}  // namespace
}  // namespace stiffrt::firmware_rt
