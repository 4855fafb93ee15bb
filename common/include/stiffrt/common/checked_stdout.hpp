#pragma once
// Standard output, checked: every executable calls install_checked_stdout()
// first thing in main() and returns finish_stdout(tool, code). A closed pipe
// (`stiffrt-can decode LOG | head`), /dev/full, a full disk or a stalled
// reader then ends in a one-line error naming "stdout" and exit 3, never in
// exit 0 with lost lines, and never in death by SIGPIPE.
//
// std::cout writes through a buffer on descriptor 1 that remembers the first
// failure (errno); print() is printf into the same stream, so printf-style
// and << output keep their order. After the first failure nothing more is
// written (a log with a hole in the middle would look complete).
#include <cstdint>
#include <string>
#include <string_view>

namespace stiffrt::common {

// SIGPIPE and SIGXFSZ ignored (a write to a pipe without reader fails with
// EPIPE, one beyond the file-size limit with EFBIG: errors we report, not
// deaths), then std::cout routed through the checked buffer. Idempotent.
void install_checked_stdout();

// How long a write to stdout may wait for the reader to take bytes (ms):
// < 0 for ever (the default: an offline tool into `less`), 0 never (the
// runtime's status lines, which must never hold up the thread that takes
// the stop signals). Lines that could not wait are dropped and counted.
void set_stdout_stall_limit_ms(int limit_ms);

struct StdoutState {
  int error = 0;                  // errno of the first failed write (EPIPE: the reader is gone)
  std::uint64_t stalled = 0;      // writes dropped because the reader took nothing in time
  std::uint64_t bytes_lost = 0;   // bytes that never reached descriptor 1
  bool ok() const noexcept { return error == 0 && bytes_lost == 0; }
};
// Flushes std::cout and C's stdout, then reports. Main thread only.
StdoutState flush_stdout();

// One line for stderr, e.g. "stdout: write failed: Broken pipe (the reader
// is gone); 1234 bytes of output lost"; empty when nothing was lost.
std::string describe(const StdoutState& s);

// printf into std::cout.
[[gnu::format(printf, 1, 2)]] void print(const char* format, ...);

// End of main: flushes stdout; when output was lost, prints
// "TOOL: error: <describe>" on stderr and returns kExitOutputLost (3) in
// place of a 0 (a verdict already in the code, 1 or 2, is kept).
int finish_stdout(std::string_view tool, int exit_code);

}  // namespace stiffrt::common
