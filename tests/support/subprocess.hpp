#pragma once
// Runs another program from a test: fork + execv, stdout and stderr into
// files under the test's temp dir, exit code (128 + signal when killed).
// Waits are for the child's exit, never for a time.
#include <sys/types.h>

#include <functional>
#include <string>
#include <vector>

namespace stiffrt::test {

struct Child {
  pid_t pid = -1;
  std::string out_path;  // the child's stdout (empty when it went elsewhere)
  std::string err_path;  // the child's stderr
  int out_read_fd = -1;  // with SpawnOptions::stdout_pipe: the read end, the caller's to close
};

struct SpawnOptions {
  // The child's stdout: -1 a file (out_path); otherwise this descriptor (a
  // pipe's write end whose reader is gone, /dev/full...), left open here.
  int stdout_fd = -1;
  bool stdout_pipe = false;  // stdout into a new pipe; the read end is Child::out_read_fd
};

// Starts argv[0] (a path; no PATH search unless it has no '/') with argv.
// tag names the output files, so two children of one test need two tags.
Child spawn(const std::vector<std::string>& argv, const std::string& tag, const SpawnOptions& options = {});

// Reads the child's piped stdout line by line (blocking reads: the child's
// own progress, no clock) until `until(line)` is true (returns true) or the
// pipe ends (false). Every byte read is appended to transcript.
bool read_lines_until(int fd, std::string& transcript, const std::function<bool(const std::string&)>& until);
// Reads the pipe to its end and closes it.
void drain_and_close(int fd, std::string& transcript);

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
