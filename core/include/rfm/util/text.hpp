// ASCII text helpers of the readers: case-insensitive comparison (RPC keys
// and XML element names are matched the way GDAL matches them), case
// conversion and trimming. Locale-independent on purpose: a user's locale
// must not change how a file or an option is read.
#pragma once

#include <string>
#include <string_view>

namespace rfm {

/// Space, tab, line feed, vertical tab, form feed, carriage return (what
/// isspace() says in the C locale).
inline bool is_ascii_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\v' || c == '\f' || c == '\r';
}

inline char ascii_lower(char c) {
  return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c;
}
inline char ascii_upper(char c) {
  return c >= 'a' && c <= 'z' ? static_cast<char>(c - 'a' + 'A') : c;
}

inline std::string to_lower(std::string s) {
  for (char& c : s) c = ascii_lower(c);
  return s;
}
inline std::string to_upper(std::string s) {
  for (char& c : s) c = ascii_upper(c);
  return s;
}

/// `s` without leading and trailing white space.
inline std::string trim(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && is_ascii_space(s[b])) ++b;
  while (e > b && is_ascii_space(s[e - 1])) --e;
  return std::string(s.substr(b, e - b));
}

/// Equal but for the case of ASCII letters.
inline bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (ascii_upper(a[i]) != ascii_upper(b[i])) return false;
  return true;
}

/// Whether `s` ends with `suffix`, ignoring the case of ASCII letters.
inline bool iends_with(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && iequals(s.substr(s.size() - suffix.size()), suffix);
}

}  // namespace rfm
