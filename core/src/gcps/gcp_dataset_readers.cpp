// GCPs from orthority's GeoJSON (a FeatureCollection of Points with
// properties "ji" = [column, row] centre based, geometry in EPSG:4979: lon,
// lat, ellipsoidal height) and from the GCP list of a GDAL dataset (its GCP
// CRS; pixel/line corner based, GDAL's convention).

#include <mutex>
#include <new>
#include <nlohmann/json.hpp>

#include "gcps/gcp_readers.hpp"
#include "rfm/util/atomic_file.hpp"
#include "rfm/util/error.hpp"
#include "util/gdal_handles.hpp"
#include "util/json_document.hpp"
#include "util/open_failure.hpp"
#include "util/vsi_input.hpp"

namespace rfm::detail {

namespace {

RawGcpFile read_geojson_features(const std::string& path, const GcpReadOptions& options) {
  using nlohmann::json;
  json doc = parse_json_text(read_text_file(path), path, "a GeoJSON FeatureCollection");
  if (!doc.is_object() || !doc.contains("features") || !doc["features"].is_array())
    throw Error(ErrorKind::InvalidContent, path,
                "expected a GeoJSON FeatureCollection with a \"features\" array");
  RawGcpFile out;
  out.convention = PixelConvention::Center;  // orthority: (0,0) = centre of the first pixel
  out.srs = options.srs;
  std::size_t i = 0;
  for (const json& f : doc["features"]) {
    const ErrorLocation where = ErrorLocation(path).with_item("feature " + std::to_string(i++));
    auto fail = [&](const std::string& key, const std::string& what) {
      throw Error(ErrorKind::InvalidContent, where.with_key(key), what);
    };
    if (!f.is_object() || !f.contains("properties") || !f["properties"].is_object())
      fail("properties", "expected an object with \"ji\": [column, row]");
    const json& p = f["properties"];
    if (!p.contains("ji") || !p["ji"].is_array() || p["ji"].size() != 2 ||
        !p["ji"][0].is_number() || !p["ji"][1].is_number())
      fail("properties.ji", "expected [column, row], two numbers (pixel centre convention)");
    if (!f.contains("geometry") || !f["geometry"].is_object() ||
        !f["geometry"].contains("coordinates") || !f["geometry"]["coordinates"].is_array())
      fail("geometry", "expected a Point geometry with coordinates [lon, lat, height]");
    const json& c = f["geometry"]["coordinates"];
    if (c.size() < 2 || c.size() > 3)
      fail("geometry.coordinates", "expected [lon, lat] or [lon, lat, height]");
    for (const json& v : c)
      if (!v.is_number()) fail("geometry.coordinates", "expected numbers, found " + v.dump());
    RawGcp g;
    g.location = where;
    g.col = p["ji"][0].get<double>();
    g.row = p["ji"][1].get<double>();
    g.x = c[0].get<double>();
    g.y = c[1].get<double>();
    if (c.size() == 3) g.z = c[2].get<double>();
    if (p.contains("id") && p["id"].is_string()) g.id = p["id"].get<std::string>();
    if (p.contains("id") && p["id"].is_number()) g.id = p["id"].dump();
    if (g.id.empty()) g.id = "feature " + std::to_string(i - 1);
    out.points.push_back(std::move(g));
  }
  return out;
}

}  // namespace

RawGcpFile read_geojson_gcps(const std::string& path, const GcpReadOptions& options) {
  try {
    return read_geojson_features(path, options);
  } catch (const nlohmann::json::exception& e) {
    // Every access is checked first; a value nlohmann still refuses (e.g.
    // text that is not UTF-8) is bad content, not an internal error.
    throw Error(ErrorKind::InvalidContent, path,
                std::string("unexpected JSON content in the GeoJSON GCPs: ") + e.what());
  } catch (const std::bad_alloc&) {
    throw Error(ErrorKind::Io, path, "out of memory while reading the GeoJSON GCPs");
  }
}

// The dataset at `path`, or null; GDAL's own complaints stay quiet because
// the callers say what was expected.
GDALDatasetUniquePtr open_dataset_quietly(const std::string& path) {
  static std::once_flag once;
  std::call_once(once, [] { GDALAllRegister(); });
  CPLErrorHandlerPusher quiet(CPLQuietErrorHandler);
  return own_dataset(GDALOpen(path.c_str(), GA_ReadOnly));
}

RawGcpFile read_gdal_gcps(const std::string& path, const GcpReadOptions& options) {
  const GDALDatasetUniquePtr ds = open_dataset_quietly(path);
  if (!ds)
    throw Error(is_input_file(path) ? ErrorKind::NotAModel : ErrorKind::Io, path,
                "cannot open it: not a CSV (.csv), QGIS (.points), GeoJSON (.geojson) "
                "file, nor a dataset GDAL can read");
  RawGcpFile out;
  out.convention = PixelConvention::Corner;
  const int n = ds->GetGCPCount();
  const GDAL_GCP* gcps = ds->GetGCPs();
  const char* wkt = ds->GetGCPProjection();
  out.srs = options.srs.empty() && wkt ? wkt : options.srs;
  bool all_zero = true;
  for (int i = 0; i < n; ++i) all_zero = all_zero && gcps[i].dfGCPZ == 0.0;
  for (int i = 0; i < n; ++i) {
    RawGcp g;
    g.location = ErrorLocation(path).with_item("GCP " + std::to_string(i));
    g.id = gcps[i].pszId && *gcps[i].pszId ? gcps[i].pszId : std::to_string(i);
    g.col = gcps[i].dfGCPPixel;
    g.row = gcps[i].dfGCPLine;
    g.x = gcps[i].dfGCPX;
    g.y = gcps[i].dfGCPY;
    if (!all_zero) g.z = gcps[i].dfGCPZ;
    out.points.push_back(std::move(g));
  }
  if (n == 0) throw Error(ErrorKind::NotAModel, path, "the dataset has no GCPs");
  if (out.srs.empty())
    throw Error(ErrorKind::Usage, ErrorLocation(path).with_remedy("GcpReadOptions.srs"),
                "the dataset's GCPs have no CRS: give one");
  return out;
}

}  // namespace rfm::detail

namespace rfm {

ImageBox image_box_of_image(const std::string& path) {
  const GDALDatasetUniquePtr ds = detail::open_dataset_quietly(path);
  if (!ds) throw Error(detail::open_failure_kind(path), path, "GDAL cannot open the image");
  return ImageBox{0.0, static_cast<double>(ds->GetRasterXSize()), 0.0,
                  static_cast<double>(ds->GetRasterYSize())};
}

}  // namespace rfm
