#pragma once
// Runs the stiffrt executable (STIFFRT_TOOL) with arguments through the
// shell, stdout and stderr together, for the replay CLI tests.
#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace stiffrt::test {

struct ToolRun {
  int exit_code = -1;
  std::string out;
};

inline ToolRun run_tool(const std::string& args) {
  ToolRun c;
  FILE* p = ::popen((std::string(STIFFRT_TOOL) + " " + args + " 2>&1").c_str(), "r");
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) c.out.append(buf, n);
  const int status = ::pclose(p);
  c.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return c;
}

}  // namespace stiffrt::test
