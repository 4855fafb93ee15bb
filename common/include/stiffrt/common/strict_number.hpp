#pragma once
// Strict decimal numbers for flags and YAML scalars: what a person writes
// for a duration, a rate or a torque. Refused: hexadecimal ("0x10", which
// strtod and stod take as 16), leading or trailing blanks, "inf"/"nan",
// numbers that overflow, empty text. One optional leading '+' or '-'.
#include <cstdint>
#include <optional>
#include <string_view>

namespace stiffrt::common {

std::optional<double> parse_decimal(std::string_view text);
std::optional<std::int64_t> parse_decimal_integer(std::string_view text);

}  // namespace stiffrt::common
