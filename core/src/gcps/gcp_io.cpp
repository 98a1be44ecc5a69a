// GCP files: the format by name, then one conversion to the fit's
// conventions: pixel convention, CRS (PROJ through OGR) to WGS84 lon/lat and
// ellipsoidal height, heights from a DEM, and the checks of docs/gcps.md.
#include "rfm/gcps/gcp_io.hpp"

#include <cpl_error.h>
#include <ogr_spatialref.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numeric>
#include <random>

#include "gcps/gcp_readers.hpp"
#include "rfm/util/error.hpp"
#include "rfm/util/number_text.hpp"
#include "rfm/util/text.hpp"
#include "util/vsi_input.hpp"

namespace rfm {
namespace {

// PROJ's message, without the WKT it may quote at length.
std::string brief(const std::string& msg) {
  if (msg.empty()) return "";
  return ": " + (msg.size() > 120 ? msg.substr(0, 120) + "..." : msg);
}

// Converts x, y, z in `srs` to lon, lat, ellipsoidal height (EPSG:4979).
class ToWgs84 {
 public:
  /// `where`: the file, with the option that gave the CRS when it did.
  ToWgs84(const std::string& srs, const ErrorLocation& where) {
    OGRErr err = OGRERR_NONE;
    {
      CPLErrorHandlerPusher quiet(CPLQuietErrorHandler);
      err = source_.SetFromUserInput(srs.c_str());
    }
    if (err != OGRERR_NONE)
      throw Error(ErrorKind::Unsupported, where,
                  "PROJ does not know the CRS '" + srs.substr(0, 80) +
                      "' (expected e.g. EPSG:32633, a WKT or a PROJ string)");
    source_.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    target_.importFromEPSG(4979);
    target_.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    // Heights in a vertical datum must really be converted: no "ballpark"
    // (zero geoid) transformation when the CRS has a vertical part.
    const bool vertical = source_.IsCompound() || source_.IsVertical();
    OGRCoordinateTransformationOptions options;
    if (vertical) options.SetBallparkAllowed(false);
    CPLErrorReset();
    {
      CPLErrorHandlerPusher quiet(CPLQuietErrorHandler);
      transform_.reset(OGRCreateCoordinateTransformation(&source_, &target_, options));
    }
    if (!transform_)
      throw Error(ErrorKind::Unsupported, where,
                  "PROJ cannot transform from the CRS '" + srs.substr(0, 80) + "' to WGS84 " +
                      "with ellipsoidal heights (EPSG:4979)" +
                      (vertical ? " without ignoring the geoid (is the geoid grid "
                                  "installed? projsync --file <grid>, or PROJ_NETWORK=ON)"
                                : "") +
                      brief(CPLGetLastErrorMsg()));
  }
  bool transform(double& x, double& y, double& z) const {
    return transform_->Transform(1, &x, &y, &z) == TRUE && std::isfinite(x) && std::isfinite(y);
  }

 private:
  OGRSpatialReference source_, target_;
  std::unique_ptr<OGRCoordinateTransformation> transform_;
};

}  // namespace

PixelConvention pixel_convention_from_string(const std::string& s) {
  if (s == "corner") return PixelConvention::Corner;
  if (s == "center" || s == "centre") return PixelConvention::Center;
  throw Error(ErrorKind::Usage, ErrorLocation().with_option("GcpReadOptions.pixel_convention"),
              "expected 'corner' (GDAL, (0,0) = top-left corner) or 'center' "
              "((0,0) = centre of the first pixel), found '" +
                  s + "'");
}

const char* to_string(GcpFormat f) {
  switch (f) {
    case GcpFormat::Csv:
      return "CSV";
    case GcpFormat::QgisPoints:
      return "QGIS .points";
    case GcpFormat::GeoJson:
      return "GeoJSON";
    case GcpFormat::GdalDataset:
      return "GDAL dataset";
  }
  return "?";
}

GcpFormat gcp_format_for(const std::string& path) {
  // By the last path component: "/vsizip/g.zip/gcps.csv" is a CSV,
  // "/vsigzip/gcps.csv.gz" too.
  const std::string name = detail::format_file_name(path);
  if (iends_with(name, ".csv") || iends_with(name, ".txt")) return GcpFormat::Csv;
  if (iends_with(name, ".points")) return GcpFormat::QgisPoints;
  if (iends_with(name, ".geojson") || iends_with(name, ".json")) return GcpFormat::GeoJson;
  return GcpFormat::GdalDataset;
}

Gcps read_gcps(const std::string& path, const GcpReadOptions& options) {
  detail::RawGcpFile raw;
  switch (gcp_format_for(path)) {
    case GcpFormat::Csv:
      raw = detail::read_csv_gcps(path, options);
      break;
    case GcpFormat::QgisPoints:
      raw = detail::read_qgis_points(path, options);
      break;
    case GcpFormat::GeoJson:
      raw = detail::read_geojson_gcps(path, options);
      break;
    case GcpFormat::GdalDataset:
      raw = detail::read_gdal_gcps(path, options);
      break;
  }
  if (raw.points.empty()) throw Error(ErrorKind::InvalidContent, path, "no GCPs in the file");
  const PixelConvention convention = options.pixel_convention.value_or(raw.convention);
  const double shift = convention == PixelConvention::Center ? 0.5 : 0.0;

  std::unique_ptr<ToWgs84> to_wgs84;
  if (!raw.srs.empty())
    to_wgs84 = std::make_unique<ToWgs84>(
        raw.srs, options.srs.empty() ? ErrorLocation(path)
                                     : ErrorLocation(path).with_option("GcpReadOptions.srs"));
  std::unique_ptr<Dem> dem;
  const bool need_heights =
      std::any_of(raw.points.begin(), raw.points.end(), [](const auto& g) { return !g.z; });
  if (need_heights) {
    if (options.dem_path.empty())
      throw Error(
          ErrorKind::Usage, ErrorLocation(path).with_remedy("GcpReadOptions.dem_path"),
          std::string("the GCPs have no heights (") + to_string(gcp_format_for(path)) +
              (gcp_format_for(path) == GcpFormat::Csv ? ": no h column or an empty cell" : "") +
              "): give a DEM for ellipsoidal heights");
    dem = std::make_unique<Dem>(options.dem_path, options.dem);
  }

  Gcps out;
  std::map<std::string, ErrorLocation> seen;  // id -> location
  for (const detail::RawGcp& r : raw.points) {
    Gcp g;
    g.location = r.location;
    g.check = r.check;
    FitPoint& p = g.point;
    p.id = r.id;
    p.sigma_px = r.sigma_px;
    p.col = r.col + shift;
    p.row = r.row + shift;
    double x = r.x, y = r.y, z = r.z.value_or(0.0);
    if (to_wgs84 && !to_wgs84->transform(x, y, z))
      throw Error(ErrorKind::InvalidContent, r.location,
                  "PROJ cannot transform (" + format_double(r.x) + ", " + format_double(r.y) +
                      ") from the GCP CRS to WGS84");
    if (!to_wgs84 && (std::fabs(y) > 90.0 || std::fabs(x) > 360.0))
      throw Error(ErrorKind::InvalidContent, r.location.with_remedy("GcpReadOptions.srs"),
                  "lon " + format_double(x) + ", lat " + format_double(y) +
                      " are not WGS84 degrees; for projected x,y give their CRS");
    p.lon = x;
    p.lat = y;
    p.height = z;
    if (!r.z) {
      const DemSample s = dem->sample(p.lon, p.lat);
      if (!s.ok())
        throw Error(ErrorKind::InvalidContent, r.location,
                    std::string("no height from the DEM ") + options.dem_path + " at (" +
                        format_double(p.lon) + ", " + format_double(p.lat) +
                        "): " + to_string(s.status));
      p.height = s.height;
    }
    if (!std::isfinite(p.height))
      throw Error(ErrorKind::InvalidContent, r.location, "the height is not a finite number");
    if (!r.id.empty()) {
      const auto [it, inserted] = seen.emplace(r.id, r.location);
      if (!inserted)
        throw Error(ErrorKind::InvalidContent, r.location,
                    "duplicate id '" + r.id + "' (first at " + it->second.text() + ")");
    }
    if (options.image_box && !options.allow_outside) {
      const ImageBox& b = *options.image_box;
      if (p.col < b.min_col || p.col > b.max_col || p.row < b.min_row || p.row > b.max_row)
        throw Error(
            ErrorKind::InvalidContent, r.location.with_remedy("GcpReadOptions.allow_outside"),
            "GCP '" + r.id + "' at pixel (" + format_double(p.col) + ", " + format_double(p.row) +
                ") is outside the image (columns " + format_double(b.min_col) + ".." +
                format_double(b.max_col) + ", rows " + format_double(b.min_row) + ".." +
                format_double(b.max_row) + "); check the pixel convention or allow points outside");
    }
    out.push_back(std::move(g));
  }
  return out;
}

void split_gcps(const Gcps& gcps, FitPoints& control, FitPoints& check) {
  control.clear();
  check.clear();
  for (const Gcp& g : gcps) (g.check ? check : control).push_back(g.point);
}

void withhold_check_points(Gcps& gcps, double fraction, unsigned seed) {
  if (!(fraction >= 0.0 && fraction < 1.0))
    throw Error(ErrorKind::Usage, ErrorLocation().with_option("check_fraction"),
                "expected a fraction in [0, 1), found " + format_double(fraction));
  std::vector<std::size_t> control;
  for (std::size_t i = 0; i < gcps.size(); ++i)
    if (!gcps[i].check) control.push_back(i);
  const auto k =
      static_cast<std::size_t>(std::lround(fraction * static_cast<double>(control.size())));
  std::mt19937 rng(seed);
  std::shuffle(control.begin(), control.end(), rng);
  for (std::size_t i = 0; i < k; ++i) gcps[control[i]].check = true;
}

}  // namespace rfm
