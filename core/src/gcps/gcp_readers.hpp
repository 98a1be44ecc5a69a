// Internal: the GCP readers return raw records (the file's own pixel
// convention and CRS); gcp_io.cpp converts them to the fit's conventions.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "rfm/gcps/gcp_io.hpp"
#include "rfm/util/error.hpp"

namespace rfm::detail {

struct RawGcp {
  double col = 0.0, row = 0.0;  ///< in the file's pixel convention
  double x = 0.0, y = 0.0;      ///< lon/lat or easting/northing in `srs`
  std::optional<double> z;      ///< height in `srs` (ellipsoidal for WGS84)
  std::string id;
  double sigma_px = 1.0;
  bool check = false;
  ErrorLocation location;  ///< file and line, feature or GCP number
};

struct RawGcpFile {
  std::vector<RawGcp> points;
  /// CRS of x, y, z; empty: WGS84 lon/lat, ellipsoidal heights (EPSG:4979).
  std::string srs;
  PixelConvention convention = PixelConvention::Corner;
};

/// A delimited text table: the header's column names (lower case, trimmed)
/// and each data row with its line number. Lines starting with '#' and empty
/// lines are skipped; `comments` receives them.
struct TextTable {
  std::vector<std::string> columns;
  struct Row {
    int line = 0;
    std::vector<std::string> fields;
  };
  std::vector<Row> rows;
  std::vector<std::string> comments;
};
TextTable read_text_table(const std::string& text, const std::string& path);

RawGcpFile read_csv_gcps(const std::string& path, const GcpReadOptions& options);
RawGcpFile read_qgis_points(const std::string& path, const GcpReadOptions& options);
RawGcpFile read_geojson_gcps(const std::string& path, const GcpReadOptions& options);
RawGcpFile read_gdal_gcps(const std::string& path, const GcpReadOptions& options);

/// A number in a table cell, or rfm::Error (invalid content) naming file,
/// line and column.
double table_number(const std::string& text, const std::string& path, int line,
                    const std::string& column);

}  // namespace rfm::detail
