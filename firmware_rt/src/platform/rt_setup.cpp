#include "stiffrt/firmware_rt/platform/rt_setup.hpp"

#include <alloca.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>

namespace stiffrt::firmware_rt {

int RtSyscalls::lock_all_memory() { return mlockall(MCL_CURRENT | MCL_FUTURE) == 0 ? 0 : errno; }

int RtSyscalls::stack_limit_bytes(std::size_t& out) {
  // The calling thread's own stack (a std::thread's is not RLIMIT_STACK), minus
  // what is already in use above this frame.
  pthread_attr_t attr;
  if (const int err = pthread_getattr_np(pthread_self(), &attr); err != 0) return err;
  void* base = nullptr;
  std::size_t size = 0;
  const int err = pthread_attr_getstack(&attr, &base, &size);
  pthread_attr_destroy(&attr);
  if (err != 0) return err;
  const char marker = 0;
  const auto top = reinterpret_cast<std::uintptr_t>(base) + size;  // stacks grow down
  const auto here = reinterpret_cast<std::uintptr_t>(&marker);
  const std::size_t used = here < top ? static_cast<std::size_t>(top - here) : 0;
  out = size > used ? size - used : 0;
  return 0;
}

int RtSyscalls::set_fifo_priority(int priority) {
  sched_param param{};
  param.sched_priority = priority;
  return pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);  // returns the errno
}

int RtSyscalls::set_cpu_affinity(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(static_cast<std::size_t>(cpu), &set);
  return pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
}

int RtSyscalls::exclude_cpu_from_affinity(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (const int err = pthread_getaffinity_np(pthread_self(), sizeof(set), &set); err != 0) return err;
  CPU_CLR(static_cast<std::size_t>(cpu), &set);
  if (CPU_COUNT(&set) == 0) return EINVAL;
  return pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
}

int RtSyscalls::online_cpu_count() { return static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN)); }

std::optional<std::string> RtSyscalls::read_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string RtSyscalls::kernel_version() {
  utsname name{};
  if (uname(&name) != 0) return {};
  return name.version;
}

const char* to_string(RtPolicy policy) noexcept {
  return policy == RtPolicy::kEnforce ? "enforce" : "best_effort";
}

bool kernel_is_preempt_rt(RtSyscalls& syscalls) {
  if (auto flag = syscalls.read_file("/sys/kernel/realtime")) {
    if (!flag->empty() && (*flag)[0] == '1') return true;
  }
  return syscalls.kernel_version().find("PREEMPT_RT") != std::string::npos;
}

namespace {

// Touches every page of `bytes` of stack below the caller so later growth
// does not page-fault inside the loop (with mlockall the pages stay resident).
// noinline keeps the alloca frame out of the caller.
__attribute__((noinline)) void prefault_stack(std::size_t bytes) {
  auto* region = static_cast<volatile unsigned char*>(alloca(bytes));
  const auto page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
  for (std::size_t i = 0; i < bytes; i += page) region[i] = 0;
  region[bytes - 1] = 0;
}

std::string errno_text(int err) {
  return "errno " + std::to_string(err) + " (" + std::strerror(err) + ")";
}

// Applies the policy to one failed step.
void step_failed(const RtSetupOptions& options, RtSetupReport& report, const std::string& step,
                 const std::string& cause, const std::string& fix) {
  if (options.policy == RtPolicy::kEnforce) {
    throw RtSetupError("rt setup (policy enforce): " + step + " failed: " + cause + "; fix: " + fix +
                       ", or set rt.policy: best_effort");
  }
  report.warnings.push_back("rt setup (best_effort): " + step + " failed: " + cause + "; continuing without it");
}

}  // namespace

RtSetupReport apply_rt_setup(const RtSetupOptions& options, RtSyscalls& sys) {
  RtSetupReport report;
  report.kernel_version = sys.kernel_version();
  report.preempt_rt = kernel_is_preempt_rt(sys);

  if (options.lock_memory) {
    if (const int err = sys.lock_all_memory(); err == 0) {
      report.memory_locked = true;
    } else {
      step_failed(options, report, "mlockall(MCL_CURRENT|MCL_FUTURE)", errno_text(err),
                  "run as root, grant CAP_IPC_LOCK, or raise `ulimit -l` (memlock)");
    }
  }

  if (options.prefault_stack_bytes > 0) {
    std::size_t limit = 0;
    if (const int err = sys.stack_limit_bytes(limit); err != 0) {
      step_failed(options, report, "stack prefault (pthread_getattr_np)", errno_text(err),
                  "check the thread's stack attributes");
    } else if (options.prefault_stack_bytes + 64 * 1024 > limit) {
      // Leave 64 KiB headroom for the frames already on the stack.
      step_failed(options, report, "stack prefault of " + std::to_string(options.prefault_stack_bytes) + " bytes",
                  "only " + std::to_string(limit) + " bytes of stack are free",
                  "lower rt.prefault_stack_bytes, or raise `ulimit -s` (main thread) / the RT thread's stack size");
    } else {
      prefault_stack(options.prefault_stack_bytes);
      report.stack_prefaulted = true;
    }
  }

  if (options.priority > 0) {
    if (options.priority > 99) {
      step_failed(options, report, "SCHED_FIFO priority " + std::to_string(options.priority),
                  "priority out of range", "use rt.priority 1..99");
    } else if (const int err = sys.set_fifo_priority(options.priority); err == 0) {
      report.fifo_priority_set = true;
    } else {
      step_failed(options, report, "SCHED_FIFO priority " + std::to_string(options.priority), errno_text(err),
                  "run as root, grant CAP_SYS_NICE, or raise `ulimit -r` (rtprio)");
    }
  }

  if (options.cpu >= 0) {
    const int cpus = sys.online_cpu_count();
    if (options.cpu >= cpus) {
      step_failed(options, report, "CPU affinity to cpu " + std::to_string(options.cpu),
                  "only " + std::to_string(cpus) + " CPUs online (0.." + std::to_string(cpus - 1) + ")",
                  "choose rt.cpu in 0.." + std::to_string(cpus - 1) + " or -1");
    } else if (const int err = sys.set_cpu_affinity(options.cpu); err == 0) {
      report.cpu_pinned = true;
    } else {
      step_failed(options, report, "CPU affinity to cpu " + std::to_string(options.cpu), errno_text(err),
                  "check the cpuset of this process (taskset -p $$)");
    }
  }
  return report;
}

RtSetupReport apply_rt_setup(const RtSetupOptions& options) {
  RtSyscalls real;
  return apply_rt_setup(options, real);
}

std::string keep_off_cpu(int cpu, RtSyscalls& sys) {
  if (cpu < 0) return {};
  if (const int err = sys.exclude_cpu_from_affinity(cpu); err != 0) {
    return "non-RT threads share cpu " + std::to_string(cpu) + " with the RT thread (" +
           (err == EINVAL ? std::string("no other CPU is allowed") : errno_text(err)) + ")";
  }
  return {};
}

std::string keep_off_cpu(int cpu) {
  RtSyscalls sys;
  return keep_off_cpu(cpu, sys);
}

}  // namespace stiffrt::firmware_rt
