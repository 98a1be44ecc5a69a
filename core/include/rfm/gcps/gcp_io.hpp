// Ground control points from the files users have: CSV with a header, QGIS
// georeferencer .points, orthority GeoJSON, and the GCP list of any GDAL
// dataset. Every reader returns points in the fit's conventions (fit_point.hpp):
// GDAL pixel coordinates ((0,0) = top-left corner), WGS84 lon/lat degrees,
// heights in metres above the WGS84 ellipsoid (docs/gcps.md).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "rfm/model/fit_point.hpp"
#include "rfm/model/rfm_model.hpp"
#include "rfm/terrain/dem.hpp"
#include "rfm/util/error.hpp"

namespace rfm {

/// Where (0,0) is in a file's pixel coordinates.
enum class PixelConvention {
  Corner,  ///< top-left corner of the first pixel (GDAL, QGIS)
  Center,  ///< centre of the first pixel (orthority, RPC00B)
};
/// Parses "corner" or "center" ("centre"); throws rfm::Error (usage, option
/// GcpReadOptions.pixel_convention) otherwise.
PixelConvention pixel_convention_from_string(const std::string& s);

struct Gcp {
  FitPoint point;
  bool check = false;      ///< a check point (not used for the solution)
  ErrorLocation location;  ///< file and line (or "GCP N") for messages
};
using Gcps = std::vector<Gcp>;

struct GcpReadOptions {
  /// CRS of the ground coordinates (CSV x,y,z; QGIS .points without a CRS
  /// line; overrides a GDAL dataset's GCP CRS). Anything PROJ accepts.
  std::string srs;
  /// Heights for points that have none (QGIS .points, CSV without a height
  /// column, GDAL GCPs whose Z are all 0): sampled from this DEM (ellipsoidal;
  /// rfm::Dem converts a vertical datum with PROJ).
  std::string dem_path;
  DemOptions dem;
  /// Overrides the convention of the format (CSV, GDAL, QGIS: corner;
  /// orthority GeoJSON: center).
  std::optional<PixelConvention> pixel_convention;
  /// Points outside this image box (GDAL convention) are an error unless
  /// allow_outside.
  std::optional<ImageBox> image_box;
  bool allow_outside = false;
};

/// The format a GCP file is read as: by extension (.csv/.txt, .points,
/// .geojson), anything else as a GDAL dataset with GCPs.
enum class GcpFormat { Csv, QgisPoints, GeoJson, GdalDataset };
const char* to_string(GcpFormat f);
GcpFormat gcp_format_for(const std::string& path);

/// Reads the GCPs of PATH. Throws rfm::Error naming the file, line and column
/// for missing columns, non-numbers, duplicate ids, points outside the image
/// (ErrorKind::InvalidContent), unknown CRSs (ErrorKind::Unsupported), and
/// missing CRSs or heights (ErrorKind::Usage, the option field that would
/// give them, e.g. GcpReadOptions.srs). A file in no GCP format is
/// ErrorKind::NotAModel.
Gcps read_gcps(const std::string& path, const GcpReadOptions& options = {});

/// The pixel box of the image GCPs were measured in: (0,0) to (width,
/// height) in GDAL's convention, for GcpReadOptions::image_box. Throws
/// rfm::Error naming the path when GDAL cannot open it.
ImageBox image_box_of_image(const std::string& path);

/// Splits into control points (check == false) and check points.
void split_gcps(const Gcps& gcps, FitPoints& control, FitPoints& check);

/// Marks a share of the control points as check points, spread over the
/// points by a fixed-seed shuffle (the same file gives the same split).
/// Throws rfm::Error (usage, option check_fraction) unless 0 <= fraction < 1.
void withhold_check_points(Gcps& gcps, double fraction, unsigned seed = 1);

}  // namespace rfm
