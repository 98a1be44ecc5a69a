// CSV GCPs with a header (docs/gcps.md) and the delimited-table reader that
// the QGIS .points reader shares.
#include <algorithm>
#include <cctype>
#include <map>
#include <sstream>

#include "gcps/gcp_readers.hpp"
#include "rfm/util/atomic_file.hpp"
#include "rfm/util/error.hpp"
#include "rfm/util/number_text.hpp"
#include "rfm/util/text.hpp"

namespace rfm::detail {
namespace {

// A field without surrounding white space and double quotes.
std::string unquoted_field(const std::string& s) {
  std::string t = trim(s);
  if (t.size() >= 2 && t.front() == '"' && t.back() == '"') t = t.substr(1, t.size() - 2);
  return t;
}

std::vector<std::string> split(const std::string& line, char delimiter) {
  std::vector<std::string> out;
  if (delimiter == ' ') {
    std::istringstream is(line);
    std::string f;
    while (is >> f) out.push_back(f);
    return out;
  }
  std::string field;
  bool quoted = false;
  for (char c : line) {
    if (c == '"') quoted = !quoted;
    if (c == delimiter && !quoted) {
      out.push_back(unquoted_field(field));
      field.clear();
    } else {
      field += c;
    }
  }
  out.push_back(unquoted_field(field));
  return out;
}

// The column index of the first of `names` in the header, or -1.
int find_column(const std::vector<std::string>& columns, std::initializer_list<const char*> names) {
  for (const char* n : names) {
    const auto it = std::find(columns.begin(), columns.end(), n);
    if (it != columns.end()) return static_cast<int>(it - columns.begin());
  }
  return -1;
}

bool parse_flag(const std::string& text, bool& value) {
  const std::string t = to_lower(unquoted_field(text));
  if (t == "1" || t == "true" || t == "yes" || t == "y" || t == "check") {
    value = true;
    return true;
  }
  if (t.empty() || t == "0" || t == "false" || t == "no" || t == "n" || t == "control") {
    value = false;
    return true;
  }
  return false;
}

}  // namespace

double table_number(const std::string& text, const std::string& path, int line,
                    const std::string& column) {
  const std::optional<double> v = parse_double(unquoted_field(text));
  if (!v)
    throw Error(ErrorKind::InvalidContent, ErrorLocation(path, line).with_column(column),
                "expected a number, found '" + text + "'");
  return *v;
}

TextTable read_text_table(const std::string& text, const std::string& path) {
  TextTable t;
  std::istringstream is(text);
  std::string line;
  int number = 0;
  char delimiter = ',';
  while (std::getline(is, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (number == 1 && line.size() >= 3 && line.compare(0, 3, "\xEF\xBB\xBF") == 0)
      line.erase(0, 3);  // UTF-8 byte order mark
    const std::string trimmed = unquoted_field(line);
    if (trimmed.empty()) continue;
    if (trimmed[0] == '#') {
      t.comments.push_back(trimmed);
      continue;
    }
    if (t.columns.empty()) {
      delimiter = line.find(',') != std::string::npos    ? ','
                  : line.find(';') != std::string::npos  ? ';'
                  : line.find('\t') != std::string::npos ? '\t'
                                                         : ' ';
      for (const std::string& c : split(line, delimiter)) t.columns.push_back(to_lower(c));
      continue;
    }
    std::vector<std::string> fields = split(line, delimiter);
    if (fields.size() != t.columns.size())
      throw Error(ErrorKind::InvalidContent, ErrorLocation(path, number),
                  "expected " + std::to_string(t.columns.size()) +
                      " fields as in the header, found " + std::to_string(fields.size()));
    t.rows.push_back({number, std::move(fields)});
  }
  if (t.columns.empty())
    throw Error(ErrorKind::InvalidContent, path, "empty file: expected a header line and GCP rows");
  return t;
}

RawGcpFile read_csv_gcps(const std::string& path, const GcpReadOptions& options) {
  const TextTable t = read_text_table(read_text_file(path), path);
  const int col = find_column(t.columns, {"col", "column", "pixel", "sample", "px"});
  const int row = find_column(t.columns, {"row", "line", "py"});
  if (col < 0 || row < 0)
    throw Error(ErrorKind::InvalidContent, ErrorLocation(path, 1),
                "missing pixel columns: the header needs 'col,row' or 'pixel,line' (GDAL "
                "convention, (0,0) = top-left corner)");
  int x = find_column(t.columns, {"lon", "long", "longitude"});
  int y = find_column(t.columns, {"lat", "latitude"});
  int z = find_column(t.columns, {"h", "height", "ellipsoidal_height", "alt", "z"});
  const bool projected = x < 0 && y < 0;
  if (projected) {
    x = find_column(t.columns, {"x", "easting"});
    y = find_column(t.columns, {"y", "northing"});
  }
  if (x < 0 || y < 0)
    throw Error(ErrorKind::InvalidContent, ErrorLocation(path, 1).with_remedy("GcpReadOptions.srs"),
                "missing ground columns: the header needs 'lon,lat[,h]' (WGS84, ellipsoidal "
                "heights) or 'x,y[,z]' with their CRS");
  if (projected && options.srs.empty())
    throw Error(ErrorKind::Usage, ErrorLocation(path, 1).with_remedy("GcpReadOptions.srs"),
                "the ground columns are x,y: give their CRS (e.g. EPSG:32633)");
  const int id = find_column(t.columns, {"id", "name", "gcp", "label"});
  const int sigma = find_column(t.columns, {"sigma", "sigma_px", "std"});
  const int check = find_column(t.columns, {"check", "is_check", "checkpoint"});

  RawGcpFile out;
  out.srs = options.srs;
  out.convention = PixelConvention::Corner;
  for (const TextTable::Row& r : t.rows) {
    auto num = [&](int c) {
      return table_number(r.fields[static_cast<std::size_t>(c)], path, r.line,
                          t.columns[static_cast<std::size_t>(c)]);
    };
    RawGcp g;
    g.location = ErrorLocation(path, r.line);
    g.col = num(col);
    g.row = num(row);
    g.x = num(x);
    g.y = num(y);
    if (z >= 0 && !r.fields[static_cast<std::size_t>(z)].empty()) g.z = num(z);
    if (id >= 0) g.id = r.fields[static_cast<std::size_t>(id)];
    if (sigma >= 0) {
      g.sigma_px = num(sigma);
      if (!(g.sigma_px > 0.0))
        throw Error(ErrorKind::InvalidContent,
                    g.location.with_column(t.columns[static_cast<std::size_t>(sigma)]),
                    "expected a positive sigma in pixels");
    }
    if (check >= 0 && !parse_flag(r.fields[static_cast<std::size_t>(check)], g.check))
      throw Error(ErrorKind::InvalidContent,
                  g.location.with_column(t.columns[static_cast<std::size_t>(check)]),
                  "expected 0/1, true/false or yes/no, found '" +
                      r.fields[static_cast<std::size_t>(check)] + "'");
    if (g.id.empty()) g.id = "line " + std::to_string(r.line);
    out.points.push_back(std::move(g));
  }
  return out;
}

// QGIS georeferencer: "#CRS: <WKT>" then mapX,mapY,sourceX,sourceY,enable,...
// sourceY is the negated pixel row (QGIS draws the image with y up); pixel
// coordinates are corner based. No heights: they come from --dem.
RawGcpFile read_qgis_points(const std::string& path, const GcpReadOptions& options) {
  const TextTable t = read_text_table(read_text_file(path), path);
  const int mx = find_column(t.columns, {"mapx"});
  const int my = find_column(t.columns, {"mapy"});
  const int sx = find_column(t.columns, {"sourcex", "pixelx"});
  const int sy = find_column(t.columns, {"sourcey", "pixely"});
  const int enable = find_column(t.columns, {"enable"});
  if (mx < 0 || my < 0 || sx < 0 || sy < 0)
    throw Error(ErrorKind::InvalidContent, path,
                "not a QGIS georeferencer .points file: the header needs "
                "mapX,mapY,sourceX,sourceY");
  RawGcpFile out;
  out.convention = PixelConvention::Corner;
  out.srs = options.srs;
  for (const std::string& c : t.comments)
    if (out.srs.empty() && c.rfind("#CRS:", 0) == 0) out.srs = unquoted_field(c.substr(5));
  if (out.srs.empty())
    throw Error(ErrorKind::Usage, ErrorLocation(path).with_remedy("GcpReadOptions.srs"),
                "the file has no '#CRS:' line: give the CRS of mapX,mapY");
  for (const TextTable::Row& r : t.rows) {
    auto num = [&](int c) {
      return table_number(r.fields[static_cast<std::size_t>(c)], path, r.line,
                          t.columns[static_cast<std::size_t>(c)]);
    };
    if (enable >= 0 && num(enable) == 0.0) continue;
    RawGcp g;
    g.location = ErrorLocation(path, r.line);
    g.id = "line " + std::to_string(r.line);
    g.x = num(mx);
    g.y = num(my);
    g.col = num(sx);
    g.row = -num(sy);
    out.points.push_back(std::move(g));
  }
  return out;
}

}  // namespace rfm::detail
