#pragma once
#include "stiffrt/error.hpp"
// The one way stiffrt reads a file at start-up (configs, joint maps, models,
// URDFs, candump logs). A hostile or careless path must fail fast with the
// real problem named: anything that is not a regular file (a directory, a
// FIFO, a character device such as /dev/zero, also behind a symlink) is
// refused before a byte is read, and the size is capped so that a huge file
// cannot take minutes and gigabytes before its error.
//
// The file is opened O_NONBLOCK (a FIFO with no writer would otherwise block
// open() for ever) and checked with fstat on the opened descriptor, so a
// symlink swapped between a stat and the open cannot slip a device through.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace stiffrt::common {

// Caps, in bytes. A config or joint map is a few kB, the largest shipped
// URDF about 20 kB, a 600 s two-bus candump log at 1 kHz about 100 MB.
inline constexpr std::size_t kMaxConfigBytes = 4u << 20;   // 4 MiB
inline constexpr std::size_t kMaxModelBytes = 16u << 20;   // 16 MiB
inline constexpr std::size_t kMaxLogBytes = 512u << 20;    // 512 MiB

// A start-up error like any other (stiffrt::Error), so every CLI reports it as
// one line and exits 2.
class FileReadError : public Error {
 public:
  explicit FileReadError(const std::string& message) : Error(ErrorKind::kConfig, message) {}
};

// The whole content of the regular file at `path`, at most max_bytes.
// `what` names the file's role in messages ("config file", "model file").
// FileReadError otherwise: "<path>: cannot open <what>: file not found" (or
// permission denied), "<path>: <what>: is a directory" (a FIFO, a character
// device ...), "<path>: <what>: N bytes is larger than the 4 MiB cap".
std::string read_bounded_file(const std::string& path, std::size_t max_bytes, std::string_view what);

// "" when `path` names a readable regular file, else the problem in the same
// words read_bounded_file uses ("file not found", "is a directory", ...), for
// checks at config time.
std::string regular_file_problem(const std::string& path);

}  // namespace stiffrt::common
