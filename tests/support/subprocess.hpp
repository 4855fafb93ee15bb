#pragma once
// Runs another program from a test: fork + execv, stdout and stderr into
// files under the test's temp dir, exit code (128 + signal when killed).
// Waits are for the child's exit, never for a time.
#include <sys/types.h>

#include <string>
#include <vector>

namespace stiffrt::test {

struct Child {
  pid_t pid = -1;
  std::string out_path;  // the child's stdout
  std::string err_path;  // the child's stderr
};

// Starts argv[0] (a path; no PATH search unless it has no '/') with argv.
// tag names the output files, so two children of one test need two tags.
Child spawn(const std::vector<std::string>& argv, const std::string& tag);

// Waits for the child; its exit code, or 128 + signal number.
int wait_exit(const Child& child);

struct Finished {
  int exit_code = -1;
  std::string out;
  std::string err;
};

// spawn + wait_exit + read both outputs.
Finished run(const std::vector<std::string>& argv, const std::string& tag);

std::string read_file(const std::string& path);

}  // namespace stiffrt::test
