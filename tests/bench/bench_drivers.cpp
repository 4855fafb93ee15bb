// Driver-layer costs per 1 kHz tick: the MIT codec, the joint map for a
// 7-joint arm (encode 7 commands + decode 7 replies), and a loopback round
// trip of 14 frames (7 commands out, 7 replies back) with a simulated drive.
#include <benchmark/benchmark.h>

#include <array>

#include "stiffrt/drivers/buses/cannelloni.hpp"
#include "stiffrt/drivers/joint_map/joint_bus_map.hpp"
#include "stiffrt/drivers/buses/loopback_bus.hpp"
#include "stiffrt/drivers/protocols/mit/mit_protocol.hpp"

using namespace stiffrt::drivers;

namespace {
const char* kArm7 =
    "buses:\n"
    "  - {name: a, uri: \"loopback:bench_a\"}\n"
    "  - {name: b, uri: \"loopback:bench_b\"}\n"
    "  - {name: c, uri: \"loopback:bench_c\"}\n"
    "joints:\n"
    "  - {bus: a, drive_id: 1}\n  - {bus: a, drive_id: 2}\n  - {bus: a, drive_id: 3}\n"
    "  - {bus: b, drive_id: 1}\n  - {bus: b, drive_id: 2, direction: -1}\n"
    "  - {bus: c, drive_id: 1, gear_ratio: 2}\n  - {bus: c, drive_id: 2}\n";

std::array<CanFrame, 7> replies(const JointBusMap& map) {
  std::array<CanFrame, 7> r{};
  for (std::size_t j = 0; j < 7; ++j) {
    MitReply y;
    y.drive_id = map.config().joints[j].drive_id;
    y.position_rad = 0.1 * static_cast<double>(j);
    y.velocity_rad_s = -0.2;
    y.torque_Nm = 1.5;
    MitCodec::encode_reply(y, map.config().joints[j].ranges, 0, 6, r[j]);
    r[j].bus = static_cast<std::uint8_t>(map.config().joints[j].bus_index);
  }
  return r;
}
}  // namespace

static void BM_MitEncodeCommand(benchmark::State& state) {
  const MitRanges r;
  CanFrame f;
  double t = 0.0;
  for (auto _ : state) {
    MitCodec::encode_command(MitCommand{1, 0.5, 1.0, 10.0, 0.5, t}, r, f);
    benchmark::DoNotOptimize(f);
    t += 1e-3;
    if (t > 10) t = -10;
  }
}
BENCHMARK(BM_MitEncodeCommand);

static void BM_MitDecodeReply(benchmark::State& state) {
  const MitRanges r;
  CanFrame f;
  f.len = 6;
  f.data = {0x01, 0x7F, 0xFF, 0x7F, 0xF7, 0xFF};
  MitReply y;
  for (auto _ : state) {
    benchmark::DoNotOptimize(MitCodec::decode_reply(f, r, y));
    benchmark::DoNotOptimize(y);
  }
}
BENCHMARK(BM_MitDecodeReply);

// One tick of the joint map for 7 joints: 7 torque commands encoded, 7
// replies decoded, freshness updated.
static void BM_JointMapEncodeDecode7Joints(benchmark::State& state) {
  JointBusMap map(parse_joint_map(kArm7, "bench"));
  const auto rx = replies(map);
  std::array<double, 7> tau = {1, -2, 3, -4, 5, -6, 7};
  std::array<CanFrame, 7> tx;
  std::uint64_t tick = 0;
  for (auto _ : state) {
    map.encode_torques(tau, tx);
    map.decode(rx, tick);
    map.update_freshness(tick);
    benchmark::DoNotOptimize(tx);
    ++tick;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 14);
}
BENCHMARK(BM_JointMapEncodeDecode7Joints);

// One tick over a loopback bus: the controller sends 7 commands, a simulated
// drive node receives them, decodes them and answers 7 replies, the
// controller receives and decodes them: 14 frames per tick.
static void BM_LoopbackRoundTrip14FramesPerTick(benchmark::State& state) {
  JointBusMap map(parse_joint_map(kArm7, "bench"));
  auto net = LoopbackNetwork::create("bench");
  auto host = net->open_node();
  auto drive = net->open_node();
  const MitRanges r;
  std::array<double, 7> tau = {1, -2, 3, -4, 5, -6, 7};
  std::array<CanFrame, 7> tx;
  std::array<CanFrame, 16> buf;
  std::uint64_t tick = 0;
  for (auto _ : state) {
    map.encode_torques(tau, tx);
    for (auto& f : tx) {
      f.bus = 0;  // one shared bus here: the cost is in the frames, not in the topology
      host->send(f);
    }
    const std::size_t n = drive->receive(buf);
    for (std::size_t i = 0; i < n; ++i) {
      MitCommand c;
      MitCodec::decode_command(buf[i], r, c);
      MitReply y;
      y.drive_id = c.drive_id;
      y.torque_Nm = c.torque_Nm;
      CanFrame reply;
      MitCodec::encode_reply(y, r, 0, 6, reply);
      drive->send(reply);
    }
    const std::size_t m = host->receive(buf);
    map.decode(std::span<const CanFrame>(buf.data(), m), tick);
    net->advance_tick();
    ++tick;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 14);
}
BENCHMARK(BM_LoopbackRoundTrip14FramesPerTick);

static void BM_CannelloniEncodeDecode14Frames(benchmark::State& state) {
  std::array<CanFrame, 14> frames{};
  for (std::size_t i = 0; i < frames.size(); ++i) {
    frames[i].id = static_cast<std::uint32_t>(i + 1);
    frames[i].len = 8;
  }
  std::array<std::uint8_t, 512> packet{};
  std::array<CanFrame, 14> back{};
  std::uint8_t seq = 0;
  for (auto _ : state) {
    const std::size_t n = cannelloni_encode(frames, seq++, packet);
    benchmark::DoNotOptimize(cannelloni_decode(std::span<const std::uint8_t>(packet.data(), n), back));
  }
}
BENCHMARK(BM_CannelloniEncodeDecode14Frames);
