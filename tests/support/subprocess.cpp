#include "subprocess.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cerrno>
#include <fstream>
#include <string>
#include <sstream>

namespace stiffrt::test {

Child spawn(const std::vector<std::string>& argv, const std::string& tag) {
  Child c;
  // The test's pid in the name: two suites run at once (two build trees, or
  // ctest -j with a tag shared by two binaries) must not share these files.
  const std::string base = ::testing::TempDir() + tag + "." + std::to_string(::getpid());
  c.out_path = base + ".out";
  c.err_path = base + ".err";
  // Build argv before fork: the child may only call async-signal-safe functions.
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const int out = open(c.out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const int err = open(c.err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  c.pid = fork();
  if (c.pid == 0) {
    dup2(out, 1);
    dup2(err, 2);
    const int devnull = open("/dev/null", O_RDONLY);
    dup2(devnull, 0);
    if (argv[0].find('/') == std::string::npos) {
      execvp(args[0], args.data());
    } else {
      execv(args[0], args.data());
    }
    _exit(127);
  }
  close(out);
  close(err);
  return c;
}

int wait_exit(const Child& child) {
  int status = 0;
  while (waitpid(child.pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Finished run(const std::vector<std::string>& argv, const std::string& tag) {
  const Child c = spawn(argv, tag);
  Finished f;
  f.exit_code = wait_exit(c);
  f.out = read_file(c.out_path);
  f.err = read_file(c.err_path);
  return f;
}

}  // namespace stiffrt::test
