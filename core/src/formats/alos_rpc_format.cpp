#include "formats/alos_rpc_format.hpp"

#include "formats/rpc_text_support.hpp"
#include "rfm/formats/rpc_metadata.hpp"
#include "rfm/util/atomic_file.hpp"
#include "rfm/util/error.hpp"
#include "rfm/util/number_text.hpp"

namespace rfm {

namespace {

const char* const kAlosExpected =
    "an ALOS RPC file (one line of 1026 characters of fixed-width RPC00B fields)";

struct Field {
  const char* key;
  int width;
};

constexpr Field kScalarFields[] = {
    {"LINE_OFF", 6},   {"SAMP_OFF", 5},   {"LAT_OFF", 8},   {"LONG_OFF", 9},   {"HEIGHT_OFF", 5},
    {"LINE_SCALE", 6}, {"SAMP_SCALE", 5}, {"LAT_SCALE", 8}, {"LONG_SCALE", 9}, {"HEIGHT_SCALE", 5}};
const char* const kListKeys[] = {"LINE_NUM_COEFF", "LINE_DEN_COEFF", "SAMP_NUM_COEFF",
                                 "SAMP_DEN_COEFF"};
constexpr int kCoefficientWidth = 12;

constexpr int required_length() {
  int n = 0;
  for (const Field& f : kScalarFields) n += f.width;
  return n + 4 * kTermCount * kCoefficientWidth;
}
constexpr int kRequiredLength = required_length();  // 1026

// The field of `width` characters at 0-based `first` of the only line.
ErrorLocation field_at(const ErrorLocation& where, std::size_t first, int width,
                       const std::string& key) {
  const long column = static_cast<long>(first) + 1;
  return where.with_line(1).with_field(column, column + width - 1, key);
}

}  // namespace

RfmModel parse_alos_rpc(const std::string& text, const ErrorLocation& where) {
  detail::require_text(text, where, kAlosExpected);
  // GDAL reads the first line only.
  std::size_t end = text.find_first_of("\r\n");
  if (end == std::string::npos) end = text.size();
  std::string line = text.substr(0, end);
  while (!line.empty() && (line.back() == ' ' || line.back() == '\t')) line.pop_back();
  if (line.size() != static_cast<std::size_t>(kRequiredLength))
    throw Error(
        ErrorKind::InvalidContent, where.with_line(1),
        "expected " + std::to_string(kRequiredLength) +
            " characters (10 offsets/scales and 80 coefficients of 12 characters), "
            "found " +
            std::to_string(line.size()) +
            (line.size() < static_cast<std::size_t>(kRequiredLength) ? " (truncated?)" : ""));

  KeyValues items;
  detail::KeyLocations located;
  std::size_t offset = 0;
  auto take = [&](const std::string& key, int width, bool allow_unit) {
    const std::string value = line.substr(offset, static_cast<std::size_t>(width));
    const ErrorLocation location = field_at(where, offset, width, key);
    if (!parse_double(value, allow_unit))
      throw Error(ErrorKind::InvalidContent, location,
                  "expected a finite number, found '" + detail::excerpt(value) + "'");
    located[key] = location;
    offset += static_cast<std::size_t>(width);
    return value;
  };
  for (const Field& f : kScalarFields) items.emplace_back(f.key, take(f.key, f.width, false));
  for (const char* list : kListKeys) {
    std::string joined;
    const std::size_t list_start = offset;
    for (int i = 1; i <= kTermCount; ++i) {
      if (!joined.empty()) joined += ' ';
      joined += take(std::string(list) + "_" + std::to_string(i), kCoefficientWidth, false);
    }
    located[list] = field_at(where, list_start, kTermCount * kCoefficientWidth, list);
    items.emplace_back(list, joined);
  }

  return detail::text_reader_model(items, where, detail::exact_key_locator(located), "ALOS_RPC");
}

// parse_alos_rpc records `path` as the model's source.
RfmModel read_alos_rpc(const std::string& path) {
  return parse_alos_rpc(read_text_file(path), path);
}

}  // namespace rfm
