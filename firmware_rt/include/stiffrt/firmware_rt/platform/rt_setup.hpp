#pragma once
// Real-time setup of the calling thread, driven by policy (docs/architecture.md):
//   enforce     — every step must succeed, else throw RtSetupError naming the
//                 step, the errno and the fix;
//   best_effort — try every step, collect one warning per failed step, go on.
// Steps, in order: lock memory (mlockall MCL_CURRENT|MCL_FUTURE), prefault the
// stack, SCHED_FIFO at the configured priority, pin to one CPU.
//
// Every syscall goes through RtSyscalls so tests can make any step fail
// without needing (or lacking) privileges.
#include "stiffrt/error.hpp"
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace stiffrt::firmware_rt {

enum class RtPolicy { kEnforce, kBestEffort };

struct RtSetupOptions {
  RtPolicy policy = RtPolicy::kBestEffort;
  bool lock_memory = true;
  std::size_t prefault_stack_bytes = 512 * 1024;  // 0 skips the step
  int priority = 80;                              // SCHED_FIFO 1..99; 0 keeps SCHED_OTHER
  int cpu = -1;                                   // -1 keeps the inherited affinity
};

// The OS calls, each returning 0 or an errno value.
class RtSyscalls {
 public:
  virtual ~RtSyscalls() = default;
  virtual int lock_all_memory();                        // mlockall(MCL_CURRENT | MCL_FUTURE)
  virtual int stack_limit_bytes(std::size_t& out);      // free stack of this thread (pthread_getattr_np)
  virtual int set_fifo_priority(int priority);          // pthread_setschedparam(self, SCHED_FIFO)
  virtual int set_cpu_affinity(int cpu);                // pthread_setaffinity_np(self, {cpu})
  virtual int exclude_cpu_from_affinity(int cpu);       // self's affinity minus {cpu}; EINVAL if none left
  virtual int online_cpu_count();                       // sysconf(_SC_NPROCESSORS_ONLN)
  virtual std::optional<std::string> read_file(const std::string& path);
  virtual std::string kernel_version();                 // uname().version
};

struct RtSetupReport {
  bool memory_locked = false;
  bool stack_prefaulted = false;
  bool fifo_priority_set = false;
  bool cpu_pinned = false;
  bool preempt_rt = false;       // /sys/kernel/realtime == 1 or "PREEMPT_RT" in uname -v
  std::string kernel_version;
  std::vector<std::string> warnings;  // best_effort: one line per failed step
};

class RtSetupError : public Error {
 public:
  explicit RtSetupError(const std::string& message, ErrorContext context = {})
      : Error(ErrorKind::kRtSetup, message, std::move(context)) {}
};

// Runs the steps on the calling thread. Start-up only (allocates, may throw).
RtSetupReport apply_rt_setup(const RtSetupOptions& options, RtSyscalls& syscalls);
RtSetupReport apply_rt_setup(const RtSetupOptions& options);  // real syscalls

// Start-up, on the main thread before the non-RT threads (telemetry,
// commands, recorder) start, so that they inherit it: keeps this thread and
// its future children off `cpu`, the RT thread's CPU (which pins itself there
// afterwards, explicitly). Their wake-ups then never queue behind, or evict
// the caches of, the 1 kHz loop. cpu < 0: nothing to do. Returns a warning
// line, empty on success (never fatal: it only moves non-RT work).
std::string keep_off_cpu(int cpu, RtSyscalls& syscalls);
std::string keep_off_cpu(int cpu);  // real syscalls

// PREEMPT_RT detection alone (also used by the summary).
bool kernel_is_preempt_rt(RtSyscalls& syscalls);

const char* to_string(RtPolicy policy) noexcept;

}  // namespace stiffrt::firmware_rt
