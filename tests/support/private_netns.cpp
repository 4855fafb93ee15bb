#include "private_netns.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <string_view>
#include <vector>

#include "subprocess.hpp"

namespace stiffrt::test {

namespace {

constexpr int kSkipExitCode = 77;  // netns-run: the namespace cannot be made here

std::string self_executable() {
  std::vector<char> buf(4096);
  const ssize_t n = readlink("/proc/self/exe", buf.data(), buf.size() - 1);
  return n > 0 ? std::string(buf.data(), static_cast<std::size_t>(n)) : std::string();
}

// The first line of text that contains needle, or "".
std::string line_with(const std::string& text, std::string_view needle) {
  const auto at = text.find(needle);
  if (at == std::string::npos) return {};
  const auto begin = text.rfind('\n', at);
  const auto end = text.find('\n', at);
  return text.substr(begin == std::string::npos ? 0 : begin + 1,
                     end == std::string::npos ? std::string::npos : end - (begin == std::string::npos ? 0 : begin + 1));
}

}  // namespace

NetnsOutcome run_current_test_in_private_netns(const std::string& netns_run_script) {
  NetnsOutcome outcome;
  const char* inside = std::getenv("STIFFRT_PRIVATE_NETNS");
  if (inside != nullptr && std::string_view(inside) == "1") return outcome;

  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string filter = std::string("--gtest_filter=") + info->test_suite_name() + "." + info->name();
  const Finished inner = run({netns_run_script, "--", self_executable(), filter}, std::string("netns_") + info->name());
  outcome.exit_code = inner.exit_code;
  outcome.output = inner.out + inner.err;
  if (inner.exit_code == kSkipExitCode) {
    outcome.where = NetnsOutcome::kSkipped;
    outcome.reason = line_with(inner.err, "netns-run: skip:");
    if (outcome.reason.empty()) outcome.reason = "netns-run exited 77: " + inner.err;
    return outcome;
  }
  // The inner test may skip for its own reason (e.g. a tool is missing).
  if (inner.exit_code == 0 && inner.out.find("[  SKIPPED ]") != std::string::npos) {
    outcome.where = NetnsOutcome::kSkipped;
    outcome.reason = "inside the namespace: " + line_with(inner.out, "Skipped");
    return outcome;
  }
  outcome.where = NetnsOutcome::kOutside;
  return outcome;
}

}  // namespace stiffrt::test
