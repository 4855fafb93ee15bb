// The threads of a run, as ThreadSanitizer sees them (scripts/test-tsan runs
// these with the other thread suites): the CAN recorder's writer thread
// draining what an RT-side thread records, and a real-time run of the
// executable with every non-RT thread on (telemetry, command receiver,
// recorder writer, status) beside the RT thread.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "stiffrt/drivers/buses/can_frame.hpp"
#include "stiffrt/firmware_rt/reporting/can_recorder.hpp"
#include "subprocess.hpp"

namespace stiffrt::firmware_rt {
namespace {

std::string temp_path(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("stiffrt_threads_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

std::size_t count_lines(const std::string& path) {
  std::ifstream in(path);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

// Every frame the producer thread recorded is either a line of the file or
// counted as dropped; written() is the file's line count.
TEST(CanRecorderThreads, TheWriterThreadWritesWhatTheRtSideRecords) {
  const std::string path = temp_path("threads.log");
  CanRecorder recorder(path, {"can0", "can1"});
  recorder.start();
  constexpr int kTicks = 3000, kFramesPerTick = 4;
  std::thread rt([&] {
    std::vector<drivers::CanFrame> frames(kFramesPerTick);
    for (int tick = 0; tick < kTicks; ++tick) {
      for (int i = 0; i < kFramesPerTick; ++i) {
        frames[static_cast<std::size_t>(i)].id = static_cast<std::uint32_t>(1 + i);
        frames[static_cast<std::size_t>(i)].len = 8;
        frames[static_cast<std::size_t>(i)].bus = static_cast<std::uint8_t>(i % 2);
      }
      recorder.record(frames, tick % 2 ? drivers::Direction::kRx : drivers::Direction::kTx,
                      static_cast<std::int64_t>(tick) * 1000000);
    }
  });
  rt.join();
  recorder.stop();
  EXPECT_EQ(recorder.written() + recorder.dropped(), static_cast<std::uint64_t>(kTicks * kFramesPerTick));
  EXPECT_EQ(recorder.write_errors(), 0u);
  EXPECT_EQ(count_lines(path), recorder.written());
}

// The executable in real time with all its threads: it must end as asked
// (exit 0), and under ThreadSanitizer without a report.
TEST(RuntimeThreads, ARealTimeRunWithTelemetryCommandsAndRecorderEndsCleanly) {
  const std::string config = temp_path("threads.yaml");
  std::ifstream in(std::string(STIFFRT_TEST_DATA_DIR) + "/lcm_e2e_4link.yaml");
  std::ostringstream text;
  text << in.rdbuf();
  std::string t = text.str();
  const std::string relative = "../../../config/";
  for (std::size_t at = 0; (at = t.find(relative, at)) != std::string::npos;) {
    t.replace(at, relative.size(), std::string(STIFFRT_CONFIG_DIR) + "/");
  }
  // The command channel on memq:// (one process): its thread without a network.
  const std::string lcm = "lcm:\n  allow_without_telemetry: true\n";
  t.replace(t.find(lcm), lcm.size(), "lcm:\n  command_channel_enabled: true\n  timing_period_ticks: 50\n");
  std::ofstream(config) << t;
  const std::string log = temp_path("threads_run.log");
  const auto r = stiffrt::test::run({STIFFRT_BIN, "--config", config, "--lcm-url", "memq://", "--seconds", "0.5",
                                     "--record-can", log},
                                    "threads_run");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("ThreadSanitizer"), std::string::npos) << r.err;
  EXPECT_GT(count_lines(log), 0u);
}

}  // namespace
}  // namespace stiffrt::firmware_rt
