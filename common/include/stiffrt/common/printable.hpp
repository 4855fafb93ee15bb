#pragma once
// User text shown back in an error message, with its control characters made
// visible: "wrong type: got '200\r'" instead of a message whose closing quote
// a trailing carriage return hides (the terminal returns to column 0 and the
// rest of the line overwrites it), and no escape sequence of a hostile file
// reaches the terminal. \r \n \t as such, every other byte below 0x20 and
// 0x7F as \xNN; everything else (UTF-8 included) unchanged.
#include <cstddef>
#include <string>
#include <string_view>

namespace stiffrt::common {

std::string printable(std::string_view text);

// The same, cut to at most max_chars of the original text ("..." appended).
std::string printable(std::string_view text, std::size_t max_chars);

}  // namespace stiffrt::common
