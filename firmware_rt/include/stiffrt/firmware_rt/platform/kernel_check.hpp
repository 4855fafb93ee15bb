#pragma once
// Start-up report on the kernel of a robot PC: is it PREEMPT_RT, which CPUs
// are isolated from the scheduler and from timer ticks, is real-time
// throttling on, and what to change. Everything is read from files under a
// root directory — "/" on the robot, a fake tree in tests — so the report can
// be checked without owning such a kernel:
//   <root>/sys/kernel/realtime              "1" on PREEMPT_RT kernels
//   <root>/proc/sys/kernel/version          the text of `uname -v`
//   <root>/sys/devices/system/cpu/isolated  isolcpus= list, e.g. "1" or "2-3"
//   <root>/sys/devices/system/cpu/nohz_full nohz_full= list ("(null)" if off)
//   <root>/proc/sys/kernel/sched_rt_runtime_us  -1 = RT tasks never throttled
//   <root>/proc/irq/default_smp_affinity    hex CPU mask for new IRQs
// The PREEMPT_RT rule is rt_setup's kernel_is_preempt_rt, fed through
// RootedRtSyscalls, so both reports always agree.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "stiffrt/firmware_rt/platform/rt_setup.hpp"

namespace stiffrt::firmware_rt {

// RtSyscalls whose files live under a root directory and whose kernel
// version comes from <root>/proc/sys/kernel/version instead of uname().
class RootedRtSyscalls : public RtSyscalls {
 public:
  explicit RootedRtSyscalls(std::filesystem::path root) : root_(std::move(root)) {}
  std::optional<std::string> read_file(const std::string& path) override;
  std::string kernel_version() override;

 private:
  std::filesystem::path root_;
};

struct KernelReport {
  bool preempt_rt = false;
  std::string kernel_version;               // uname -v, trimmed; empty when unreadable
  std::optional<std::vector<int>> isolated_cpus;   // absent: file missing or unparsable
  std::optional<std::vector<int>> nohz_full_cpus;
  std::optional<long> rt_runtime_us;        // -1: RT throttling off
  std::optional<unsigned long long> default_irq_affinity_mask;
  int rt_cpu = -1;                          // the CPU the RT thread is pinned to (-1: none)
  std::vector<std::string> advice;          // one line per thing to change, empty when all is well
};

// rt_cpu: the configured rt.cpu (-1 when the RT thread is not pinned).
// Start-up only (allocates); never throws for missing or odd files.
KernelReport inspect_kernel(const std::filesystem::path& root, int rt_cpu);

// A CPU list as the kernel writes it ("0-2,5"); nullopt for anything else.
// An empty string or "(null)" is the empty list.
std::optional<std::vector<int>> parse_cpu_list(std::string_view text);

// "kernel: PREEMPT_RT (…)" plus isolation lines and advice, one a line.
std::string format_kernel_report(const KernelReport& report);

}  // namespace stiffrt::firmware_rt
