#pragma once
// Writing bytes to a descriptor whose reader may be slow, stalled or gone
// (a pipe, a FIFO, a terminal, a full disk), without ever blocking for
// longer than the caller allows. Used by every output of every tool
// (checked_stdout.hpp, output_file.hpp) and by the CAN recorder's writer.
//
// Bytes go out in pieces of at most PIPE_BUF (4096) bytes, each after
// poll() said the descriptor can take more: a pipe with room takes a piece
// of that size whole (POSIX: atomic, never split), so a piece cut at a line
// end never leaves half a line in a pipe whoever reads it. A descriptor in
// blocking mode is waited on with poll() as well, so the limit holds for it
// too (for a pipe or a socket; a terminal stopped with Ctrl-S may still take
// a piece and then hold the write).
#include <cstddef>
#include <span>

namespace stiffrt::common {

inline constexpr std::size_t kAtomicPipeWriteBytes = 4096;  // PIPE_BUF on Linux

struct FdWriteResult {
  std::size_t written = 0;  // bytes the descriptor took, from the start of the data
  int error = 0;            // errno of the failure (EPIPE, ENOSPC, EFBIG, EIO...); 0: none
  bool stalled = false;     // the descriptor took nothing for stall_limit_ms
  bool complete() const noexcept { return error == 0 && !stalled; }
};

// Writes data to fd: retries EINTR and short writes, waits for room with
// poll(). stall_limit_ms bounds each wait for room: < 0 waits for ever
// (an offline tool writing to `less`), 0 never waits (the runtime's status
// lines: a line the reader has no room for is dropped). Never throws.
FdWriteResult write_fd(int fd, std::span<const char> data, int stall_limit_ms) noexcept;

// The largest prefix of text that ends with '\n' and is at most max_bytes
// long; if no line end is that close, max_bytes (a line longer than a pipe
// piece is written in pieces, not refused).
std::size_t whole_lines_prefix(std::span<const char> text, std::size_t max_bytes) noexcept;

}  // namespace stiffrt::common
