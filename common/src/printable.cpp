#include "stiffrt/common/printable.hpp"

#include <cstdio>

namespace stiffrt::common {

std::string printable(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\r') {
      out += "\\r";
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20 || c == 0x7F) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02X", static_cast<unsigned>(c));
      out += buf;
    } else {
      out += ch;
    }
  }
  return out;
}

std::string printable(std::string_view text, std::size_t max_chars) {
  if (text.size() <= max_chars) return printable(text);
  return printable(text.substr(0, max_chars)) + "...";
}

}  // namespace stiffrt::common
