// Kernel report on fake /sys and /proc trees: PREEMPT_RT from either source,
// CPU isolation of the RT thread's CPU, RT throttling, and the advice that
// follows; plus agreement with uname() on this machine.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "stiffrt/firmware_rt/platform/kernel_check.hpp"

using namespace stiffrt::firmware_rt;
namespace fs = std::filesystem;

namespace {

// A fake root directory, removed at the end of the test.
class FakeRoot {
 public:
  FakeRoot() : dir_(fs::temp_directory_path() / ("stiffrt_fake_root_" + std::to_string(::getpid()) + "_" +
                                                  std::to_string(counter_++))) {
    fs::create_directories(dir_);
  }
  ~FakeRoot() { fs::remove_all(dir_); }
  void write(const std::string& path, const std::string& text) const {
    const fs::path p = dir_ / path;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
  }
  // A well-tuned robot PC: PREEMPT_RT, CPU 1 isolated and tickless, IRQs on CPU 0, no throttling.
  void tuned_rt_kernel() const {
    write("sys/kernel/realtime", "1\n");
    write("proc/sys/kernel/version", "#1 SMP PREEMPT_RT Debian 6.1.115-1 (2024-11-01)\n");
    write("sys/devices/system/cpu/isolated", "1\n");
    write("sys/devices/system/cpu/nohz_full", "1\n");
    write("proc/sys/kernel/sched_rt_runtime_us", "-1\n");
    write("proc/irq/default_smp_affinity", "1\n");
  }
  const fs::path& path() const { return dir_; }

 private:
  static inline int counter_ = 0;
  fs::path dir_;
};

bool any_advice_mentions(const KernelReport& r, const std::string& word) {
  for (const auto& a : r.advice) {
    if (a.find(word) != std::string::npos) return true;
  }
  return false;
}

}  // namespace

// A tuned PREEMPT_RT machine with the RT thread on its isolated CPU needs nothing changed.
TEST(KernelCheck, TunedRtKernelGivesNoAdvice) {
  FakeRoot root;
  root.tuned_rt_kernel();
  const KernelReport r = inspect_kernel(root.path(), 1);
  EXPECT_TRUE(r.preempt_rt);
  EXPECT_EQ(r.kernel_version, "#1 SMP PREEMPT_RT Debian 6.1.115-1 (2024-11-01)");
  ASSERT_TRUE(r.isolated_cpus.has_value());
  EXPECT_EQ(*r.isolated_cpus, std::vector<int>{1});
  EXPECT_EQ(r.rt_runtime_us, -1);
  EXPECT_EQ(r.default_irq_affinity_mask, 1ULL);
  EXPECT_TRUE(r.advice.empty()) << format_kernel_report(r);
  EXPECT_NE(format_kernel_report(r).find("kernel: PREEMPT_RT"), std::string::npos);
}

// Either source suffices: /sys/kernel/realtime = 1, or PREEMPT_RT in uname -v.
TEST(KernelCheck, PreemptRtFromEitherSource) {
  FakeRoot flag_only;
  flag_only.write("sys/kernel/realtime", "1\n");
  flag_only.write("proc/sys/kernel/version", "#1 SMP PREEMPT_DYNAMIC\n");
  EXPECT_TRUE(inspect_kernel(flag_only.path(), -1).preempt_rt);

  FakeRoot version_only;  // older RT kernels have no /sys/kernel/realtime
  version_only.write("proc/sys/kernel/version", "#1 SMP PREEMPT_RT Debian\n");
  EXPECT_TRUE(inspect_kernel(version_only.path(), -1).preempt_rt);

  FakeRoot neither;
  neither.write("sys/kernel/realtime", "0\n");
  neither.write("proc/sys/kernel/version", "#1 SMP PREEMPT_DYNAMIC Debian 6.1.0-28\n");
  const KernelReport r = inspect_kernel(neither.path(), -1);
  EXPECT_FALSE(r.preempt_rt);
  EXPECT_TRUE(any_advice_mentions(r, "linux-image-rt")) << format_kernel_report(r);
  EXPECT_NE(format_kernel_report(r).find("not PREEMPT_RT"), std::string::npos);
}

// The RT CPU outside isolcpus/nohz_full, IRQs allowed on it and RT throttling each get one line of advice.
TEST(KernelCheck, UntunedCpuGetsIsolationAdvice) {
  FakeRoot root;
  root.tuned_rt_kernel();
  root.write("sys/devices/system/cpu/isolated", "\n");          // no isolcpus=
  root.write("sys/devices/system/cpu/nohz_full", "(null)\n");   // no nohz_full=
  root.write("proc/irq/default_smp_affinity", "3\n");           // CPUs 0 and 1
  root.write("proc/sys/kernel/sched_rt_runtime_us", "950000\n");
  const KernelReport r = inspect_kernel(root.path(), 1);
  EXPECT_TRUE(r.preempt_rt);
  ASSERT_TRUE(r.isolated_cpus.has_value());
  EXPECT_TRUE(r.isolated_cpus->empty());
  EXPECT_EQ(r.advice.size(), 4u) << format_kernel_report(r);
  EXPECT_TRUE(any_advice_mentions(r, "isolcpus=1"));
  EXPECT_TRUE(any_advice_mentions(r, "nohz_full=1"));
  EXPECT_TRUE(any_advice_mentions(r, "irqaffinity="));
  EXPECT_TRUE(any_advice_mentions(r, "sched_rt_runtime_us = 950000"));
}

// Without a pinned RT thread there is no CPU to check; a missing tree is "unknown", not an error.
TEST(KernelCheck, MissingFilesAreUnknownNotErrors) {
  FakeRoot empty;
  const KernelReport r = inspect_kernel(empty.path(), 2);
  EXPECT_FALSE(r.preempt_rt);
  EXPECT_TRUE(r.kernel_version.empty());
  EXPECT_FALSE(r.isolated_cpus.has_value());
  EXPECT_FALSE(r.rt_runtime_us.has_value());
  EXPECT_EQ(r.advice.size(), 1u);  // only "not PREEMPT_RT": nothing known about isolation
  EXPECT_NE(format_kernel_report(r).find("isolated cpus: unknown"), std::string::npos);
}

TEST(KernelCheck, CpuListsParseAsTheKernelWritesThem) {
  EXPECT_EQ(parse_cpu_list("0-2,5\n"), (std::vector<int>{0, 1, 2, 5}));
  EXPECT_EQ(parse_cpu_list("3"), (std::vector<int>{3}));
  EXPECT_EQ(parse_cpu_list("(null)"), std::vector<int>{});
  EXPECT_EQ(parse_cpu_list(""), std::vector<int>{});
  for (const char* bad : {"1-", "-1", "a", "3-1", "1,,2", "1;2", "99999"}) {
    EXPECT_FALSE(parse_cpu_list(bad).has_value()) << bad;
  }
}

// /proc/sys/kernel/version is what uname(2) calls version, so the rooted
// report at "/" agrees with rt_setup's uname()-based detection.
TEST(KernelCheck, RootedReportAgreesWithUnameOnThisMachine) {
  RtSyscalls real;
  const KernelReport r = inspect_kernel("/", -1);
  EXPECT_EQ(r.preempt_rt, kernel_is_preempt_rt(real));
  EXPECT_EQ(r.kernel_version, real.kernel_version());
}
