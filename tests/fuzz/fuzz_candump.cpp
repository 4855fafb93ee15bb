// candump reader: never crashes on any line; a line it accepts is written
// back by the writer and read again to the same frame.
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

#include "stiffrt/drivers/logs/candump_log.hpp"

using namespace stiffrt::drivers;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const ParsedLine p = parse_candump_line(text);
  if (p.kind == LineKind::kFrame) {
    char buf[kMaxCandumpLine];
    const std::size_t n = format_candump_line(p.frame, p.interface, p.direction, buf);
    bool printable_name = true;
    for (char c : p.interface) printable_name = printable_name && c != '\n' && c != '\r' && c != '\0';
    if (n == 0 && printable_name) std::abort();  // accepted but not writable
    if (n > 0) {
      const ParsedLine q = parse_candump_line(std::string_view(buf, n));
      if (q.kind != LineKind::kFrame || !same_on_wire(q.frame, p.frame) || q.frame.timestamp_ns != p.frame.timestamp_ns ||
          q.interface != p.interface || q.direction != p.direction) {
        std::abort();
      }
    }
  } else if (p.kind == LineKind::kError && p.error.empty()) {
    std::abort();  // every rejection has a reason
  }
  // The whole input as a file: either records or a clean exception.
  std::istringstream in{std::string(text)};
  try {
    read_candump(in, "fuzz.log");
  } catch (const std::runtime_error&) {
  }
  return 0;
}
