#include "stiffrt/error.hpp"
#include "stiffrt/drivers/logs/candump_log.hpp"

#include <fstream>
#include <istream>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "stiffrt/common/bounded_file.hpp"
#include "stiffrt/common/printable.hpp"
#include "stiffrt/common/output_file.hpp"

namespace stiffrt::drivers {
namespace {

constexpr std::uint32_t kErrFlag = 0x20000000u;

int hex_value(char c) noexcept {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

bool is_space(char c) noexcept { return c == ' ' || c == '\t'; }

ParsedLine error(std::string_view why) noexcept {
  ParsedLine p;
  p.kind = LineKind::kError;
  p.error = why;
  return p;
}

// Data bytes as hex pairs, optionally separated by '.' as can-utils allows.
std::string_view parse_data(std::string_view s, std::size_t max_len, CanFrame& f) noexcept {
  std::size_t n = 0;
  std::size_t i = 0;
  while (i < s.size()) {
    if (s[i] == '.') {
      ++i;
      continue;
    }
    if (i + 1 >= s.size()) return "odd number of hex digits in the data";
    const int hi = hex_value(s[i]);
    const int lo = hex_value(s[i + 1]);
    if (hi < 0 || lo < 0) return "data is not hex";
    if (n >= max_len) return max_len == kFdMaxLen ? "more than 64 data bytes" : "more than 8 data bytes in a classical frame";
    f.data[n++] = static_cast<std::uint8_t>(hi * 16 + lo);
    i += 2;
  }
  f.len = static_cast<std::uint8_t>(n);
  return {};
}

// Each step below reads one field of the line from position i on, moves i
// past it, and returns the reason the field is malformed (empty: it is fine).
// Static text only: the line parser never allocates.

// "(seconds.microseconds)": exactly 6 digits of microseconds, as candump -l writes.
std::string_view parse_timestamp(std::string_view line, std::size_t& i, CanFrame& f) noexcept {
  i = 1;
  std::uint64_t sec = 0;
  std::size_t digits = 0;
  while (i < line.size() && line[i] >= '0' && line[i] <= '9') {
    if (++digits > 10) return "timestamp seconds have more than 10 digits";
    sec = sec * 10 + static_cast<std::uint64_t>(line[i] - '0');
    ++i;
  }
  if (digits == 0) return "timestamp must start with the seconds, e.g. (1436509053.850870)";
  // Nanoseconds are kept in an int64: that reaches the year 2262.
  if (sec > 9'223'372'035ull) return "timestamp seconds beyond 9223372035 (year 2262)";
  if (i >= line.size() || line[i] != '.') return "timestamp needs '.' and 6 digits of microseconds";
  ++i;
  std::uint64_t usec = 0;
  digits = 0;
  while (i < line.size() && line[i] >= '0' && line[i] <= '9') {
    if (++digits > 6) return "timestamp has more than 6 digits of microseconds";
    usec = usec * 10 + static_cast<std::uint64_t>(line[i] - '0');
    ++i;
  }
  if (digits != 6) return "timestamp needs exactly 6 digits of microseconds";
  if (i >= line.size() || line[i] != ')') return "timestamp must end with ')'";
  ++i;
  f.timestamp_ns = static_cast<std::int64_t>(sec * 1'000'000'000ull + usec * 1000ull);
  return {};
}

// " IFACE FRAME [T|R]": the interface name, the frame text (parsed by the
// steps below) and the optional direction mark of candump -x.
std::string_view split_fields(std::string_view line, std::size_t& i, ParsedLine& p, std::string_view& frame) noexcept {
  if (i >= line.size() || !is_space(line[i])) return "expected a space after the timestamp";
  while (i < line.size() && is_space(line[i])) ++i;
  const std::size_t if_start = i;
  while (i < line.size() && !is_space(line[i])) ++i;
  if (i == if_start) return "missing interface name";
  if (i - if_start > kMaxInterfaceName) return "interface name longer than 15 characters";
  p.interface = line.substr(if_start, i - if_start);
  if (i >= line.size()) return "missing frame after the interface name";
  while (i < line.size() && is_space(line[i])) ++i;
  const std::size_t frame_start = i;
  while (i < line.size() && !is_space(line[i])) ++i;
  frame = line.substr(frame_start, i - frame_start);
  while (i < line.size() && is_space(line[i])) ++i;
  const std::string_view rest = line.substr(i);
  if (rest == "T") {
    p.direction = Direction::kTx;
  } else if (rest == "R") {
    p.direction = Direction::kRx;
  } else if (!rest.empty()) {
    return "unexpected text after the frame (only ' T' or ' R' may follow)";
  }
  return {};
}

// The id before '#': 3 hex digits standard, 8 extended (or an error frame's
// class bits with CAN_ERR_FLAG).
std::string_view parse_id(std::string_view frame, std::size_t hash, CanFrame& f) noexcept {
  if (hash != 3 && hash != 8) return "id must have 3 (standard) or 8 (extended) hex digits";
  std::uint32_t id = 0;
  for (std::size_t k = 0; k < hash; ++k) {
    const int v = hex_value(frame[k]);
    if (v < 0) return "id is not hex";
    id = id * 16 + static_cast<std::uint32_t>(v);
  }
  if (hash == 3) {
    if (id > kStandardIdMask) return "standard id above 0x7FF";
    f.id = id;
  } else if (id & kErrFlag) {
    if (id & 0xC0000000u) return "error frame id has EFF/RTR bits set";
    f.error = true;
    f.id = id & kExtendedIdMask;
  } else {
    if (id & 0xC0000000u) return "extended id above 0x1FFFFFFF";
    f.extended = true;
    f.id = id;
  }
  return {};
}

// After '#': "#F<data>" CAN FD with its flags nibble, "R[len]" a remote
// request, else classical data bytes.
std::string_view parse_payload(std::string_view data, CanFrame& f) noexcept {
  if (!data.empty() && data[0] == '#') {
    if (f.error) return "an error frame cannot be CAN FD";
    data.remove_prefix(1);
    if (data.empty()) return "CAN FD frame needs a flags nibble after '##'";
    const int flags = hex_value(data[0]);
    if (flags < 0) return "CAN FD flags nibble is not hex";
    // Bit 4 is CANFD_FDF, which kernels since 6.0 set and candump prints
    // (Debian 12: "124##5112233" for FD with BRS); older logs leave it out.
    if (flags & 0x8) return "CAN FD flags nibble has bit 8 set: only BRS (1), ESI (2) and FDF (4) exist";
    f.fd = true;
    f.fd_flags = static_cast<std::uint8_t>(flags & (kFdFlagBrs | kFdFlagEsi));
    if (const auto why = parse_data(data.substr(1), kFdMaxLen, f); !why.empty()) return why;
    if (!is_valid_fd_length(f.len)) return "CAN FD length must be 0..8, 12, 16, 20, 24, 32, 48 or 64";
  } else if (!data.empty() && (data[0] == 'R' || data[0] == 'r')) {
    if (f.error) return "an error frame cannot be RTR";
    f.rtr = true;
    if (data.size() == 1) {
      f.len = 0;
    } else if (data.size() == 2 && data[1] >= '0' && data[1] <= '8') {
      f.len = static_cast<std::uint8_t>(data[1] - '0');
    } else {
      return "RTR must be 'R' or 'R' and one length digit 0..8";
    }
  } else {
    if (data.find('_') != std::string_view::npos) return "len8_dlc suffix '_' is not supported";
    if (const auto why = parse_data(data, kClassicalMaxLen, f); !why.empty()) return why;
  }
  return {};
}

}  // namespace

ParsedLine parse_candump_line(std::string_view line) noexcept {
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  if (line.empty() || line[0] != '(') {
    ParsedLine p;
    p.kind = LineKind::kComment;
    return p;
  }
  ParsedLine p;
  CanFrame& f = p.frame;
  std::size_t i = 0;
  if (const auto why = parse_timestamp(line, i, f); !why.empty()) return error(why);
  std::string_view frame;
  if (const auto why = split_fields(line, i, p, frame); !why.empty()) return error(why);
  const std::size_t hash = frame.find('#');
  if (hash == std::string_view::npos) return error("frame has no '#' between id and data");
  // CAN XL: can-utils writes "<5-digit VCID/prio>#<flags>:<SDT>:<AF>#<data>"
  // (lib.c since 2024); drafts and some tools used '###'. Both are refused by name.
  if (hash == 5 || frame.substr(hash).starts_with("###")) {
    return error("CAN XL frame: stiffrt reads CAN CC and CAN FD frames only");
  }
  if (const auto why = parse_id(frame, hash, f); !why.empty()) return error(why);
  if (const auto why = parse_payload(frame.substr(hash + 1), f); !why.empty()) return error(why);
  p.kind = LineKind::kFrame;
  return p;
}

std::size_t format_candump_line(const CanFrame& f, std::string_view interface, Direction direction,
                                std::span<char> out) noexcept {
  static constexpr char kHex[] = "0123456789ABCDEF";
  if (out.size() < kMaxCandumpLine || interface.empty() || interface.size() > kMaxInterfaceName) return 0;
  for (char c : interface) {
    if (is_space(c) || c == '\n' || c == '\r' || c == '\0') return 0;
  }
  if (f.error ? (f.fd || f.rtr || f.len > 8 || (f.id & ~kExtendedIdMask)) : !is_valid(f)) return 0;
  if (f.timestamp_ns < 0 || f.timestamp_ns / 1'000'000'000 >= 10'000'000'000) return 0;
  std::size_t n = 0;
  auto put = [&](char c) { out[n++] = c; };
  auto put_dec = [&](std::uint64_t v, int width) {
    char tmp[24];
    int k = 0;
    do {
      tmp[k++] = static_cast<char>('0' + v % 10);
      v /= 10;
    } while (v > 0);
    while (k < width) tmp[k++] = '0';
    while (k > 0) put(tmp[--k]);
  };
  auto put_hex = [&](std::uint32_t v, int digits) {
    for (int d = digits - 1; d >= 0; --d) put(kHex[(v >> (4 * d)) & 0xF]);
  };
  const auto ns = static_cast<std::uint64_t>(f.timestamp_ns);
  put('(');
  put_dec(ns / 1'000'000'000ull, 1);
  put('.');
  put_dec((ns % 1'000'000'000ull) / 1000ull, 6);
  put(')');
  put(' ');
  for (char c : interface) put(c);
  put(' ');
  if (f.error) {
    put_hex(f.id | kErrFlag, 8);
  } else if (f.extended) {
    put_hex(f.id, 8);
  } else {
    put_hex(f.id, 3);
  }
  put('#');
  if (f.rtr) {
    put('R');
    if (f.len > 0) put(static_cast<char>('0' + f.len));
  } else {
    if (f.fd) {
      put('#');
      put(kHex[(f.fd_flags & (kFdFlagBrs | kFdFlagEsi)) | kFdFlagFdf]);  // as current candump writes it
    }
    for (std::size_t k = 0; k < f.len; ++k) {
      put(kHex[f.data[k] >> 4]);
      put(kHex[f.data[k] & 0xF]);
    }
  }
  if (direction != Direction::kUnknown) {
    put(' ');
    put(direction == Direction::kTx ? 'T' : 'R');
  }
  return n;
}

std::string format_candump_line(const CanFrame& frame, std::string_view interface, Direction direction) {
  char buf[kMaxCandumpLine];
  const std::size_t n = format_candump_line(frame, interface, direction, buf);
  return std::string(buf, n);
}

void CandumpWriter::write(const CanFrame& frame, std::string_view interface, Direction direction) {
  char buf[kMaxCandumpLine];
  const std::size_t n = format_candump_line(frame, interface, direction, buf);
  if (n == 0) {
    throw std::invalid_argument("candump writer: frame id 0x" + std::to_string(frame.id) + " on '" +
                                std::string(interface) + "' cannot be written (invalid frame or interface name)");
  }
  out_.write(buf, static_cast<std::streamsize>(n));
  out_.put('\n');
}

std::vector<LogRecord> read_candump(std::istream& in, const std::string& source) {
  std::vector<LogRecord> records;
  std::string line;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const ParsedLine p = parse_candump_line(line);
    if (p.kind == LineKind::kComment) continue;
    if (p.kind == LineKind::kError) {
      // A CR before the end: CR-only line endings made the file one line.
      const auto cr = line.find('\r');
      const bool cr_only = cr != std::string::npos && cr + 1 < line.size();
      throw Error(ErrorKind::kLog, source + ":" + std::to_string(line_no) + ": " +
                                       (cr_only ? std::string("a carriage return (\\r) inside the line: CR-only line "
                                                              "endings? expected LF or CRLF")
                                                : std::string(p.error)) +
                                       ": '" + common::printable(line, 80) + "'");
    }
    records.push_back({p.frame, std::string(p.interface), p.direction, line_no});
  }
  return records;
}

std::vector<LogRecord> read_candump_file(const std::string& path) {
  // The shared bounded reader: refuses /dev/zero, FIFOs and directories and
  // caps the size, so that a hostile path fails fast with its real problem.
  std::istringstream in(common::read_bounded_file(path, common::kMaxLogBytes, "candump log"));
  return read_candump(in, path);
}

std::string format_candump(std::span<const LogRecord> records) {
  std::ostringstream out;
  CandumpWriter w(out);
  for (const auto& r : records) w.write(r);
  return out.str();
}

void write_candump_file(const std::string& path, std::span<const LogRecord> records) {
  common::write_output_file(path, format_candump(records), "candump log");
}

}  // namespace stiffrt::drivers
