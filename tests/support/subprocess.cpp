#include "subprocess.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cerrno>
#include <fstream>
#include <string>
#include <sstream>

namespace stiffrt::test {

Child spawn(const std::vector<std::string>& argv, const std::string& tag, const SpawnOptions& options) {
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
  int out = -1;
  if (options.stdout_pipe) {
    int p[2];
    if (pipe2(p, O_CLOEXEC) != 0) return c;
    c.out_read_fd = p[0];
    out = p[1];
    c.out_path.clear();
  } else if (options.stdout_fd >= 0) {
    out = fcntl(options.stdout_fd, F_DUPFD_CLOEXEC, 3);
    c.out_path.clear();
  } else {
    out = open(c.out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  }
  const int err = open(c.err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  c.pid = fork();
  if (c.pid == 0) {
    // The child starts as from a shell: default dispositions and nothing
    // blocked, whatever the test process set (a test may ignore SIGPIPE).
    for (int sig = 1; sig < NSIG; ++sig) {
      if (sig != SIGKILL && sig != SIGSTOP) signal(sig, SIG_DFL);
    }
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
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

bool read_lines_until(int fd, std::string& transcript, const std::function<bool(const std::string&)>& until) {
  std::string pending;
  char buf[4096];
  for (ssize_t n; (n = read(fd, buf, sizeof buf)) != 0;) {
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    pending.append(buf, static_cast<std::size_t>(n));
    transcript.append(buf, static_cast<std::size_t>(n));
    for (std::size_t nl; (nl = pending.find('\n')) != std::string::npos; pending.erase(0, nl + 1)) {
      if (until(pending.substr(0, nl))) return true;
    }
  }
  return false;
}

void drain_and_close(int fd, std::string& transcript) {
  char buf[4096];
  for (ssize_t n; (n = read(fd, buf, sizeof buf)) != 0;) {
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) break;
    transcript.append(buf, static_cast<std::size_t>(n));
  }
  close(fd);
}

Finished run(const std::vector<std::string>& argv, const std::string& tag) {
  const Child c = spawn(argv, tag);
  Finished f;
  f.exit_code = wait_exit(c);
  if (!c.out_path.empty()) f.out = read_file(c.out_path);
  f.err = read_file(c.err_path);
  return f;
}

}  // namespace stiffrt::test
