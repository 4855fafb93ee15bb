#include "stiffrt/common/strict_number.hpp"

#include <charconv>
#include <cmath>

namespace stiffrt::common {

namespace {

// A number is digits, '.', an exponent; nothing else (from_chars itself
// would also take "inf", "nan" and, with `hex`, hexadecimal).
bool decimal_shape(std::string_view t) {
  if (t.empty()) return false;
  bool digit = false;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const char c = t[i];
    if (c >= '0' && c <= '9') {
      digit = true;
    } else if (c == '.' || c == 'e' || c == 'E') {
    } else if ((c == '-' || c == '+') && i > 0 && (t[i - 1] == 'e' || t[i - 1] == 'E')) {
    } else {
      return false;
    }
  }
  return digit;
}

std::string_view strip_sign(std::string_view t, bool& negative) {
  negative = false;
  if (!t.empty() && (t.front() == '+' || t.front() == '-')) {
    negative = t.front() == '-';
    t.remove_prefix(1);
  }
  return t;
}

}  // namespace

std::optional<double> parse_decimal(std::string_view text) {
  bool negative = false;
  const std::string_view t = strip_sign(text, negative);
  if (!decimal_shape(t)) return std::nullopt;
  double v = 0.0;
  const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v, std::chars_format::general);
  if (ec != std::errc() || p != t.data() + t.size() || !std::isfinite(v)) return std::nullopt;
  return negative ? -v : v;
}

std::optional<std::int64_t> parse_decimal_integer(std::string_view text) {
  bool negative = false;
  const std::string_view t = strip_sign(text, negative);
  if (t.empty()) return std::nullopt;
  for (const char c : t) {
    if (c < '0' || c > '9') return std::nullopt;
  }
  // Parse the magnitude as unsigned so that INT64_MIN still fits.
  std::uint64_t m = 0;
  const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), m, 10);
  if (ec != std::errc() || p != t.data() + t.size()) return std::nullopt;
  constexpr std::uint64_t kMax = static_cast<std::uint64_t>(INT64_MAX);
  if (!negative && m > kMax) return std::nullopt;
  if (negative && m > kMax + 1) return std::nullopt;
  return negative ? static_cast<std::int64_t>(0 - m) : static_cast<std::int64_t>(m);
}

}  // namespace stiffrt::common
