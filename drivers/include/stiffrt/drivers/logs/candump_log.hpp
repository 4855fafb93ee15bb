#pragma once
// The `candump -l` log format, read by canplayer, log2asc and log2long:
//   (1436509053.850870) can0 123#DEADBEEF
//   (1436509053.850870) can0 12345678#R          extended id, RTR
//   (1436509053.850870) can0 123##5112233        CAN FD, flags nibble 5 = FDF (4) | BRS (1)
//   (1436509053.850870) can0 123##1112233        the same frame from a tool that leaves FDF out
//   (1436509053.850870) can0 20000080#0000000000000000   error frame
//   (1436509053.850870) can0 123#DEADBEEF T      direction (candump -x): T sent, R received
// The grammar is can-utils' (lib.c parse_canframe / snprintf_canframe). The
// flags nibble of a CAN FD frame carries BRS 1, ESI 2 and FDF 4 (CANFD_FDF,
// which kernels since 6.0 set on every FD frame and candump prints, so Debian
// 12 writes "##5" for BRS); the reader accepts it with or without FDF, the
// writer always sets it, as current candump does. CAN XL lines are refused.
// Lines not starting with '(' are comments. The reader rejects a malformed
// frame line with file:line and the reason.
#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "stiffrt/drivers/buses/can_frame.hpp"

namespace stiffrt::drivers {

enum class Direction : std::uint8_t { kUnknown, kTx, kRx };

struct LogRecord {
  CanFrame frame;            // timestamp_ns from the log (microsecond resolution)
  std::string interface;     // e.g. "can0"
  Direction direction = Direction::kUnknown;
  std::size_t line = 0;      // 1-based line in the log it was read from (0: not from a file)
};

enum class LineKind : std::uint8_t { kFrame, kComment, kError };

struct ParsedLine {
  LineKind kind = LineKind::kError;
  CanFrame frame;
  std::string_view interface;  // points into the parsed line
  Direction direction = Direction::kUnknown;
  std::string_view error;      // reason when kind == kError (static text)
};

inline constexpr std::size_t kMaxInterfaceName = 15;  // IFNAMSIZ - 1
inline constexpr std::size_t kMaxCandumpLine = 256;

// Parse one line (without its newline). Never throws, never allocates.
ParsedLine parse_candump_line(std::string_view line) noexcept;

// Format one line (no newline) into out; returns its length, or 0 when the
// frame is not valid or the interface name is empty/too long/has spaces.
// Never allocates. out must hold kMaxCandumpLine characters.
std::size_t format_candump_line(const CanFrame& frame, std::string_view interface, Direction direction,
                                std::span<char> out) noexcept;
std::string format_candump_line(const CanFrame& frame, std::string_view interface,
                                Direction direction = Direction::kUnknown);

class CandumpWriter {
 public:
  explicit CandumpWriter(std::ostream& out) : out_(out) {}
  // Throws std::invalid_argument for a frame that cannot be written.
  void write(const CanFrame& frame, std::string_view interface, Direction direction = Direction::kUnknown);
  void write(const LogRecord& record) { write(record.frame, record.interface, record.direction); }

 private:
  std::ostream& out_;
};

// Reads every frame of a log; throws std::runtime_error("FILE:LINE: reason: 'text'")
// at the first malformed line.
std::vector<LogRecord> read_candump(std::istream& in, const std::string& source_name);
std::vector<LogRecord> read_candump_file(const std::string& path);
// The records as candump log text.
std::string format_candump(std::span<const LogRecord> records);
// format_candump written with common::write_output_file (temporary + rename);
// throws common::OutputError naming the path.
void write_candump_file(const std::string& path, std::span<const LogRecord> records);

}  // namespace stiffrt::drivers
