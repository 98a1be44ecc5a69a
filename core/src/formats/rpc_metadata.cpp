#include "rfm/formats/rpc_metadata.hpp"

#include <cctype>
#include <sstream>

#include "rfm/util/error.hpp"
#include "rfm/util/number_text.hpp"
#include "rfm/util/text.hpp"

namespace rfm {

namespace {

std::string excerpt(const std::string& s) {
  std::string e = s.size() > 40 ? s.substr(0, 40) + "..." : s;
  for (char& c : e)
    if (!std::isprint(static_cast<unsigned char>(c))) c = '?';
  return e;
}

double required_number(const KeyValues& items, const ErrorLocation& where, const char* key) {
  const std::string* v = find_key(items, key);
  if (!v)
    throw Error(ErrorKind::InvalidContent, where.with_key_in_message(key),
                std::string("missing key ") + key + " (a number is required)");
  const std::optional<double> d = parse_double(*v, true);
  if (!d)
    throw Error(ErrorKind::InvalidContent, where.with_key(key),
                "expected a finite number, found '" + excerpt(*v) + "'");
  return *d;
}

std::optional<double> optional_number(const KeyValues& items, const ErrorLocation& where,
                                      const char* key) {
  const std::string* v = find_key(items, key);
  if (!v) return std::nullopt;
  const std::optional<double> d = parse_double(*v, true);
  if (!d)
    throw Error(ErrorKind::InvalidContent, where.with_key(key),
                "expected a finite number, found '" + excerpt(*v) + "'");
  return d;
}

Coefficients required_coefficients(const KeyValues& items, const ErrorLocation& where,
                                   const char* key) {
  const std::string* v = find_key(items, key);
  if (!v)
    throw Error(ErrorKind::InvalidContent, where.with_key_in_message(key),
                std::string("missing key ") + key + " (20 numbers are required)");
  std::istringstream in(*v);
  std::string token;
  Coefficients c{};
  int count = 0;
  while (in >> token) {
    const std::optional<double> d = parse_double(token, false);
    if (!d)
      throw Error(ErrorKind::InvalidContent, where.with_key(key),
                  "coefficient " + std::to_string(count + 1) + " is not a finite number: '" +
                      excerpt(token) + "'");
    if (count < kTermCount) c[count] = *d;
    ++count;
  }
  if (count != kTermCount)
    throw Error(ErrorKind::InvalidContent, where.with_key(key),
                "expected 20 coefficients, found " + std::to_string(count));
  return c;
}

}  // namespace

const std::string* find_key(const KeyValues& items, const std::string& key) {
  for (const auto& [k, v] : items)
    if (iequals(k, key)) return &v;
  return nullptr;
}

RfmModel model_from_rpc_metadata(const KeyValues& items, const ErrorLocation& where) {
  RfmModel m;
  Normalization& n = m.norm;
  n.line_off = required_number(items, where, "LINE_OFF");
  n.samp_off = required_number(items, where, "SAMP_OFF");
  n.lat_off = required_number(items, where, "LAT_OFF");
  n.lon_off = required_number(items, where, "LONG_OFF");
  n.height_off = required_number(items, where, "HEIGHT_OFF");
  n.line_scale = required_number(items, where, "LINE_SCALE");
  n.samp_scale = required_number(items, where, "SAMP_SCALE");
  n.lat_scale = required_number(items, where, "LAT_SCALE");
  n.lon_scale = required_number(items, where, "LONG_SCALE");
  n.height_scale = required_number(items, where, "HEIGHT_SCALE");
  m.line_num = required_coefficients(items, where, "LINE_NUM_COEFF");
  m.line_den = required_coefficients(items, where, "LINE_DEN_COEFF");
  m.samp_num = required_coefficients(items, where, "SAMP_NUM_COEFF");
  m.samp_den = required_coefficients(items, where, "SAMP_DEN_COEFF");
  if (auto v = optional_number(items, where, "ERR_BIAS")) m.err_bias = *v;
  if (auto v = optional_number(items, where, "ERR_RAND")) m.err_rand = *v;
  const auto min_lon = optional_number(items, where, "MIN_LONG");
  const auto min_lat = optional_number(items, where, "MIN_LAT");
  const auto max_lon = optional_number(items, where, "MAX_LONG");
  const auto max_lat = optional_number(items, where, "MAX_LAT");
  if (min_lon && min_lat && max_lon && max_lat) {
    GroundBox b = m.ground_domain();
    b.min_lon = *min_lon;
    b.min_lat = *min_lat;
    b.max_lon = *max_lon;
    b.max_lat = *max_lat;
    m.ground_validity = b;
  }
  m.validate(where);
  return m;
}

KeyValues rpc_metadata_from_model(const RfmModel& m) {
  auto list = [](const Coefficients& c) {
    std::string s;
    for (int i = 0; i < kTermCount; ++i) {
      if (i) s += ' ';
      s += format_double(c[i]);
    }
    return s;
  };
  const Normalization& n = m.norm;
  KeyValues kv;
  if (m.err_bias >= 0.0) kv.emplace_back("ERR_BIAS", format_double(m.err_bias));
  if (m.err_rand >= 0.0) kv.emplace_back("ERR_RAND", format_double(m.err_rand));
  kv.emplace_back("LINE_OFF", format_double(n.line_off));
  kv.emplace_back("SAMP_OFF", format_double(n.samp_off));
  kv.emplace_back("LAT_OFF", format_double(n.lat_off));
  kv.emplace_back("LONG_OFF", format_double(n.lon_off));
  kv.emplace_back("HEIGHT_OFF", format_double(n.height_off));
  kv.emplace_back("LINE_SCALE", format_double(n.line_scale));
  kv.emplace_back("SAMP_SCALE", format_double(n.samp_scale));
  kv.emplace_back("LAT_SCALE", format_double(n.lat_scale));
  kv.emplace_back("LONG_SCALE", format_double(n.lon_scale));
  kv.emplace_back("HEIGHT_SCALE", format_double(n.height_scale));
  kv.emplace_back("LINE_NUM_COEFF", list(m.line_num));
  kv.emplace_back("LINE_DEN_COEFF", list(m.line_den));
  kv.emplace_back("SAMP_NUM_COEFF", list(m.samp_num));
  kv.emplace_back("SAMP_DEN_COEFF", list(m.samp_den));
  if (m.ground_validity) {
    kv.emplace_back("MIN_LONG", format_double(m.ground_validity->min_lon));
    kv.emplace_back("MIN_LAT", format_double(m.ground_validity->min_lat));
    kv.emplace_back("MAX_LONG", format_double(m.ground_validity->max_lon));
    kv.emplace_back("MAX_LAT", format_double(m.ground_validity->max_lat));
  }
  return kv;
}

}  // namespace rfm
