// DigitalGlobe/Maxar .RPB: an ODL-like keyword file ("name = value;",
// BEGIN_GROUP = IMAGE ... END_GROUP = IMAGE, END;) read the way GDAL's
// CPLKeywordParser reads it (port/cplkeywordparser.cpp: C and # comments,
// quoted strings, parenthesised lists, optional <unit> words, case-insensitive
// names) and mapped onto the RPC metadata domain as GDALLoadRPBFile does.
#include "formats/rpb_format.hpp"

#include <cctype>
#include <map>
#include <optional>
#include <vector>

#include "formats/rpc_text_support.hpp"
#include "rfm/formats/rpc_metadata.hpp"
#include "rfm/util/atomic_file.hpp"
#include "rfm/util/error.hpp"
#include "rfm/util/number_text.hpp"

namespace rfm {

namespace {

const char* const kRpbExpected =
    "an RPB file ('name = value;' lines, BEGIN_GROUP = IMAGE ... END;)";

/// One keyword of the file: its value (list elements joined by spaces), the
/// line it starts on, and whether the value was a parenthesised list.
struct Keyword {
  std::string name;  // as written, with its group path ("IMAGE.lineOffset")
  std::string value;
  int line = 0;
  bool is_list = false;
  std::string unit;  // "<...>" when given
};

class KeywordReader {
 public:
  KeywordReader(const std::string& text, const ErrorLocation& where) : s_(text), where_(where) {}

  /// All keywords, keyed by the upper-case group path. A name that repeats
  /// is refused (GDAL lets the last one win, _RPC.TXT readers refuse it):
  /// which one the writer meant is unknown.
  std::map<std::string, Keyword> read() {
    std::map<std::string, Keyword> out;
    std::vector<std::string> groups;
    for (;;) {
      skip_white();
      if (at_end()) {
        if (groups.empty()) fail(line_, "the file ends before 'END;' (truncated?)");
        fail(line_, "the file ends inside group " + groups.back() +
                        " (truncated?); expected 'END_GROUP = " + groups.back() + "' and 'END;'");
      }
      const int name_line = line_;
      const std::string name = read_word();
      if (name.empty())
        fail(name_line, "expected a keyword name, found '" + detail::excerpt(rest_of_line()) + "'");
      skip_white();
      if (iequals(name, "END")) {
        if (!groups.empty())
          fail(name_line, "'END' inside group " + groups.back() +
                              "; expected 'END_GROUP = " + groups.back() + "' first");
        return out;
      }
      if (at_end() || s_[pos_] != '=')
        fail(name_line,
             "expected '=' after '" + detail::excerpt(name) + "'; expected " + kRpbExpected);
      ++pos_;
      skip_white();
      Keyword kw;
      kw.line = name_line;
      read_value(kw, name);
      if (iequals(name, "BEGIN_GROUP") || iequals(name, "BEGIN_OBJECT")) {
        if (kw.is_list || kw.value.empty()) fail(name_line, "expected a group name after '='");
        groups.push_back(kw.value);
        continue;
      }
      if (iequals(name, "END_GROUP") || iequals(name, "END_OBJECT")) {
        if (groups.empty()) fail(name_line, "END_GROUP without a matching BEGIN_GROUP");
        groups.pop_back();
        continue;
      }
      std::string path;
      for (const std::string& g : groups) path += g + ".";
      kw.name = path + name;
      const auto [it, inserted] = out.emplace(to_upper(kw.name), kw);
      if (!inserted)
        fail_key(name_line, name,
                 "the key appears twice (first on line " + std::to_string(it->second.line) +
                     "); expected each key once");
    }
  }

 private:
  [[noreturn]] void fail(int line, const std::string& what) const {
    throw Error(ErrorKind::InvalidContent, where_.with_line(line), what);
  }

  [[noreturn]] void fail_key(int line, const std::string& name, const std::string& what) const {
    throw Error(ErrorKind::InvalidContent, where_.with_line(line).with_key(detail::excerpt(name)),
                what);
  }

  bool at_end() const { return pos_ >= s_.size(); }

  std::string rest_of_line() const {
    const std::size_t e = s_.find_first_of("\r\n", pos_);
    return s_.substr(pos_, e == std::string::npos ? std::string::npos : e - pos_);
  }

  void advance() {
    if (s_[pos_] == '\n') ++line_;
    ++pos_;
  }

  void skip_white() {
    while (!at_end()) {
      const char c = s_[pos_];
      if (std::isspace(static_cast<unsigned char>(c))) {
        advance();
      } else if (c == '/' && pos_ + 1 < s_.size() && s_[pos_ + 1] == '*') {
        const int start = line_;
        pos_ += 2;
        while (!at_end() && !(s_[pos_] == '*' && pos_ + 1 < s_.size() && s_[pos_ + 1] == '/'))
          advance();
        if (at_end()) fail(start, "unterminated comment '/* ...'; expected '*/'");
        pos_ += 2;
      } else if (c == '#') {
        while (!at_end() && s_[pos_] != '\n' && s_[pos_] != '\r') ++pos_;
      } else {
        return;
      }
    }
  }

  /// A word: up to white space, '=', ';', ',', '(' or ')'; quoted strings
  /// are kept whole with their quotes.
  std::string read_word() {
    std::string w;
    while (!at_end()) {
      const char c = s_[pos_];
      if (c == '=' || c == ';' || c == ',' || c == '(' || c == ')' ||
          std::isspace(static_cast<unsigned char>(c)))
        break;
      if (c == '"' || c == '\'') {
        const int start = line_;
        w += c;
        advance();
        while (!at_end() && s_[pos_] != c) {
          w += s_[pos_];
          advance();
        }
        if (at_end())
          fail(start, std::string("unterminated quoted string; expected a closing ") + c);
        w += c;
        advance();
        continue;
      }
      w += c;
      ++pos_;
    }
    return w;
  }

  void read_value(Keyword& kw, const std::string& name) {
    if (!at_end() && s_[pos_] == '(') {
      // A list, possibly of lists: elements are joined by single spaces, the
      // way GDALLoadRPBFile turns "(a, b, c)" into "a b c".
      kw.is_list = true;
      int depth = 0;
      for (;;) {
        skip_white();
        if (at_end())
          fail_key(kw.line, name,
                   "the list that starts here is not closed; expected ')' (truncated?)");
        const char c = s_[pos_];
        if (c == '(') {
          ++depth;
          ++pos_;
        } else if (c == ')') {
          ++pos_;
          if (--depth == 0) break;
        } else if (c == ',') {
          ++pos_;
        } else if (c == '=' || c == ';') {
          fail_key(line_, name,
                   std::string("unexpected '") + c +
                       "' inside a list; expected numbers separated by ',' and a closing ')'");
        } else {
          const std::string w = read_word();
          if (!kw.value.empty()) kw.value += ' ';
          kw.value += w;
        }
      }
    } else {
      kw.value = read_word();
      if (kw.value.empty())
        fail_key(kw.line, name,
                 "expected a value after '=', found '" + detail::excerpt(rest_of_line()) + "'");
    }
    skip_white();
    if (!at_end() && s_[pos_] == '<') {
      // A unit keyword such as <PIXEL/DEGREE>. GDAL appends it to the value
      // and CPLAtof then ignores it; the number alone is kept here.
      const std::size_t close = s_.find('>', pos_);
      if (close == std::string::npos) fail(line_, "unterminated unit '<...'; expected '>'");
      const std::string unit = s_.substr(pos_, close + 1 - pos_);
      for (char ch : unit)
        if (ch == '\n') ++line_;
      kw.unit = unit;
      pos_ = close + 1;
      skip_white();
    }
    if (!at_end() && s_[pos_] == ';') ++pos_;
  }

  const std::string& s_;
  const ErrorLocation& where_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

struct RpbKey {
  const char* rpb;  // name inside the IMAGE group
  const char* rpc;  // GDAL RPC metadata name
  bool list;
  bool required;
};

constexpr RpbKey kRpbKeys[] = {
    {"errBias", "ERR_BIAS", false, false},         {"errRand", "ERR_RAND", false, false},
    {"lineOffset", "LINE_OFF", false, true},       {"sampOffset", "SAMP_OFF", false, true},
    {"latOffset", "LAT_OFF", false, true},         {"longOffset", "LONG_OFF", false, true},
    {"heightOffset", "HEIGHT_OFF", false, true},   {"lineScale", "LINE_SCALE", false, true},
    {"sampScale", "SAMP_SCALE", false, true},      {"latScale", "LAT_SCALE", false, true},
    {"longScale", "LONG_SCALE", false, true},      {"heightScale", "HEIGHT_SCALE", false, true},
    {"lineNumCoef", "LINE_NUM_COEFF", true, true}, {"lineDenCoef", "LINE_DEN_COEFF", true, true},
    {"sampNumCoef", "SAMP_NUM_COEFF", true, true}, {"sampDenCoef", "SAMP_DEN_COEFF", true, true},
};

}  // namespace

RfmModel parse_rpb(const std::string& text, const ErrorLocation& where) {
  detail::require_text(text, where, kRpbExpected);
  const std::map<std::string, Keyword> keywords = KeywordReader(text, where).read();

  KeyValues items;
  detail::KeyLocations located;  // RPC key -> line N, key lineOffset
  for (const RpbKey& k : kRpbKeys) {
    const auto it = keywords.find(to_upper(std::string("IMAGE.") + k.rpb));
    if (it == keywords.end()) {
      if (!k.required) continue;
      throw Error(ErrorKind::InvalidContent, where.with_key_in_message(k.rpb),
                  std::string("missing key ") + k.rpb + " in group IMAGE (" +
                      (k.list ? "a list of 20 numbers" : "a number") + " is required; GDAL's " +
                      k.rpc + ")");
    }
    const Keyword& kw = it->second;
    const ErrorLocation location = where.with_line(kw.line).with_key(k.rpb);
    if (k.list && !kw.is_list)
      throw Error(ErrorKind::InvalidContent, location,
                  "expected a list of 20 numbers in parentheses, found '" +
                      detail::excerpt(kw.value) + "'");
    if (!k.list && kw.is_list)
      throw Error(ErrorKind::InvalidContent, location, "expected a single number, found a list");
    items.emplace_back(k.rpc, kw.value);
    located[k.rpc] = location;
  }
  return detail::text_reader_model(
      items, where,
      [&](const std::string& rpc_key) -> std::optional<ErrorLocation> {
        auto it = located.find(rpc_key);
        if (it != located.end()) return it->second;
        // LINE_NUM_COEFF_5 and the like: the list and the term.
        const std::size_t us = rpc_key.find_last_of('_');
        if (us == std::string::npos) return std::nullopt;
        it = located.find(rpc_key.substr(0, us));
        if (it == located.end()) return std::nullopt;
        return it->second.with_key(it->second.key + " (coefficient " + rpc_key.substr(us + 1) +
                                   ")");
      },
      "RPB");
}

// parse_rpb records `path` as the model's source.
RfmModel read_rpb(const std::string& path) {
  return parse_rpb(read_text_file(path), path);
}

std::string format_rpb(const RfmModel& model) {
  model.validate(model.source_path);
  const KeyValues items = rpc_metadata_from_model(model);
  std::string out;
  out += "SpecId = \"RPC00B\";\n";
  out += "BEGIN_GROUP = IMAGE\n";
  for (const RpbKey& k : kRpbKeys) {
    const std::string* value = find_key(items, k.rpc);
    if (!value) continue;  // ERR_BIAS / ERR_RAND when unknown
    if (!k.list) {
      out += std::string("\t") + k.rpb + " = " + *value + ";\n";
      continue;
    }
    // One coefficient per line, so that no line comes near 100 characters.
    out += std::string("\t") + k.rpb + " = (\n";
    std::size_t start = 0;
    for (int i = 0; i < kTermCount; ++i) {
      std::size_t end = value->find(' ', start);
      if (end == std::string::npos) end = value->size();
      out += "\t\t\t" + value->substr(start, end - start) + (i + 1 < kTermCount ? ",\n" : ");\n");
      start = end + 1;
    }
  }
  out += "END_GROUP = IMAGE\n";
  out += "END;\n";
  return out;
}

}  // namespace rfm
