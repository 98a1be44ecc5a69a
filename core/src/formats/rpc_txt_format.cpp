// `KEY: value` RPC text files, one key a line, as GDAL 3.6.2 reads them
// (gcore/gdal_mdreader.cpp, GDALLoadRPCFile, used by the GeoEye, OrbView,
// KOMPSAT and EROS readers): the ten offsets and scales, optional ERR_BIAS and
// ERR_RAND, and LINE_NUM_COEFF_1 ... SAMP_DEN_COEFF_20. Values may carry a
// unit word ("+003754.00 pixels") and be zero padded; lines may end in CR LF;
// KOMPSAT separates key and value by a tab. Keys are case-insensitive and
// GDAL also accepts '=' as the separator.
#include "formats/rpc_txt_format.hpp"

#include <algorithm>
#include <map>
#include <vector>

#include "formats/rpc_text_support.hpp"
#include "rfm/formats/rpc_metadata.hpp"
#include "rfm/util/atomic_file.hpp"
#include "rfm/util/error.hpp"
#include "rfm/util/number_text.hpp"

namespace rfm {

namespace {

const char* const kTxtExpected = "an RPC text file ('KEY: value' lines such as 'LINE_OFF: 1234')";

const char* const kSingleKeys[] = {"ERR_BIAS",   "ERR_RAND",  "LINE_OFF",   "SAMP_OFF",
                                   "LAT_OFF",    "LONG_OFF",  "HEIGHT_OFF", "LINE_SCALE",
                                   "SAMP_SCALE", "LAT_SCALE", "LONG_SCALE", "HEIGHT_SCALE",
                                   "MIN_LONG",   "MIN_LAT",   "MAX_LONG",   "MAX_LAT"};
const char* const kListKeys[] = {"LINE_NUM_COEFF", "LINE_DEN_COEFF", "SAMP_NUM_COEFF",
                                 "SAMP_DEN_COEFF"};

struct Entry {
  std::string key;  // as written
  std::string value;
  int line = 0;
};

/// The coefficient index (1-based) when `upper_key` is LIST_<n>, else 0;
/// -1 when it is LIST_<something that is not a number>.
int coefficient_index(const std::string& upper_key, const std::string& list) {
  if (upper_key.size() <= list.size() + 1 || upper_key.compare(0, list.size(), list) != 0 ||
      upper_key[list.size()] != '_')
    return 0;
  const std::string n = upper_key.substr(list.size() + 1);
  if (n.size() > 6) return -1;
  int v = 0;
  for (char c : n) {
    if (c < '0' || c > '9') return -1;
    v = v * 10 + (c - '0');
  }
  return v;
}

}  // namespace

namespace {

// The digits before and after the exponent of a number as written
// ("+1.234567890000000E-01" -> 16, 2): what the writer of the file used for
// every coefficient.
std::pair<int, int> number_shape(const std::string& v) {
  int mantissa = 0, exponent = 0;
  bool in_exponent = false;
  for (char c : v) {
    if (c == 'e' || c == 'E') in_exponent = true;
    if (c >= '0' && c <= '9') ++(in_exponent ? exponent : mantissa);
  }
  return {mantissa, exponent};
}

// How a coefficient is written: significant digits of the mantissa (leading
// zeros not counted), whether it has an exponent and how many digits that has.
struct NumberDigits {
  int significant = 0;
  bool has_exponent = false;
  int exponent = 0;
};

NumberDigits number_digits(const std::string& v) {
  NumberDigits d;
  bool leading = true;
  for (char c : v) {
    if (c == 'e' || c == 'E') {
      d.has_exponent = true;
    } else if (c >= '0' && c <= '9') {
      if (d.has_exponent) {
        ++d.exponent;
      } else if (c != '0' || !leading) {
        leading = false;
        ++d.significant;
      }
    }
  }
  return d;
}

// A file cut inside its last number (a truncated download or copy) still
// parses: 1.2345678E-0 is a number. When the file has no final newline and
// ends in a coefficient that is written shorter than the way the other
// coefficients show their writer writes numbers, the file ends inside that
// value: refuse it. Fixed-width writers (%+.15E) give every coefficient one
// shape; variable-width ones (shortest round trip, %.15g) still give every
// exponent the same number of digits, and every non-zero coefficient at
// least 15 significant digits or so.
void require_complete_last_value(const std::string& text,
                                 const std::map<std::string, Entry>& entries,
                                 const ErrorLocation& where) {
  if (text.empty() || text.back() == '\n' || text.back() == '\r') return;
  const Entry* last = nullptr;
  std::map<std::pair<int, int>, int> shapes;
  int coefficients = 0;
  for (const auto& [upper, e] : entries) {
    if (upper.find("_COEFF_") == std::string::npos) continue;
    ++coefficients;
    if (!last || e.line > last->line) last = &e;
  }
  if (!last || coefficients < 10) return;
  // Only a coefficient on the last line is where the file ends.
  for (const auto& [upper, e] : entries)
    if (e.line > last->line) return;
  const auto cut = [&](const std::string& why) {
    throw Error(ErrorKind::InvalidContent, where.with_line(last->line).with_key(last->key),
                "the file ends inside this value ('" + detail::excerpt(last->value) +
                    "', no final newline, " + why +
                    "): the file is truncated; copy or download it again");
  };
  for (const auto& [upper, e] : entries)
    if (upper.find("_COEFF_") != std::string::npos && &e != last) ++shapes[number_shape(e.value)];
  const auto common =
      std::max_element(shapes.begin(), shapes.end(),
                       [](const auto& a, const auto& b) { return a.second < b.second; });
  // One style: nine in ten share it (a shortest-round-trip writer may give
  // half its numbers 16 digits and the rest 15 or 17).
  if (common != shapes.end() && 10 * common->second >= 9 * (coefficients - 1)) {
    const std::pair<int, int> shape = number_shape(last->value);
    if (shape.first < common->first.first || shape.second < common->first.second)
      cut("shorter than the other coefficients");
    return;
  }

  // Variable width: the exponents, then the significant digits.
  const NumberDigits end = number_digits(last->value);
  int with_exponent = 0, others = 0, min_exponent = 1 << 20;
  std::vector<int> significant;
  for (const auto& [upper, e] : entries) {
    if (upper.find("_COEFF_") == std::string::npos || &e == last) continue;
    ++others;
    const NumberDigits d = number_digits(e.value);
    if (d.has_exponent) {
      ++with_exponent;
      min_exponent = std::min(min_exponent, d.exponent);
    }
    if (d.significant > 0) significant.push_back(d.significant);
  }
  if (with_exponent == others && !end.has_exponent)
    cut("without the exponent every other coefficient has");
  if (with_exponent >= 10 && end.has_exponent && end.exponent < min_exponent)
    cut(std::to_string(end.exponent) + " exponent digit" + (end.exponent == 1 ? "" : "s") +
        " where every other coefficient has " + std::to_string(min_exponent));
  // Nine in ten non-zero coefficients with >= 12 significant digits: a
  // writer of full precision; a shorter non-zero last value is cut.
  if (end.significant == 0 || significant.size() < 10) return;
  std::sort(significant.begin(), significant.end());
  const int typical = significant[significant.size() / 10];
  if (typical >= 12 && end.significant < typical)
    cut(std::to_string(end.significant) + " significant digits where nine in ten coefficients " +
        "have " + std::to_string(typical) + " or more; if the value is complete, end the file " +
        "with a newline");
}

}  // namespace

RfmModel parse_rpc_txt(const std::string& text, const ErrorLocation& where) {
  detail::require_text(text, where, kTxtExpected);

  // Every `KEY: value` line; keys upper-cased.
  std::map<std::string, Entry> entries;
  int line_no = 0;
  // A UTF-8 byte order mark (editors on Windows add one), as every other
  // reader accepts it.
  std::size_t pos = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
  while (pos <= text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    const std::string t = trim(line);
    if (t.empty()) continue;
    const std::size_t sep = t.find_first_of(":=");
    const ErrorLocation at = where.with_line(line_no);
    if (sep == std::string::npos || sep == 0)
      throw Error(
          ErrorKind::InvalidContent, at,
          "expected 'KEY: value', found '" + detail::excerpt(t) + "'; expected " + kTxtExpected);
    Entry e{trim(t.substr(0, sep)), trim(t.substr(sep + 1)), line_no};
    for (char c : e.key)
      if (is_ascii_space(c))
        throw Error(ErrorKind::InvalidContent, at,
                    "expected 'KEY: value' with a key without spaces, found '" +
                        detail::excerpt(e.key) + "'");
    const std::string upper = to_upper(e.key);
    const auto [it, inserted] = entries.emplace(upper, e);
    if (!inserted)
      throw Error(ErrorKind::InvalidContent, at.with_key(e.key),
                  "the key appears twice (first on line " + std::to_string(it->second.line) +
                      "); expected each key once");
  }

  require_complete_last_value(text, entries, where);

  // Coefficient keys outside 1..20 (LINE_NUM_COEFF_21, _0, _x) are mistakes,
  // not vendor extensions: say so instead of ignoring them.
  for (const auto& [upper, e] : entries) {
    for (const char* list : kListKeys) {
      const int n = coefficient_index(upper, list);
      if (n == 0) continue;
      if (n < 0 || n > kTermCount)
        throw Error(ErrorKind::InvalidContent, where.with_line(e.line).with_key(e.key),
                    std::string("unexpected coefficient key; a list has exactly 20 terms, ") +
                        list + "_1 ... " + list + "_20");
    }
  }

  KeyValues items;
  detail::KeyLocations located;  // RPC key -> line N, key K
  auto location = [&where](const Entry& e) { return where.with_line(e.line).with_key(e.key); };
  for (const char* key : kSingleKeys) {
    const auto it = entries.find(key);
    if (it == entries.end()) continue;  // model_from_rpc_metadata names missing ones
    items.emplace_back(key, it->second.value);
    located[key] = location(it->second);
  }
  for (const char* list : kListKeys) {
    std::string joined;
    for (int i = 1; i <= kTermCount; ++i) {
      const std::string key = std::string(list) + "_" + std::to_string(i);
      const auto it = entries.find(key);
      if (it == entries.end())
        throw Error(ErrorKind::InvalidContent, where.with_key_in_message(key),
                    "missing key " + key + " (a number is required; " + list + "_1 ... " + list +
                        "_20 must all be present)");
      const Entry& e = it->second;
      // One number per key: a space inside would shift the terms that follow.
      if (!parse_double(e.value, false))
        throw Error(ErrorKind::InvalidContent, location(e),
                    "expected a finite number, found '" + detail::excerpt(e.value) + "'");
      if (!joined.empty()) joined += ' ';
      joined += e.value;
      located[key] = location(e);
    }
    items.emplace_back(list, joined);
  }

  return detail::text_reader_model(items, where, detail::exact_key_locator(located), "RPC_TXT");
}

// parse_rpc_txt records `path` as the model's source.
RfmModel read_rpc_txt(const std::string& path) {
  return parse_rpc_txt(read_text_file(path), path);
}

std::string format_rpc_txt(const RfmModel& model) {
  model.validate(model.source_path);
  const KeyValues items = rpc_metadata_from_model(model);
  std::string out;
  // GDALWriteRPCTXTFile's order: ERR_BIAS, ERR_RAND, offsets, scales, then
  // the four lists one coefficient a line.
  for (const char* key : kSingleKeys) {
    const std::string k = key;
    if (k.rfind("MIN_", 0) == 0 || k.rfind("MAX_", 0) == 0) continue;  // not part of the layout
    if (const std::string* v = find_key(items, key)) out += k + ": " + *v + "\n";
  }
  for (const char* list : kListKeys) {
    const std::string* v = find_key(items, list);
    std::size_t start = 0;
    for (int i = 1; i <= kTermCount; ++i) {
      std::size_t end = v->find(' ', start);
      if (end == std::string::npos) end = v->size();
      out +=
          std::string(list) + "_" + std::to_string(i) + ": " + v->substr(start, end - start) + "\n";
      start = end + 1;
    }
  }
  return out;
}

}  // namespace rfm
