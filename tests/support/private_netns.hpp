#pragma once
// For tests that need LCM over real UDP multicast: the test body must run in
// a private network namespace (scripts/netns-run), never on the host's
// network. A test starts with
//
//   const auto netns = stiffrt::test::run_current_test_in_private_netns(NETNS_RUN_SCRIPT);
//   if (netns.where == stiffrt::test::NetnsOutcome::kSkipped) GTEST_SKIP() << netns.reason;
//   if (netns.where == stiffrt::test::NetnsOutcome::kOutside) { ASSERT_EQ(netns.exit_code, 0) << netns.output; return; }
//   ... body: runs inside the namespace ...
//
// Outside a namespace the call re-executes this test binary, filtered to the
// current test, under netns-run, and reports how that run ended; inside (the
// re-executed run, which netns-run marks with STIFFRT_PRIVATE_NETNS=1) it
// returns kInside at once.
#include <string>

namespace stiffrt::test {

struct NetnsOutcome {
  enum Where { kInside, kOutside, kSkipped };
  Where where = kInside;
  int exit_code = 0;    // kOutside: the inner run's exit code
  std::string output;   // kOutside: the inner run's stdout + stderr
  std::string reason;   // kSkipped: why (netns-run's or the inner test's skip line)
};

NetnsOutcome run_current_test_in_private_netns(const std::string& netns_run_script);

}  // namespace stiffrt::test
