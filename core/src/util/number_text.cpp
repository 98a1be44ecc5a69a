#include "rfm/util/number_text.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <string>

namespace rfm {

std::string format_double(double v) {
  std::array<char, 64> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), res.ptr);
}

namespace {
bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}
bool is_digit(char c) {
  return c >= '0' && c <= '9';
}
bool is_letter(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
}
}  // namespace

std::optional<double> parse_double(std::string_view text, bool allow_unit) {
  std::size_t b = 0, e = text.size();
  while (b < e && is_space(text[b])) ++b;
  while (e > b && is_space(text[e - 1])) --e;
  if (b == e) return std::nullopt;
  std::string s(text.substr(b, e - b));
  // Only digits, signs, '.', exponent letters: rejects "nan", "inf", hex.
  std::size_t n = 0;
  if (n < s.size() && (s[n] == '+' || s[n] == '-')) ++n;
  bool digit = false;
  while (n < s.size() && is_digit(s[n])) ++n, digit = true;
  if (n < s.size() && s[n] == '.') {
    ++n;
    while (n < s.size() && is_digit(s[n])) ++n, digit = true;
  }
  if (!digit) return std::nullopt;
  if (n < s.size() && (s[n] == 'e' || s[n] == 'E')) {
    std::size_t m = n + 1;
    if (m < s.size() && (s[m] == '+' || s[m] == '-')) ++m;
    bool exp_digit = false;
    while (m < s.size() && is_digit(s[m])) ++m, exp_digit = true;
    if (!exp_digit) return std::nullopt;
    n = m;
  }
  std::string rest = s.substr(n);
  std::size_t r = 0;
  while (r < rest.size() && is_space(rest[r])) ++r;
  rest = rest.substr(r);
  if (!rest.empty()) {
    if (!allow_unit) return std::nullopt;
    for (char c : rest)
      if (!is_letter(c)) return std::nullopt;
  }
  // from_chars is locale-independent; it takes no leading '+'.
  const std::size_t first = s[0] == '+' ? 1 : 0;
  double v = 0.0;
  const auto res = std::from_chars(s.data() + first, s.data() + n, v);
  if (res.ec != std::errc() || res.ptr != s.data() + n || !std::isfinite(v)) return std::nullopt;
  return v;
}

double parse_finite_number(std::string_view text, const ErrorLocation& where) {
  const std::optional<double> v = parse_double(text);
  if (!v)
    throw Error(ErrorKind::InvalidContent, where,
                "expected a finite number, found '" + std::string(text) + "'");
  return *v;
}

}  // namespace rfm
