#pragma once
// The one way every tool writes a file it was asked for (--svg,
// --summary-json, --trajectory-csv, replay --out): every byte checked, and a
// failure an OutputError naming the path, which the tools turn into exit 3.
//
// A file is never left looking complete when it is not:
//  - a regular file (or a new name) is written to a temporary beside it
//    (`.NAME.tmp.PID.N`, same directory, so same file system), synced and
//    renamed over the name only when every byte is in; a failure removes the
//    temporary and leaves the name as it was;
//  - when the directory does not let us create the temporary but the file
//    itself is writable, the file is truncated, written, and on a failure
//    truncated to 0 bytes again, and the error says so;
//  - anything else (a FIFO, /dev/full, /dev/stdout, a terminal) is written in
//    place; a failure there cannot be undone and the error says the reader
//    may have seen part of it.
// A FIFO is opened without blocking: with no reader the open fails at once
// with that reason (start-up, not after the run), and a reader that takes
// nothing for kOutputStallLimitMs is given up on.
#include <string>
#include <string_view>

#include "stiffrt/error.hpp"

namespace stiffrt::common {

// Exit code of every tool when output it was asked for was lost (a write
// error, a closed pipe, a full disk, a stalled reader).
inline constexpr int kExitOutputLost = 3;

// A reader of a FIFO or a pipe that takes nothing for this long is gone.
inline constexpr int kOutputStallLimitMs = 5000;

class OutputError : public Error {
 public:
  explicit OutputError(const std::string& message, const std::string& path)
      : Error(ErrorKind::kIo, message, ErrorContext{path, {}, {}}) {}
};

// An output opened before the work that fills it (so that an unwritable path
// or a FIFO without a reader fails first) and committed after it.
class OutputFile {
 public:
  // what names the output in messages ("--svg"). Throws OutputError.
  OutputFile(std::string path, std::string what);
  ~OutputFile();  // not committed: the temporary is removed, the name untouched
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  // Writes text after what earlier appends wrote, without making it the
  // file's content yet (a long run streams its rows instead of holding them;
  // a temporary is still renamed only by commit, and a file written over
  // itself, which a kill would leave shorter but whole-looking, holds them
  // until the commit). A failure throws as commit does, and the output is
  // then done: the name is left as it was (or, written in place, partly
  // read).
  void append(std::string_view text);
  // Writes all of text after the appended bytes and makes them the file's
  // content (rename, or in place). Call once. Throws OutputError naming the
  // path and what became of it.
  void commit(std::string_view text);
  const std::string& path() const noexcept { return path_; }

 private:
  enum class Mode { kTemporary, kTruncate, kInPlace };
  [[noreturn]] void fail(const std::string& doing, int error, const std::string& consequence);
  void open_temporary(const std::string& target);
  // Writes text at the end of what is written; on a failure gives the output
  // up (as described for append) and throws.
  void write_or_give_up(std::string_view text);

  std::string path_, what_;
  std::string target_;     // the name renamed over (a symlink's target)
  std::string temporary_;  // kTemporary only
  Mode mode_ = Mode::kTemporary;
  int fd_ = -1;
  bool done_ = false;
  std::string held_;                // kTruncate: the appends, written by commit
  unsigned long long written_ = 0;  // bytes written so far (for messages)
};

// OutputFile(path, what).commit(text).
void write_output_file(const std::string& path, std::string_view text, const std::string& what);

}  // namespace stiffrt::common
