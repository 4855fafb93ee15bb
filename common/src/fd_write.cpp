#include "stiffrt/common/fd_write.hpp"

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>

namespace stiffrt::common {

std::size_t whole_lines_prefix(std::span<const char> text, std::size_t max_bytes) noexcept {
  const std::size_t limit = std::min(text.size(), max_bytes);
  if (limit == text.size()) return limit;
  for (std::size_t k = limit; k > 0; --k) {
    if (text[k - 1] == '\n') return k;
  }
  return limit;
}

FdWriteResult write_fd(int fd, std::span<const char> data, int stall_limit_ms) noexcept {
  FdWriteResult r;
  while (r.written < data.size()) {
    pollfd p{fd, POLLOUT, 0};
    const int ready = ::poll(&p, 1, stall_limit_ms);
    if (ready < 0) {
      if (errno == EINTR) continue;
      r.error = errno;
      return r;
    }
    if (ready == 0) {
      r.stalled = true;
      return r;
    }
    // POLLERR on a pipe: the reader is gone. write() below then says EPIPE,
    // the error people know, so it is not reported from here.
    const std::span<const char> rest = data.subspan(r.written);
    const std::size_t piece = whole_lines_prefix(rest, kAtomicPipeWriteBytes);
    const ssize_t w = ::write(fd, rest.data(), piece);
    if (w < 0) {
      if (errno == EINTR || errno == EAGAIN || errno == EWOULDBLOCK) continue;  // poll again
      r.error = errno;
      return r;
    }
    if (w == 0) {  // a device that takes nothing and says nothing: not progress
      r.error = EIO;
      return r;
    }
    r.written += static_cast<std::size_t>(w);
  }
  return r;
}

}  // namespace stiffrt::common
