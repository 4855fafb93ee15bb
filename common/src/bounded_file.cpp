#include "stiffrt/common/bounded_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace stiffrt::common {

namespace {

std::string kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

std::string mib(std::size_t bytes) {
  return bytes >= (1u << 20) ? std::to_string(bytes >> 20) + " MiB" : std::to_string(bytes) + " bytes";
}

// Closes the descriptor on every path out, exceptions included.
struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

[[noreturn]] void fail(const std::string& path, std::string_view what, const std::string& problem) {
  throw FileReadError(path + ": " + std::string(what) + ": " + problem + "; expected a readable regular file");
}

// Opens path for reading without blocking; fd < 0 and the problem otherwise.
// The problem words are shared by regular_file_problem and read_bounded_file.
struct Opened {
  int fd = -1;
  bool cannot_open = false;  // the open itself failed (else: opened, wrong kind)
  std::string problem;
  struct stat st {};
};

Opened open_regular(const std::string& path) {
  Opened o;
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) {
    const int e = errno;
    o.cannot_open = true;
    o.problem = e == ENOENT ? "file not found" : e == EACCES ? "permission denied" : std::strerror(e);
    return o;
  }
  if (::fstat(fd, &o.st) != 0) {
    o.problem = std::string("cannot stat: ") + std::strerror(errno);
    ::close(fd);
    return o;
  }
  if (!S_ISREG(o.st.st_mode)) {
    o.problem = "is " + kind_of(o.st.st_mode);
    ::close(fd);
    return o;
  }
  o.fd = fd;
  return o;
}

}  // namespace

std::string regular_file_problem(const std::string& path) {
  Opened o = open_regular(path);
  if (o.fd >= 0) ::close(o.fd);
  return o.problem;
}

std::string read_bounded_file(const std::string& path, std::size_t max_bytes, std::string_view what) {
  Opened o = open_regular(path);
  if (o.fd < 0) {
    if (o.cannot_open) {
      throw FileReadError(path + ": cannot open " + std::string(what) + ": " + o.problem +
                          "; expected a readable regular file");
    }
    fail(path, what, o.problem);
  }
  Fd f{o.fd};
  const struct stat& st = o.st;
  if (static_cast<unsigned long long>(st.st_size) > max_bytes) {
    throw FileReadError(path + ": " + std::string(what) + ": " + std::to_string(st.st_size) +
                        " bytes is larger than the " + mib(max_bytes) + " cap for a " + std::string(what) +
                        "; expected a smaller file");
  }
  // A regular file: reads do not block. Back to blocking mode all the same.
  ::fcntl(f.fd, F_SETFL, ::fcntl(f.fd, F_GETFL) & ~O_NONBLOCK);
  std::string text;
  text.resize(static_cast<std::size_t>(st.st_size));
  std::size_t got = 0;
  // The file may grow while it is read (a log still being written): read to
  // EOF but never past the cap.
  while (true) {
    if (got == text.size()) {
      if (text.size() >= max_bytes) {
        char probe = 0;
        const ssize_t more = ::read(f.fd, &probe, 1);
        if (more > 0) {
          throw FileReadError(path + ": " + std::string(what) + ": grew past the " + mib(max_bytes) +
                              " cap for a " + std::string(what) + " while being read; expected a smaller file");
        }
        break;
      }
      text.resize(std::min(max_bytes, std::max<std::size_t>(text.size() * 2, 4096)));
    }
    const ssize_t n = ::read(f.fd, text.data() + got, text.size() - got);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(path, what, std::string("read error: ") + std::strerror(errno));
    }
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  text.resize(got);
  return text;
}

}  // namespace stiffrt::common
