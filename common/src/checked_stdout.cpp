#include "stiffrt/common/checked_stdout.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <span>
#include <streambuf>
#include <vector>

#include "stiffrt/common/fd_write.hpp"
#include "stiffrt/common/output_file.hpp"

namespace stiffrt::common {
namespace {

// std::cout's buffer: descriptor 1 through write_fd, the first error kept.
class CheckedStdoutBuf final : public std::streambuf {
 public:
  CheckedStdoutBuf() : line_buffered_(::isatty(1) == 1) { setp(buffer_, buffer_ + sizeof buffer_); }

  StdoutState state;
  int limit_ms = -1;

  void flush_buffer() noexcept {
    const auto n = static_cast<std::size_t>(pptr() - pbase());
    setp(buffer_, buffer_ + sizeof buffer_);
    if (n == 0) return;
    if (state.error != 0) {  // nothing after a failure: no hole in the middle
      state.bytes_lost += n;
      return;
    }
    const FdWriteResult w = write_fd(1, std::span<const char>(buffer_, n), limit_ms);
    if (w.complete()) return;
    state.bytes_lost += n - w.written;
    if (w.stalled) {
      ++state.stalled;
    } else {
      state.error = w.error;
    }
  }

 protected:
  int_type overflow(int_type c) override {
    flush_buffer();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
      if (line_buffered_ && c == '\n') flush_buffer();
    }
    return traits_type::not_eof(c);
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    const std::streamsize put = std::streambuf::xsputn(s, n);
    if (line_buffered_ && std::memchr(s, '\n', static_cast<std::size_t>(n)) != nullptr) flush_buffer();
    return put;
  }
  int sync() override {
    flush_buffer();
    return 0;  // failures are kept in state, not in the stream's flags
  }

 private:
  char buffer_[8192];
  bool line_buffered_;
};

CheckedStdoutBuf* g_buf = nullptr;

void flush_at_exit() {
  if (g_buf != nullptr) g_buf->flush_buffer();
}

}  // namespace

void install_checked_stdout() {
  if (g_buf != nullptr) return;
  ::signal(SIGPIPE, SIG_IGN);
  ::signal(SIGXFSZ, SIG_IGN);
  std::fflush(stdout);
  // Never deleted: std::cout may still be flushed by the library after main.
  g_buf = new CheckedStdoutBuf;
  std::cout.rdbuf(g_buf);
  std::atexit(flush_at_exit);
}

void set_stdout_stall_limit_ms(int limit_ms) {
  if (g_buf != nullptr) g_buf->limit_ms = limit_ms;
}

StdoutState flush_stdout() {
  std::cout.flush();
  StdoutState s = g_buf != nullptr ? g_buf->state : StdoutState{};
  // Anything written with C stdio (a library) is checked as well.
  errno = 0;
  if ((std::fflush(stdout) != 0 || std::ferror(stdout) != 0) && s.error == 0) s.error = errno != 0 ? errno : EIO;
  return s;
}

std::string describe(const StdoutState& s) {
  if (s.ok()) return {};
  std::string text = "stdout: ";
  if (s.error != 0) {
    text += std::string("write failed: ") + std::strerror(s.error);
    if (s.error == EPIPE) text += " (the reader is gone)";
  } else {
    text += "the reader took nothing in time, " + std::to_string(s.stalled) + " write(s) dropped";
  }
  if (s.bytes_lost > 0) text += "; " + std::to_string(s.bytes_lost) + " bytes of output lost";
  return text;
}

void print(const char* format, ...) {
  char small[512];
  va_list args;
  va_start(args, format);
  va_list again;
  va_copy(again, args);
  const int n = std::vsnprintf(small, sizeof small, format, args);
  va_end(args);
  if (n < 0) {
    va_end(again);
    return;
  }
  if (static_cast<std::size_t>(n) < sizeof small) {
    std::cout.write(small, n);
  } else {
    std::vector<char> big(static_cast<std::size_t>(n) + 1);
    std::vsnprintf(big.data(), big.size(), format, again);
    std::cout.write(big.data(), n);
  }
  va_end(again);
}

int finish_stdout(std::string_view tool, int exit_code) {
  const StdoutState s = flush_stdout();
  if (s.ok()) return exit_code;
  std::cerr << tool << ": error: " << describe(s) << "\n";
  return exit_code == 0 ? kExitOutputLost : exit_code;
}

}  // namespace stiffrt::common
