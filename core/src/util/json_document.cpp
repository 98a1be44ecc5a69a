#include "util/json_document.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <map>
#include <system_error>
#include <vector>

namespace rfm::detail {

namespace {

// The last object key that starts before byte `pos` of `text` ("" if none):
// names the key a syntax error is in, e.g. "lat_scale": NaN.
std::string last_key_before(const std::string& text, std::size_t pos) {
  pos = std::min(pos, text.size());
  std::size_t colon = text.rfind(':', pos);
  while (colon != std::string::npos) {
    std::size_t q = colon;
    while (q > 0 && std::isspace(static_cast<unsigned char>(text[q - 1]))) --q;
    if (q >= 2 && text[q - 1] == '"') {
      const std::size_t open = text.rfind('"', q - 2);
      if (open != std::string::npos) return text.substr(open + 1, q - 2 - open);
    }
    if (colon == 0) break;
    colon = text.rfind(':', colon - 1);
  }
  return "";
}

std::string short_text(const std::string& s) {
  std::string e = s.size() > 60 ? s.substr(0, 60) + "..." : s;
  for (char& c : e)
    if (!std::isprint(static_cast<unsigned char>(c))) c = '?';
  return e;
}

long line_at(std::string_view text, std::size_t byte) {
  const std::size_t end = std::min(byte, text.size());
  return 1 + static_cast<long>(std::count(text.begin(), text.begin() + end, '\n'));
}

// A number literal of valid JSON at `text[i]`: its length.
std::size_t number_length(std::string_view text, std::size_t i) {
  std::size_t e = i;
  while (e < text.size() && (std::isdigit(static_cast<unsigned char>(text[e])) || text[e] == '-' ||
                             text[e] == '+' || text[e] == '.' || text[e] == 'e' || text[e] == 'E'))
    ++e;
  return e - i;
}

// Refuses a number that underflows a double (1e-400): nlohmann reads it as 0
// and says nothing, so a positive value would be reported as "found 0".
void require_no_underflow(std::string_view literal, std::string_view text, std::size_t at,
                          const ErrorLocation& where) {
  const std::size_t exponent = literal.find_first_of("eE");
  const std::string_view mantissa = literal.substr(0, exponent);
  if (exponent == std::string_view::npos ||
      mantissa.find_first_of("123456789") == std::string_view::npos)
    return;  // without an exponent, or zero
  double v = 0.0;
  const auto r = std::from_chars(literal.data(), literal.data() + literal.size(), v);
  if (r.ec != std::errc::result_out_of_range && v != 0.0) return;
  ErrorLocation here = where.with_line(line_at(text, at));
  const std::string key = last_key_before(std::string(text.substr(0, at)), at);
  if (!key.empty()) here = here.with_key(short_text(key));
  throw Error(ErrorKind::InvalidContent, here,
              "the number " + short_text(std::string(literal)) +
                  " underflows a double (its magnitude is below about 2.2e-308, which a double "
                  "holds only as 0 or with lost digits); write 0 if zero is meant");
}

}  // namespace

nlohmann::json parse_json_text(const std::string& text, const ErrorLocation& where,
                               const std::string& what) {
  const std::size_t start = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text.begin() + static_cast<std::ptrdiff_t>(start), text.end());
  } catch (const nlohmann::json::exception& e) {
    // nlohmann's message says where (line, column) and what it expected; a
    // number overflow (1e999) says neither, so find the literal.
    std::string message = e.what();
    const std::size_t p = message.find("] ");
    if (p != std::string::npos) message = message.substr(p + 2);
    std::size_t byte = std::string::npos;
    if (const auto* pe = dynamic_cast<const nlohmann::json::parse_error*>(&e))
      byte = pe->byte + start;
    const std::size_t quote = message.find("parsing '");
    if (byte == std::string::npos && quote != std::string::npos) {
      const std::string literal =
          message.substr(quote + 9, message.find('\'', quote + 9) - quote - 9);
      byte = text.find(literal);
      if (message.find("number overflow") != std::string::npos)
        message = "the number " + literal + " is out of the range of a double (about 1.8e308)";
    }
    ErrorLocation at = where;
    if (byte != std::string::npos && byte > 0) at = at.with_line(line_at(text, byte - 1));
    if (byte != std::string::npos) {
      const std::string key = last_key_before(text, byte);
      if (!key.empty()) at = at.with_key(short_text(key));
    }
    throw Error(ErrorKind::InvalidContent, at,
                "not valid JSON (expected " + what + "): " + message);
  }
  require_unique_json_keys(std::string_view(text).substr(start), where);
  return doc;
}

void require_unique_json_keys(std::string_view text, const ErrorLocation& where) {
  // A scan of the (valid) text: strings, and the objects and arrays they
  // are in; a string followed by ':' inside an object is a key. Numbers
  // that underflow are refused on the way.
  struct Scope {
    bool object;
    std::map<std::string_view, long> keys;  // raw key text -> line
  };
  std::vector<Scope> scopes;
  long line = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
    } else if (c == '{' || c == '[') {
      scopes.push_back({c == '{', {}});
    } else if (c == '}' || c == ']') {
      if (!scopes.empty()) scopes.pop_back();
    } else if (c == '-' || std::isdigit(static_cast<unsigned char>(c))) {
      const std::size_t n = number_length(text, i);
      require_no_underflow(text.substr(i, n), text, i, where);
      i += n - 1;
    } else if (c == '"') {
      const std::size_t open = i;
      for (++i; i < text.size() && text[i] != '"'; ++i)
        if (text[i] == '\\') ++i;
      const std::string_view s = text.substr(open + 1, i - open - 1);
      const long key_line = line;  // a JSON string holds no raw newline
      std::size_t j = i + 1;
      while (j < text.size() && std::isspace(static_cast<unsigned char>(text[j]))) {
        if (text[j] == '\n') ++line;
        ++j;
      }
      i = j - 1;
      if (j < text.size() && text[j] == ':' && !scopes.empty() && scopes.back().object) {
        const auto [it, inserted] = scopes.back().keys.emplace(s, key_line);
        if (!inserted)
          throw Error(ErrorKind::InvalidContent,
                      where.with_line(key_line).with_key(short_text(std::string(s))),
                      "the key appears twice in one object (first on line " +
                          std::to_string(it->second) + "); expected each key once");
      }
    }
  }
}

}  // namespace rfm::detail
