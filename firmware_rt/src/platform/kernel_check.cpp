#include "stiffrt/firmware_rt/platform/kernel_check.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace stiffrt::firmware_rt {

namespace {

std::string trim(std::string s) {
  const auto not_space = [](unsigned char c) { return c != ' ' && c != '\n' && c != '\t' && c != '\r'; };
  s.erase(s.begin(), std::find_if(s.begin(), s.end(), not_space));
  s.erase(std::find_if(s.rbegin(), s.rend(), not_space).base(), s.end());
  return s;
}

bool parse_int(std::string_view text, long& out) {
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, out);
  return ec == std::errc() && ptr == end;
}

bool contains(const std::vector<int>& cpus, int cpu) {
  return std::find(cpus.begin(), cpus.end(), cpu) != cpus.end();
}

std::string list_text(const std::optional<std::vector<int>>& cpus) {
  if (!cpus) return "unknown";
  if (cpus->empty()) return "none";
  std::string s;
  for (int c : *cpus) {
    if (!s.empty()) s += ',';
    s += std::to_string(c);
  }
  return s;
}

}  // namespace

std::optional<std::string> RootedRtSyscalls::read_file(const std::string& path) {
  // path is absolute ("/sys/..."); strip the leading '/' so it joins under root_.
  const std::string relative = !path.empty() && path[0] == '/' ? path.substr(1) : path;
  std::ifstream in(root_ / relative);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string RootedRtSyscalls::kernel_version() {
  // /proc/sys/kernel/version holds exactly what uname(2) reports as version.
  return trim(read_file("/proc/sys/kernel/version").value_or(""));
}

std::optional<std::vector<int>> parse_cpu_list(std::string_view text) {
  std::string s = trim(std::string(text));
  std::vector<int> cpus;
  if (s.empty() || s == "(null)") return cpus;
  std::size_t pos = 0;
  while (pos <= s.size()) {
    const std::size_t comma = std::min(s.find(',', pos), s.size());
    const std::string_view item(s.data() + pos, comma - pos);
    const std::size_t dash = item.find('-');
    long first = 0, last = 0;
    if (dash == std::string_view::npos) {
      if (!parse_int(item, first)) return std::nullopt;
      last = first;
    } else if (!parse_int(item.substr(0, dash), first) || !parse_int(item.substr(dash + 1), last)) {
      return std::nullopt;
    }
    if (first < 0 || last < first || last > 4095) return std::nullopt;
    for (long c = first; c <= last; ++c) cpus.push_back(static_cast<int>(c));
    pos = comma + 1;
  }
  std::sort(cpus.begin(), cpus.end());
  cpus.erase(std::unique(cpus.begin(), cpus.end()), cpus.end());
  return cpus;
}

KernelReport inspect_kernel(const std::filesystem::path& root, int rt_cpu) {
  RootedRtSyscalls sys(root);
  KernelReport r;
  r.rt_cpu = rt_cpu;
  r.preempt_rt = kernel_is_preempt_rt(sys);
  r.kernel_version = sys.kernel_version();
  if (auto t = sys.read_file("/sys/devices/system/cpu/isolated")) r.isolated_cpus = parse_cpu_list(*t);
  if (auto t = sys.read_file("/sys/devices/system/cpu/nohz_full")) r.nohz_full_cpus = parse_cpu_list(*t);
  if (auto t = sys.read_file("/proc/sys/kernel/sched_rt_runtime_us")) {
    long v = 0;
    if (parse_int(trim(*t), v)) r.rt_runtime_us = v;
  }
  if (auto t = sys.read_file("/proc/irq/default_smp_affinity")) {
    std::string hex = trim(*t);
    hex.erase(std::remove(hex.begin(), hex.end(), ','), hex.end());  // large masks are comma-grouped
    unsigned long long mask = 0;
    const auto [ptr, ec] = std::from_chars(hex.data(), hex.data() + hex.size(), mask, 16);
    if (ec == std::errc() && ptr == hex.data() + hex.size() && !hex.empty()) r.default_irq_affinity_mask = mask;
  }

  if (!r.preempt_rt) {
    r.advice.push_back("kernel is not PREEMPT_RT: install one (Debian: apt install linux-image-rt-amd64) "
                       "for bounded wake-up latency");
  }
  if (rt_cpu >= 0) {
    const std::string cpu = std::to_string(rt_cpu);
    if (r.isolated_cpus && !contains(*r.isolated_cpus, rt_cpu)) {
      r.advice.push_back("rt.cpu " + cpu + " is not isolated: add isolcpus=" + cpu + " to the kernel command line");
    }
    if (r.nohz_full_cpus && !contains(*r.nohz_full_cpus, rt_cpu)) {
      r.advice.push_back("rt.cpu " + cpu + " still takes timer ticks: add nohz_full=" + cpu);
    }
    if (r.default_irq_affinity_mask && rt_cpu < 64 && ((*r.default_irq_affinity_mask >> rt_cpu) & 1ULL)) {
      r.advice.push_back("new interrupts may land on rt.cpu " + cpu +
                         ": add irqaffinity= with the other CPUs (e.g. irqaffinity=0)");
    }
  }
  if (r.rt_runtime_us && *r.rt_runtime_us >= 0) {
    r.advice.push_back("RT throttling is on (sched_rt_runtime_us = " + std::to_string(*r.rt_runtime_us) +
                       "): a busy RT thread is paused every second; write -1 to /proc/sys/kernel/sched_rt_runtime_us "
                       "only when a watchdog protects the machine");
  }
  return r;
}

std::string format_kernel_report(const KernelReport& r) {
  std::string s = std::string("kernel: ") + (r.preempt_rt ? "PREEMPT_RT" : "not PREEMPT_RT") + " (" +
                  (r.kernel_version.empty() ? "version unknown" : r.kernel_version) + ")\n";
  s += "isolated cpus: " + list_text(r.isolated_cpus) + "; nohz_full: " + list_text(r.nohz_full_cpus) +
       "; rt thread cpu: " + (r.rt_cpu >= 0 ? std::to_string(r.rt_cpu) : std::string("not pinned")) + "\n";
  for (const auto& a : r.advice) s += "advice: " + a + "\n";
  return s;
}

}  // namespace stiffrt::firmware_rt
