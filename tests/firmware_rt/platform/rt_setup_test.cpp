#include "stiffrt/firmware_rt/platform/rt_setup.hpp"

#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <string>
#include <thread>

namespace stiffrt::firmware_rt {
namespace {

// Syscall seam whose results the test chooses.
class FakeSyscalls : public RtSyscalls {
 public:
  int mlock_err = 0, fifo_err = 0, affinity_err = 0, rlimit_err = 0;
  std::size_t stack_limit = 8 * 1024 * 1024;
  int cpus = 4;
  std::optional<std::string> realtime_flag;
  std::string version = "#1 SMP PREEMPT_DYNAMIC Debian";
  int fifo_priority_seen = -1, cpu_seen = -1, excluded_seen = -1, exclude_err = 0;

  int lock_all_memory() override { return mlock_err; }
  int stack_limit_bytes(std::size_t& out) override {
    out = stack_limit;
    return rlimit_err;
  }
  int set_fifo_priority(int p) override {
    fifo_priority_seen = p;
    return fifo_err;
  }
  int set_cpu_affinity(int cpu) override {
    cpu_seen = cpu;
    return affinity_err;
  }
  int exclude_cpu_from_affinity(int cpu) override {
    excluded_seen = cpu;
    return exclude_err;
  }
  int online_cpu_count() override { return cpus; }
  std::optional<std::string> read_file(const std::string& path) override {
    return path == "/sys/kernel/realtime" ? realtime_flag : std::nullopt;
  }
  std::string kernel_version() override { return version; }
};

RtSetupOptions options(RtPolicy policy) {
  RtSetupOptions o;
  o.policy = policy;
  o.priority = 80;
  o.cpu = 1;
  o.prefault_stack_bytes = 64 * 1024;
  return o;
}

std::string enforce_error(FakeSyscalls& sys, RtSetupOptions o = options(RtPolicy::kEnforce)) {
  try {
    apply_rt_setup(o, sys);
  } catch (const RtSetupError& e) {
    return e.what();
  }
  return "no error";
}

// With every step succeeding both policies report every step done, no warnings.
TEST(RtSetup, AllStepsSucceed) {
  for (auto policy : {RtPolicy::kEnforce, RtPolicy::kBestEffort}) {
    FakeSyscalls sys;
    const auto report = apply_rt_setup(options(policy), sys);
    EXPECT_TRUE(report.memory_locked && report.stack_prefaulted && report.fifo_priority_set && report.cpu_pinned);
    EXPECT_TRUE(report.warnings.empty());
    EXPECT_EQ(sys.fifo_priority_seen, 80);
    EXPECT_EQ(sys.cpu_seen, 1);
  }
}

// Enforce: each failing step stops start-up with a message naming the step and errno.
TEST(RtSetup, EnforceFailsNamingStepAndErrno) {
  {
    FakeSyscalls sys;
    sys.mlock_err = EPERM;
    const auto msg = enforce_error(sys);
    EXPECT_NE(msg.find("mlockall(MCL_CURRENT|MCL_FUTURE) failed"), std::string::npos) << msg;
    EXPECT_NE(msg.find("errno 1"), std::string::npos) << msg;
    EXPECT_NE(msg.find("best_effort"), std::string::npos) << msg;
  }
  {
    FakeSyscalls sys;
    sys.fifo_err = EPERM;
    const auto msg = enforce_error(sys);
    EXPECT_NE(msg.find("SCHED_FIFO priority 80 failed"), std::string::npos) << msg;
    EXPECT_NE(msg.find("CAP_SYS_NICE"), std::string::npos) << msg;
  }
  {
    FakeSyscalls sys;
    sys.affinity_err = EINVAL;
    const auto msg = enforce_error(sys);
    EXPECT_NE(msg.find("CPU affinity to cpu 1 failed"), std::string::npos) << msg;
    EXPECT_NE(msg.find("errno 22"), std::string::npos) << msg;
  }
  {
    FakeSyscalls sys;
    sys.cpus = 1;
    const auto msg = enforce_error(sys);
    EXPECT_NE(msg.find("only 1 CPUs online"), std::string::npos) << msg;
  }
  {
    FakeSyscalls sys;
    sys.stack_limit = 32 * 1024;
    const auto msg = enforce_error(sys);
    EXPECT_NE(msg.find("stack prefault of 65536 bytes failed: only 32768 bytes of stack are free"), std::string::npos)
        << msg;
  }
  {
    FakeSyscalls sys;
    auto o = options(RtPolicy::kEnforce);
    o.priority = 120;
    EXPECT_NE(enforce_error(sys, o).find("priority out of range"), std::string::npos);
  }
}

// Best effort: every step is tried, one warning per failed step, no throw.
TEST(RtSetup, BestEffortCollectsOneWarningPerFailedStep) {
  FakeSyscalls sys;
  sys.mlock_err = ENOMEM;
  sys.fifo_err = EPERM;
  sys.affinity_err = EINVAL;
  const auto report = apply_rt_setup(options(RtPolicy::kBestEffort), sys);
  EXPECT_FALSE(report.memory_locked);
  EXPECT_TRUE(report.stack_prefaulted);
  EXPECT_FALSE(report.fifo_priority_set);
  EXPECT_FALSE(report.cpu_pinned);
  ASSERT_EQ(report.warnings.size(), 3u);
  EXPECT_NE(report.warnings[0].find("mlockall"), std::string::npos);
  EXPECT_NE(report.warnings[1].find("SCHED_FIFO"), std::string::npos);
  EXPECT_NE(report.warnings[2].find("CPU affinity"), std::string::npos);
  EXPECT_EQ(sys.cpu_seen, 1) << "later steps still tried after an earlier failure";
}

// PREEMPT_RT is recognised from /sys/kernel/realtime or from uname -v.
TEST(RtSetup, DetectsPreemptRt) {
  FakeSyscalls sys;
  EXPECT_FALSE(kernel_is_preempt_rt(sys));
  sys.realtime_flag = "1\n";
  EXPECT_TRUE(kernel_is_preempt_rt(sys));
  sys.realtime_flag = "0\n";
  EXPECT_FALSE(kernel_is_preempt_rt(sys));
  sys.version = "#1 SMP PREEMPT_RT Debian 6.1.0-rt";
  EXPECT_TRUE(kernel_is_preempt_rt(sys));
}

// The real best-effort path on this machine (privileged or not) never throws,
// and every step it reports as not done has exactly one warning.
TEST(RtSetup, RealBestEffortReportIsConsistent) {
  RtSetupReport report;
  std::thread worker([&] {  // a throwaway thread, so SCHED_FIFO/affinity do not stick to the test runner
    RtSetupOptions o;
    o.policy = RtPolicy::kBestEffort;
    o.priority = 1;
    o.cpu = 0;
    o.prefault_stack_bytes = 128 * 1024;
    report = apply_rt_setup(o);
  });
  worker.join();
  munlockall();
  const int failed = !report.memory_locked + !report.stack_prefaulted + !report.fifo_priority_set + !report.cpu_pinned;
  EXPECT_EQ(static_cast<int>(report.warnings.size()), failed);
  for (const auto& w : report.warnings) EXPECT_NE(w.find("rt setup (best_effort)"), std::string::npos) << w;
  EXPECT_FALSE(report.kernel_version.empty());
}

// A prefault larger than the thread's real stack is refused (not a crash):
// enforce throws, best_effort warns. std::thread stacks are far below 64 MiB.
TEST(RtSetup, RealPrefaultLargerThanThreadStackIsRefused) {
  RtSetupOptions o;
  o.lock_memory = false;
  o.priority = 0;
  o.cpu = -1;
  o.prefault_stack_bytes = 64u * 1024 * 1024;
  std::string enforce_message;
  RtSetupReport best;
  std::thread worker([&] {
    o.policy = RtPolicy::kEnforce;
    try {
      apply_rt_setup(o);
    } catch (const RtSetupError& e) {
      enforce_message = e.what();
    }
    o.policy = RtPolicy::kBestEffort;
    best = apply_rt_setup(o);
  });
  worker.join();
  EXPECT_NE(enforce_message.find("stack prefault of 67108864 bytes failed: only"), std::string::npos)
      << enforce_message;
  EXPECT_FALSE(best.stack_prefaulted);
  ASSERT_EQ(best.warnings.size(), 1u);
  EXPECT_NE(best.warnings[0].find("bytes of stack are free"), std::string::npos) << best.warnings[0];
}

// keep_off_cpu: no RT CPU, nothing done; otherwise the non-RT mask loses it,
// and a failure is a warning naming the CPU (never an exception: it only
// moves non-RT work).
TEST(KeepOffCpu, DoesNothingWithoutAnRtCpu) {
  FakeSyscalls sys;
  EXPECT_EQ(keep_off_cpu(-1, sys), "");
  EXPECT_EQ(sys.excluded_seen, -1);
}

TEST(KeepOffCpu, ExcludesTheRtCpuOrWarns) {
  FakeSyscalls sys;
  EXPECT_EQ(keep_off_cpu(1, sys), "");
  EXPECT_EQ(sys.excluded_seen, 1);
  sys.exclude_err = EINVAL;
  EXPECT_EQ(keep_off_cpu(0, sys), "non-RT threads share cpu 0 with the RT thread (no other CPU is allowed)");
  sys.exclude_err = EPERM;
  EXPECT_NE(keep_off_cpu(0, sys).find("cpu 0"), std::string::npos);
}

// The real call, on a thread of its own (its mask dies with it): the CPU
// leaves the mask and every other CPU stays; with one CPU allowed, EINVAL and
// the mask unchanged.
TEST(KeepOffCpu, RealAffinityLosesExactlyThatCpu) {
  std::thread([] {
    cpu_set_t before;
    CPU_ZERO(&before);
    ASSERT_EQ(pthread_getaffinity_np(pthread_self(), sizeof(before), &before), 0);
    int cpu = -1;
    for (int c = 0; c < CPU_SETSIZE && cpu < 0; ++c) {
      if (CPU_ISSET(c, &before)) cpu = c;
    }
    ASSERT_GE(cpu, 0);
    const std::string warning = keep_off_cpu(cpu);
    cpu_set_t after;
    CPU_ZERO(&after);
    ASSERT_EQ(pthread_getaffinity_np(pthread_self(), sizeof(after), &after), 0);
    if (CPU_COUNT(&before) == 1) {
      EXPECT_NE(warning, "");
      EXPECT_TRUE(CPU_EQUAL(&before, &after));
      return;
    }
    EXPECT_EQ(warning, "");
    EXPECT_FALSE(CPU_ISSET(cpu, &after));
    EXPECT_EQ(CPU_COUNT(&after), CPU_COUNT(&before) - 1);
    for (int c = 0; c < CPU_SETSIZE; ++c) {
      if (c == cpu) continue;
      EXPECT_EQ(CPU_ISSET(c, &after) != 0, CPU_ISSET(c, &before) != 0) << "cpu " << c;
    }
  }).join();
}

}  // namespace
}  // namespace stiffrt::firmware_rt
