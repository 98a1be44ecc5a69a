// rfm ortho's logic: model, heights, footprint, grid, warp, atomic output.
#include "rfm/gdal/orthorectify.hpp"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_string.h>
#include <fcntl.h>
#include <gdal_alg.h>
#include <gdalwarper.h>
#include <ogr_spatialref.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>

#include "gdal/gdal_rpc_warp.hpp"
#include "gdal/warp_kernel_scale.hpp"
#include "gdal/warp_settings.hpp"
#include "rfm/formats/model_io.hpp"
#include "rfm/gdal/gdal_rfm_transformer.hpp"
#include "rfm/gdal/wgs84_wkt.hpp"
#include "rfm/util/atomic_file.hpp"
#include "rfm/util/distinct_files.hpp"
#include "rfm/util/error.hpp"
#include "rfm/util/temporary_files.hpp"
#include "util/gdal_handles.hpp"
#include "util/open_failure.hpp"

namespace fs = std::filesystem;

namespace rfm {

namespace {

std::string last_gdal_error() {
  const char* m = CPLGetLastErrorMsg();
  return (m && *m) ? m : "no message from GDAL";
}

// A CRS from user input (EPSG code, WKT, PROJ string), x = east/longitude.
OGRSpatialReference make_srs(const std::string& text, const ErrorLocation& where) {
  OGRSpatialReference s;
  if (s.SetFromUserInput(text.c_str()) != OGRERR_NONE)
    throw Error(ErrorKind::Unsupported, where, "GDAL does not understand the CRS '" + text + "'");
  s.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  return s;
}

std::string wkt_of(const OGRSpatialReference& s) {
  char* w = nullptr;
  s.exportToWkt(&w);
  const detail::CplCharPtr owned(w);
  return w ? std::string(w) : std::string();
}

using CoordinateTransformationPtr = std::unique_ptr<OGRCoordinateTransformation>;

GDALResampleAlg resample_alg(const std::string& name) {
  static const std::pair<const char*, GDALResampleAlg> kAlgs[] = {{"near", GRA_NearestNeighbour},
                                                                  {"nearest", GRA_NearestNeighbour},
                                                                  {"bilinear", GRA_Bilinear},
                                                                  {"cubic", GRA_Cubic},
                                                                  {"cubicspline", GRA_CubicSpline},
                                                                  {"lanczos", GRA_Lanczos},
                                                                  {"average", GRA_Average},
                                                                  {"rms", GRA_RMS},
                                                                  {"mode", GRA_Mode},
                                                                  {"max", GRA_Max},
                                                                  {"min", GRA_Min},
                                                                  {"med", GRA_Med},
                                                                  {"q1", GRA_Q1},
                                                                  {"q3", GRA_Q3},
                                                                  {"sum", GRA_Sum}};
  for (const auto& [n, a] : kAlgs)
    if (EQUAL(n, name.c_str())) return a;
  throw Error(ErrorKind::Usage, ErrorLocation().with_option("OrthoOptions.resampling"),
              "unknown resampling '" + name +
                  "'; expected near, bilinear, cubic, cubicspline, lanczos, average, rms, "
                  "mode, max, min, med, q1, q3 or sum");
}

// A temporary path next to `target` with the same extension.
std::string temporary_path(const std::string& target) {
  const fs::path p(target);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  return (dir / ("." + p.stem().string() + ".rfm-tmp-" + std::to_string(::getpid()) +
                 p.extension().string()))
      .string();
}

// Removes the temporary output (and its GDAL side files) unless released.
class TemporaryOutput {
 public:
  /// `all_files`: the output may have side files (.hdr, .aux.xml, world
  /// files): they are deleted and renamed with it, through GDAL.
  explicit TemporaryOutput(std::string path, bool all_files = false)
      : path_(std::move(path)), all_files_(all_files) {}
  ~TemporaryOutput() {
    if (path_.empty()) return;
    std::error_code ec;
    if (all_files_ && fs::exists(path_, ec)) {
      const CPLErrorHandlerPusher quiet(CPLQuietErrorHandler);
      GDALDeleteDataset(nullptr, path_.c_str());
    }
    fs::remove(path_, ec);
    fs::remove(path_ + ".aux.xml", ec);
  }
  const std::string& path() const { return path_; }
  void commit(const std::string& target) {
    std::error_code ec;
    if (all_files_) {
      if (GDALRenameDataset(nullptr, target.c_str(), path_.c_str()) != CE_None)
        throw Error(ErrorKind::Io, target,
                    "cannot rename the temporary output into place: " + last_gdal_error());
      path_.clear();
      return;
    }
    fs::rename(path_, target, ec);
    if (ec)
      throw Error(ErrorKind::Io, target,
                  "cannot rename the temporary output into place: " + ec.message());
    fs::remove(path_ + ".aux.xml", ec);
    path_.clear();
  }

 private:
  std::string path_;
  bool all_files_ = false;
};

// Local paths become absolute (a warped VRT must find its sources from
// anywhere); GDAL virtual file system paths (/vsizip/, /vsicurl/...) and
// connection strings (NITF_IM:0:x.ntf) are left exactly as given.
std::string absolute(const std::string& path) {
  if (path.rfind("/vsi", 0) == 0 || path.find(':') != std::string::npos) return path;
  return fs::absolute(path).lexically_normal().string();
}

}  // namespace

void* create_ortho_transformer(const RfmTransformer& transformer, const std::string& target_wkt,
                               const std::array<double, 6>& geotransform, double max_error,
                               int knot_spacing, GDALTransformerFunc* function,
                               bool terrain_approx) {
  gdal::register_deserializers();
  // GDAL's GenImgProjTransformer with an identity source geotransform, then
  // the RFM put in place of it: GDAL's serialized form nests any source
  // transformer as <Src...>, which is also how the warped VRT stores it.
  const std::string src_wkt = gdal::wgs84_wkt();
  double identity[6] = {0, 1, 0, 0, 0, 1};
  double gt[6];
  std::copy(geotransform.begin(), geotransform.end(), gt);
  CPLXMLTreeCloser tree(nullptr);
  {
    const detail::GenImgProjTransformerPtr genimg(
        GDALCreateGenImgProjTransformer3(src_wkt.c_str(), identity, target_wkt.c_str(), gt));
    if (!genimg)
      throw Error(ErrorKind::Unsupported, {},
                  "GDAL: cannot create the GenImgProj transformer: " + last_gdal_error());
    tree.reset(GDALSerializeTransformer(GDALGenImgProjTransform, genimg.get()));
  }
  if (!tree)
    throw Error(ErrorKind::Unsupported, {}, "GDAL: cannot serialize the GenImgProj transformer");
  for (const char* name : {"SrcGeoTransform", "SrcInvGeoTransform"})
    if (CPLXMLNode* n = CPLGetXMLNode(tree.get(), name)) {
      CPLRemoveXMLChild(tree.get(), n);
      const CPLXMLTreeCloser removed(n);
    }
  CPLXMLNode* src = CPLCreateXMLNode(nullptr, CXT_Element,
                                     (std::string("Src") + gdal::kTransformerElement).c_str());
  CPLAddXMLChild(src, gdal::serialize(transformer));
  // The source goes first, as GDAL writes it.
  src->psNext = tree->psChild;
  tree->psChild = src;
  GDALTransformerFunc func = nullptr;
  void* arg = nullptr;
  const CPLErr err = GDALDeserializeTransformer(tree.get(), &func, &arg);
  tree.reset();
  if (err != CE_None || !arg)
    throw Error(ErrorKind::Unsupported, {},
                "GDAL: cannot build GenImgProj with the RFM source: " + last_gdal_error());
  if (max_error > 0.0) {
    gdal::ApproxOptions o;
    o.max_error = max_error;
    o.knot_spacing = knot_spacing;
    o.terrain =
        terrain_approx && transformer.dem() != nullptr;  // nothing to gain at a constant height
    arg = gdal::create_approx_transformer(func, arg, o);
    func = gdal::approx_transform;
  }
  *function = func;
  return arg;
}

namespace {

// -of VRT (GDAL's driver names are case-insensitive): a warped VRT.
bool is_vrt(const OrthoOptions& opt) {
  return EQUAL(opt.format.c_str(), "VRT");
}

// Option checks that need no file: they fail before anything is opened.
void check_options(const OrthoOptions& opt) {
  if (!is_vrt(opt)) gdal::output_driver(opt.format);
  if (!opt.output_type.empty()) gdal::data_type_named(opt.output_type);
  if (opt.size && opt.resolution)
    throw Error(ErrorKind::Usage, ErrorLocation().with_option("OrthoOptions.size"),
                "give the output size or the resolution, not both (-ts or -tr)");
  if (opt.size &&
      ((*opt.size)[0] < 0 || (*opt.size)[1] < 0 || ((*opt.size)[0] == 0 && (*opt.size)[1] == 0)))
    throw Error(ErrorKind::Usage, ErrorLocation().with_option("OrthoOptions.size"),
                "expected a width and a height >= 0, not both 0");
  if (opt.target_aligned && !opt.resolution)
    throw Error(ErrorKind::Usage, ErrorLocation().with_option("OrthoOptions.target_aligned"),
                "aligning the extent to the pixel size needs the resolution (-tap needs -tr)");
  if (opt.warp_memory != 0.0) gdal::warp_memory_bytes(opt.warp_memory);
  require_distinct_files({{opt.image_path, "the image"},
                          {opt.model_path, "the model"},
                          {opt.heights.dem_path, "the DEM"}},
                         {{opt.output_path, "the output"}});
  if (fs::exists(opt.output_path) && !opt.overwrite)
    throw Error(ErrorKind::Io, ErrorLocation(opt.output_path).with_remedy("overwrite"),
                "the output exists; refusing to replace it");
  if (!(opt.max_error >= 0.0))
    throw Error(ErrorKind::Usage, ErrorLocation().with_option("OrthoOptions.max_error"),
                "the error threshold must be >= 0");
}

// The image to warp, open for reading, with what the warp needs of it.
class SourceImage {
 public:
  explicit SourceImage(const std::string& path) {
    CPLErrorReset();
    ds_ = detail::own_dataset(GDALOpen(absolute(path).c_str(), GA_ReadOnly));
    if (!ds_)
      throw Error(detail::open_failure_kind(absolute(path)), path,
                  "GDAL cannot open the image: " + last_gdal_error());
    width = ds_->GetRasterXSize();
    height = ds_->GetRasterYSize();
    bands = ds_->GetRasterCount();
    if (bands < 1) throw Error(ErrorKind::InvalidContent, path, "the image has no raster band");
    GDALRasterBandH first = GDALGetRasterBand(handle(), 1);
    int has = 0;
    nodata = GDALGetRasterNoDataValue(first, &has);
    has_nodata = has != 0;
    type = GDALGetRasterDataType(first);
    for (int b = 1; b <= bands; ++b) {
      int band_has = 0;
      const double v = GDALGetRasterNoDataValue(GDALGetRasterBand(handle(), b), &band_has);
      band_nodata.push_back(band_has ? v : nodata);
    }
  }
  GDALDatasetH handle() const { return detail::handle_of(ds_); }

  int width = 0, height = 0, bands = 0;
  bool has_nodata = false;
  double nodata = 0.0;
  /// Each band's nodata (band 1's where a band has none).
  std::vector<double> band_nodata;
  GDALDataType type = GDT_Unknown;

 private:
  GDALDatasetUniquePtr ds_;
};

// The model file given, else the RPC GDAL finds for the image.
RfmModel resolve_model(const OrthoOptions& opt) {
  if (!opt.model_path.empty()) return read_model(opt.model_path);
  try {
    return read_model(opt.image_path, ModelFormat::GdalDataset);
  } catch (const Error& e) {
    // The image is the input here, not a candidate model: an image without
    // RPC needs the model option, whatever read_model called it.
    const bool about_the_image = e.location().text() == opt.image_path;
    throw Error(ErrorKind::InvalidContent,
                ErrorLocation(opt.image_path).with_remedy("OrthoOptions.model_path"),
                "no RPC found for the image: " + (about_the_image ? e.message() : e.what()));
  }
}

RfmTransformer make_rfm_transformer(const RfmModel& model, const HeightSource& heights) {
  RfmTransformerOptions topt;
  topt.heights = heights;
  if (!topt.heights.dem_path.empty()) topt.heights.dem_path = absolute(topt.heights.dem_path);
  return RfmTransformer(model, topt);
}

// The output CRS and the transformations between it and lon/lat.
struct TargetCrs {
  OGRSpatialReference srs, wgs84;
  std::string wkt;
  CoordinateTransformationPtr to_target, to_lonlat;
};

TargetCrs make_target_crs(const std::string& target_srs) {
  TargetCrs crs;
  crs.srs = make_srs(target_srs, ErrorLocation().with_option("OrthoOptions.target_srs"));
  crs.wgs84 = make_srs("EPSG:4326", {});
  crs.wkt = wkt_of(crs.srs);
  crs.to_target.reset(OGRCreateCoordinateTransformation(&crs.wgs84, &crs.srs));
  crs.to_lonlat.reset(OGRCreateCoordinateTransformation(&crs.srs, &crs.wgs84));
  if (!crs.to_target || !crs.to_lonlat)
    throw Error(ErrorKind::Unsupported, ErrorLocation().with_option("OrthoOptions.target_srs"),
                "no transformation between EPSG:4326 and '" + target_srs + "'");
  return crs;
}

// Transforms points in place; false when any of them fails.
bool transform_points(OGRCoordinateTransformation& ct, std::vector<double>& x,
                      std::vector<double>& y, std::vector<int>& ok) {
  ok.assign(x.size(), 0);
  return ct.Transform(static_cast<int>(x.size()), x.data(), y.data(), nullptr, ok.data()) &&
         std::find(ok.begin(), ok.end(), 0) == ok.end();
}

struct Extent {
  double minx = 0, miny = 0, maxx = 0, maxy = 0;
};

// Visits kSideSteps + 1 points along each of the four sides of a rectangle.
constexpr int kSideSteps = 20;

template <typename Visit>
void for_each_border_point(double x0, double y0, double x1, double y1, Visit visit) {
  for (int i = 0; i <= kSideSteps; ++i) {
    const double t = static_cast<double>(i) / kSideSteps;
    const double x = x0 + t * (x1 - x0), y = y0 + t * (y1 - y0);
    visit(x, y0);
    visit(x, y1);
    visit(x0, y);
    visit(x1, y);
  }
}

// Why the line of sight of image point (px, py) meets no DEM height: where it
// crosses a height inside the DEM's range (the model's height offset when
// the DEM has no valid height at all), the DEM has no data, or that point is
// outside it.
Error dem_miss_error(const RfmTransformer& transformer, const RfmModel& model, double px,
                     double py) {
  const Dem& dem = *transformer.dem();
  const double mid = 0.5 * (dem.min_height() + dem.max_height());
  RfmTransformerOptions at_height = transformer.options();
  at_height.heights.dem_path.clear();
  at_height.heights.constant = std::isfinite(mid) ? mid : model.norm.height_off;
  const RfmTransformer constant(model, at_height);
  GroundPoint g;
  const std::string point = "image point (" + std::to_string(px) + ", " + std::to_string(py) + ")";
  if (constant.image_to_ground(px, py, 0.0, g)) {
    const std::string where = CPLSPrintf("lon %.6f, lat %.6f", g.lon, g.lat);
    if (dem.sample(g.lon, g.lat).status == DemStatus::NoData)
      return Error(ErrorKind::Numerical, dem.path(),
                   "the DEM has no data under the image: the line of sight of " + point +
                       " meets no height of it (at " + where +
                       " it has no data; give a DEM with heights there, or a fallback height)");
    return Error(ErrorKind::Numerical, dem.path(),
                 "the DEM does not cover the image footprint: the line of sight of " + point +
                     " passes outside it (near " + where +
                     "; give a DEM that covers the scene, or a fallback height)");
  }
  return Error(ErrorKind::Numerical, dem.path(),
               "the line of sight of " + point +
                   " meets no height of the DEM (give a DEM that covers the scene, or a "
                   "fallback height)");
}

// The image border on the heights (21 points a side), in the output CRS.
Extent image_footprint(const SourceImage& src, const RfmTransformer& transformer,
                       const RfmModel& model, const TargetCrs& crs, const std::string& target_srs) {
  std::vector<double> tx, ty;
  for_each_border_point(0.0, 0.0, 1.0 * src.width, 1.0 * src.height, [&](double px, double py) {
    GroundPoint g;
    if (!transformer.image_to_ground(px, py, 0.0, g)) {
      if (transformer.dem()) throw dem_miss_error(transformer, model, px, py);
      throw Error(ErrorKind::Numerical, model.source_path,
                  "the model cannot map image point (" + std::to_string(px) + ", " +
                      std::to_string(py) + ") to the ground");
    }
    tx.push_back(g.lon);
    ty.push_back(g.lat);
  });
  std::vector<int> ok;
  if (!transform_points(*crs.to_target, tx, ty, ok))
    throw Error(ErrorKind::Numerical, ErrorLocation().with_option("OrthoOptions.target_srs"),
                "the image footprint cannot be transformed to '" + target_srs + "'");
  return {*std::min_element(tx.begin(), tx.end()), *std::min_element(ty.begin(), ty.end()),
          *std::max_element(tx.begin(), tx.end()), *std::max_element(ty.begin(), ty.end())};
}

// The given -tr, else the image's ground sampling at its centre (area
// preserving): the square root of the area one source pixel covers.
std::array<double, 2> output_pixel_size(const OrthoOptions& opt, const SourceImage& src,
                                        const RfmTransformer& transformer, const TargetCrs& crs) {
  if (opt.resolution) {
    const std::array<double, 2> res = *opt.resolution;
    if (!(res[0] > 0) || !(res[1] > 0))
      throw Error(ErrorKind::Usage, ErrorLocation().with_option("OrthoOptions.resolution"),
                  "the resolution must be positive");
    return res;
  }
  const double cx = src.width / 2.0, cy = src.height / 2.0;
  const double c[3][2] = {{cx, cy}, {cx + 1, cy}, {cx, cy + 1}};
  double x[3], y[3];
  int s[3];
  for (int i = 0; i < 3; ++i) {
    GroundPoint g;
    if (!transformer.image_to_ground(c[i][0], c[i][1], 0.0, g)) {
      if (transformer.dem())
        throw Error(ErrorKind::Numerical, transformer.dem()->path(),
                    "the line of sight of the image centre (pixel " + std::to_string(c[i][0]) +
                        ", " + std::to_string(c[i][1]) +
                        ") meets no height of the DEM (no data or outside it), so the output "
                        "resolution cannot be derived: give a fallback height for the holes, "
                        "or the output resolution");
      throw Error(ErrorKind::Numerical, opt.image_path,
                  "the model cannot map the image centre to the ground at the given height; "
                  "give the output resolution");
    }
    x[i] = g.lon;
    y[i] = g.lat;
  }
  crs.to_target->Transform(3, x, y, nullptr, s);
  const double area = std::fabs((x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]));
  const double res = std::sqrt(area);
  if (!(res > 0) || !std::isfinite(res))
    throw Error(ErrorKind::Numerical,
                ErrorLocation(opt.image_path).with_remedy("OrthoOptions.resolution"),
                "cannot derive a pixel size; give one");
  return {res, res};
}

// The given -te (in -te_srs when given: as gdalwarp 3.6, its lower-left and
// upper-right corners transformed), else the footprint.
Extent output_extent(const OrthoOptions& opt, const Extent& footprint, const TargetCrs& crs) {
  if (!opt.extent) return footprint;
  Extent e{(*opt.extent)[0], (*opt.extent)[1], (*opt.extent)[2], (*opt.extent)[3]};
  if (!(e.maxx > e.minx) || !(e.maxy > e.miny))
    throw Error(ErrorKind::Usage, ErrorLocation().with_option("OrthoOptions.extent"),
                "expected xmin ymin xmax ymax with xmin < xmax and ymin < ymax");
  if (opt.extent_srs.empty()) return e;
  const OGRSpatialReference from =
      make_srs(opt.extent_srs, ErrorLocation().with_option("OrthoOptions.extent_srs"));
  const CoordinateTransformationPtr ct(OGRCreateCoordinateTransformation(&from, &crs.srs));
  std::vector<double> x{e.minx, e.maxx}, y{e.miny, e.maxy};
  std::vector<int> ok;
  if (!ct || !transform_points(*ct, x, y, ok))
    throw Error(ErrorKind::Numerical, ErrorLocation().with_option("OrthoOptions.extent_srs"),
                "the extent cannot be transformed from '" + opt.extent_srs + "' to the output CRS");
  const Extent t{x[0], y[0], x[1], y[1]};
  if (!(t.maxx > t.minx) || !(t.maxy > t.miny))
    throw Error(ErrorKind::Numerical, ErrorLocation().with_option("OrthoOptions.extent_srs"),
                "the extent transformed from '" + opt.extent_srs + "' is empty");
  return t;
}

// The output grid: size and geotransform of `area` at pixel size `res`.
OrthoResult output_grid(const OrthoOptions& opt, Extent area, std::array<double, 2> res,
                        const std::string& target_wkt) {
  OrthoResult grid;
  if (opt.size) {
    // As gdalwarp -ts: the extent divided into the pixels; a 0 keeps the
    // pixels square.
    const double w = area.maxx - area.minx, h = area.maxy - area.miny;
    const int nx = (*opt.size)[0], ny = (*opt.size)[1];
    res[0] = nx ? w / nx : h / ny;
    res[1] = ny ? h / ny : res[0];
    if (!nx) res[0] = res[1];
    grid.width = nx ? nx : static_cast<int>(w / res[0] + 0.5);
    grid.height = ny ? ny : static_cast<int>(h / res[1] + 0.5);
    grid.geotransform = {area.minx, res[0], 0.0, area.maxy, 0.0, -res[1]};
    grid.srs_wkt = target_wkt;
    if (grid.width >= 1 && grid.height >= 1) return grid;
  }
  if (opt.target_aligned) {
    // As gdalwarp -tap: the extent snapped outwards to the pixel size.
    area.minx = std::floor(area.minx / res[0]) * res[0];
    area.maxx = std::ceil(area.maxx / res[0]) * res[0];
    area.miny = std::floor(area.miny / res[1]) * res[1];
    area.maxy = std::ceil(area.maxy / res[1]) * res[1];
  }
  const double wd = (area.maxx - area.minx) / res[0], hd = (area.maxy - area.miny) / res[1];
  // As gdalwarp: -te and -tr together give round(extent / resolution).
  const bool rounded = opt.extent || opt.target_aligned;
  grid.width = static_cast<int>(rounded ? std::floor(wd + 0.5) : std::ceil(wd - 1e-9));
  grid.height = static_cast<int>(rounded ? std::floor(hd + 0.5) : std::ceil(hd - 1e-9));
  if (grid.width < 1 || grid.height < 1 || wd > 1e6 || hd > 1e6)
    throw Error(ErrorKind::Usage, ErrorLocation().with_option("OrthoOptions.resolution"),
                "the output grid (extent / resolution) would be " + std::to_string(wd) + " x " +
                    std::to_string(hd) + " pixels");
  grid.geotransform = {area.minx, res[0], 0.0, area.maxy, 0.0, -res[1]};
  grid.srs_wkt = target_wkt;
  return grid;
}

// The output area must meet the model's domain and the image footprint.
void check_output_area(const OrthoOptions& opt, const Extent& area, const Extent& footprint,
                       const RfmTransformer& transformer, const RfmModel& model,
                       const TargetCrs& crs) {
  std::vector<double> ox, oy;
  for_each_border_point(area.minx, area.miny, area.maxx, area.maxy, [&](double x, double y) {
    ox.push_back(x);
    oy.push_back(y);
  });
  std::vector<int> s;
  transform_points(*crs.to_lonlat, ox, oy, s);
  double lo0 = 1e300, lo1 = -1e300, la0 = 1e300, la1 = -1e300;
  for (std::size_t i = 0; i < ox.size(); ++i)
    if (s[i]) {
      lo0 = std::min(lo0, ox[i]);
      lo1 = std::max(lo1, ox[i]);
      la0 = std::min(la0, oy[i]);
      la1 = std::max(la1, oy[i]);
    }
  const GroundBox d = transformer.lonlat_domain();
  auto text = [](double a, double b, double c, double e) {
    return "lon " + std::to_string(a) + " .. " + std::to_string(b) + ", lat " + std::to_string(c) +
           " .. " + std::to_string(e);
  };
  if (lo0 > lo1 || lo1 < d.min_lon || lo0 > d.max_lon || la1 < d.min_lat || la0 > d.max_lat)
    throw Error(ErrorKind::Numerical,
                model.source_path.empty() ? opt.image_path : model.source_path,
                "the model's ground domain (" + text(d.min_lon, d.max_lon, d.min_lat, d.max_lat) +
                    ") misses the output area (" + text(lo0, lo1, la0, la1) + ")");
  if (area.maxx < footprint.minx || area.minx > footprint.maxx || area.maxy < footprint.miny ||
      area.miny > footprint.maxy)
    throw Error(ErrorKind::Numerical, ErrorLocation().with_option("OrthoOptions.extent"),
                "the output area does not overlap the image footprint");
}

// The warp transformer and options; destroys both unless a warped VRT has
// taken the transformer.
class WarpSetup {
 public:
  WarpSetup(GDALTransformerFunc function, void* transformer)
      : transformer_(transformer), options_(GDALCreateWarpOptions()) {
    options_->pfnTransformer = function;
    options_->pTransformerArg = transformer;
  }
  GDALWarpOptions* options() const { return options_.get(); }
  void transformer_taken() { transformer_.release(); }
  void destroy() {
    transformer_.reset();
    options_.reset();
  }

 private:
  detail::TransformerPtr transformer_;
  detail::WarpOptionsPtr options_;
};

int default_knot_spacing(const OrthoOptions& opt, const HeightSource& heights) {
  if (opt.knot_spacing > 0) return opt.knot_spacing;
  // The bisection adapts from intervals of 256 pixels; without the terrain
  // mode a DEM's cell edges bend the mapping between the checked midpoints,
  // so exact points are forced every 16 pixels.
  return heights.dem_path.empty() || opt.terrain_approx ? 256 : 16;
}

// The bands and nodata values of the warp, as gdalwarp sets them: the
// source's nodata from -srcnodata or the bands, the output's from -dstnodata
// or the source's; a last source band that is alpha is the source alpha
// (unless -nosrcalpha) and becomes the output's alpha band.
struct NodataPlan {
  std::vector<double> src, dst;  ///< per warped band; empty: none
  bool src_alpha = false, dst_alpha = false;
  GDALDataType output_type = GDT_Unknown;
  std::size_t band_count = 0;  ///< the bands warped as data
  int data_bands() const { return static_cast<int>(band_count); }
  int output_bands() const { return data_bands() + (dst_alpha ? 1 : 0); }
};

NodataPlan plan_nodata(const OrthoOptions& opt, const SourceImage& src) {
  NodataPlan p;
  p.src_alpha =
      !opt.no_src_alpha && src.bands > 1 &&
      GDALGetRasterColorInterpretation(GDALGetRasterBand(src.handle(), src.bands)) == GCI_AlphaBand;
  p.band_count = static_cast<std::size_t>(src.bands - (p.src_alpha ? 1 : 0));
  p.dst_alpha = opt.dst_alpha || p.src_alpha;
  p.output_type = opt.output_type.empty() ? src.type : gdal::data_type_named(opt.output_type);
  const gdal::NodataSetting s = gdal::parse_nodata(opt.src_nodata, "OrthoOptions.src_nodata");
  const gdal::NodataSetting d = gdal::parse_nodata(opt.dst_nodata, "OrthoOptions.dst_nodata");
  for (int b = 0; b < p.data_bands(); ++b) {
    if (s.given && !s.none)
      p.src.push_back(s.of_band(b));
    else if (!s.given && src.has_nodata)
      p.src.push_back(src.band_nodata[static_cast<std::size_t>(b)]);
  }
  if (d.given) {
    if (!d.none)
      for (int b = 0; b < p.data_bands(); ++b) p.dst.push_back(d.of_band(b));
  } else {
    p.dst = p.src;
  }
  return p;
}

double* copy_of(const std::vector<double>& v) {
  if (v.empty()) return nullptr;
  auto* out = static_cast<double*>(CPLMalloc(sizeof(double) * v.size()));
  std::copy(v.begin(), v.end(), out);
  return out;
}

// All bands, the nodata plan, the -wo options.
void fill_warp_options(GDALWarpOptions* wo, const OrthoOptions& opt, GDALResampleAlg alg,
                       const SourceImage& src, const NodataPlan& nodata) {
  const int bands = nodata.data_bands();
  wo->eResampleAlg = alg;
  wo->hSrcDS = src.handle();
  wo->nBandCount = bands;
  wo->panSrcBands = static_cast<int*>(CPLMalloc(sizeof(int) * bands));
  wo->panDstBands = static_cast<int*>(CPLMalloc(sizeof(int) * bands));
  for (int b = 0; b < bands; ++b) wo->panSrcBands[b] = wo->panDstBands[b] = b + 1;
  wo->padfSrcNoDataReal = copy_of(nodata.src);
  wo->padfDstNoDataReal = copy_of(nodata.dst);
  if (nodata.src_alpha) wo->nSrcAlphaBand = src.bands;
  if (nodata.dst_alpha) wo->nDstAlphaBand = bands + 1;
  if (opt.warp_memory != 0.0) wo->dfWarpMemoryLimit = gdal::warp_memory_bytes(opt.warp_memory);
  wo->papszWarpOptions =
      CSLSetNameValue(wo->papszWarpOptions, "INIT_DEST", nodata.dst.empty() ? "0" : "NO_DATA");
  // As gdalwarp: explicit source nodata values apply to all bands at once.
  if (!opt.src_nodata.empty() && !nodata.src.empty() && bands > 1)
    wo->papszWarpOptions = CSLSetNameValue(wo->papszWarpOptions, "UNIFIED_SRC_NODATA", "YES");
  wo->papszWarpOptions = CSLSetNameValue(wo->papszWarpOptions, "SAMPLE_GRID", "YES");
  // As gdalwarp -of VRT: a margin for the reads at other resolutions.
  if (is_vrt(opt))
    wo->papszWarpOptions = CSLSetNameValue(wo->papszWarpOptions, "SOURCE_EXTRA", "5");
  for (const std::string& kv : opt.warp_options) {
    char* key = nullptr;
    const char* value = CPLParseNameValue(kv.c_str(), &key);
    const detail::CplCharPtr owned_key(key);
    if (!key || !value)
      throw Error(ErrorKind::Usage, ErrorLocation().with_option("OrthoOptions.warp_options"),
                  "expected KEY=VALUE, found '" + kv + "'");
    wo->papszWarpOptions = CSLSetNameValue(wo->papszWarpOptions, key, value);
  }
  wo->pfnProgress = opt.progress ? opt.progress : GDALDummyProgress;
  wo->pProgressArg = opt.progress_arg;
  // GDT_Unknown: the warper takes the widest of the source and output types
  // and the nodata values, as in gdalwarp.
  wo->eWorkingDataType = GDT_Unknown;
}

// The output grid, the source's band colours, the planned nodata and alpha;
// as gdalwarp (without -nomd), the source's dataset and band metadata and
// band descriptions.
void describe_output(GDALDatasetH dst, const SourceImage& src, const OrthoResult& grid,
                     const NodataPlan& nodata, bool copy_metadata) {
  if (copy_metadata) {
    // Asking for the RPC makes the GeoTIFF driver read the sidecars (.RPB,
    // .IMD), which add their items to the default domain, as in gdalwarp.
    GDALGetMetadata(src.handle(), "RPC");
    GDALSetMetadata(dst, GDALGetMetadata(src.handle(), nullptr), nullptr);
    for (int b = 1; b <= src.bands; ++b) {
      GDALRasterBandH sb = GDALGetRasterBand(src.handle(), b), db = GDALGetRasterBand(dst, b);
      GDALSetMetadata(db, GDALGetMetadata(sb, nullptr), nullptr);
      GDALSetDescription(db, GDALGetDescription(sb));
    }
  }
  double gt[6];
  std::copy(grid.geotransform.begin(), grid.geotransform.end(), gt);
  GDALSetGeoTransform(dst, gt);
  GDALSetProjection(dst, grid.srs_wkt.c_str());
  for (int b = 1; b <= nodata.data_bands(); ++b) {
    GDALRasterBandH sb = GDALGetRasterBand(src.handle(), b), db = GDALGetRasterBand(dst, b);
    if (!nodata.dst.empty())
      GDALSetRasterNoDataValue(db, nodata.dst[static_cast<std::size_t>(b - 1)]);
    GDALSetRasterColorInterpretation(db, GDALGetRasterColorInterpretation(sb));
  }
  if (nodata.dst_alpha)
    GDALSetRasterColorInterpretation(GDALGetRasterBand(dst, nodata.data_bands() + 1),
                                     GCI_AlphaBand);
}

// The DEM path of a warped VRT's transformer (GDAL's <DEMPath>, the
// plugin's <DEM>) made relative to the VRT's folder, when the DEM is a local
// file.
void relative_dem_paths(CPLXMLNode* node, const fs::path& vrt_dir) {
  for (CPLXMLNode* n = node; n; n = n->psNext) {
    if (n->eType != CXT_Element) continue;
    if ((EQUAL(n->pszValue, "DEMPath") || EQUAL(n->pszValue, "DEM")) && n->psChild &&
        n->psChild->eType == CXT_Text) {
      const std::string path = n->psChild->pszValue;
      if (path.rfind("/vsi", 0) != 0 && fs::path(path).is_absolute()) {
        const std::string rel = fs::path(path).lexically_relative(vrt_dir).string();
        if (!rel.empty()) {
          CPLFree(n->psChild->pszValue);
          n->psChild->pszValue = CPLStrdup(rel.c_str());
        }
      }
      continue;
    }
    relative_dem_paths(n->psChild, vrt_dir);
  }
}

// A warped VRT, made as gdalwarp -of VRT makes it (the VRT driver's
// VRTWarpedDataset, GDALInitializeWarpedVRT): the warp itself happens
// whenever the VRT is read.
void write_warped_vrt(const OrthoOptions& opt, const SourceImage& src, const OrthoResult& grid,
                      const NodataPlan& nodata, WarpSetup& warp) {
  const char* const create_options[] = {"SUBCLASS=VRTWarpedDataset", nullptr};
  GDALDatasetUniquePtr vrt_ds = detail::own_dataset(
      GDALCreate(GDALGetDriverByName("VRT"), "", grid.width, grid.height, nodata.output_bands(),
                 nodata.output_type, const_cast<char**>(create_options)));
  const GDALDatasetH vrt = detail::handle_of(vrt_ds);
  if (!vrt)
    throw Error(ErrorKind::Io, opt.output_path,
                "GDAL cannot create the warped VRT: " + last_gdal_error());
  describe_output(vrt, src, grid, nodata, opt.copy_metadata);
  warp.options()->hDstDS = vrt;
  // Through the plugin's transformer, the VRT's blocks sample with the whole
  // output's kernel, as the GeoTIFF; with GDAL's own RPC transformer the VRT
  // stays what gdalwarp -of VRT writes.
  if (!grid.vrt_plugin_reason.empty())
    gdal::fix_kernel_scale(warp.options(), grid.width, grid.height);
  const CPLErr err = GDALInitializeWarpedVRT(vrt, warp.options());
  // The warped VRT owns the transformer from here on.
  warp.transformer_taken();
  warp.destroy();
  if (err != CE_None)
    throw Error(ErrorKind::Io, opt.output_path,
                "GDAL cannot create the warped VRT: " + last_gdal_error());
  // Paths in the VRT are relative to where it will be.
  const std::string where = absolute(opt.output_path);
  GDALSetDescription(vrt, where.c_str());
  char** xml = GDALGetMetadata(vrt, "xml:VRT");
  std::string text = (xml && xml[0]) ? xml[0] : "";
  GDALSetDescription(vrt, "");
  vrt_ds.reset();
  if (text.empty())
    throw Error(ErrorKind::Io, opt.output_path, "GDAL did not serialize the warped VRT");
  if (opt.vrt_relative_dem) {
    const CPLXMLTreeCloser tree(CPLParseXMLString(text.c_str()));
    if (tree) {
      relative_dem_paths(tree.get(), fs::path(where).parent_path());
      const detail::CplCharPtr out(CPLSerializeXMLTree(tree.get()));
      if (out) text = out.get();
    }
  }
  write_file_atomically(opt.output_path, text, opt.overwrite);
}

// A raster of `driver` (one that can Create) with the output grid.
GDALDatasetUniquePtr create_output(GDALDriverH driver, const OrthoOptions& opt,
                                   const SourceImage& src, const OrthoResult& grid,
                                   const NodataPlan& nodata, const std::string& path,
                                   const CPLStringList& co) {
  GDALDatasetUniquePtr created =
      detail::own_dataset(GDALCreate(driver, path.c_str(), grid.width, grid.height,
                                     nodata.output_bands(), nodata.output_type, co.List()));
  const GDALDatasetH dst = detail::handle_of(created);
  if (!dst)
    throw Error(ErrorKind::Io, opt.output_path,
                "GDAL cannot create the output: " + last_gdal_error());
  describe_output(dst, src, grid, nodata, opt.copy_metadata);
  return created;
}

// A full disk makes GDAL 3.6's GeoTIFF close hang or fail late: refuse
// before writing when the folder has less room than the uncompressed raster
// (compressed outputs are usually smaller, so they are checked against a
// tenth of it; the margin covers the header and overviews of none).
void require_free_space(const OrthoOptions& opt, const SourceImage& src, const OrthoResult& grid,
                        const std::string& target) {
  const fs::path p(target);
  const fs::path folder = p.has_parent_path() ? p.parent_path() : fs::path(".");
  std::error_code ec;
  const fs::space_info space = fs::space(folder, ec);
  if (ec) return;  // unknown: let GDAL try
  const GDALDataType type =
      opt.output_type.empty() ? src.type : gdal::data_type_named(opt.output_type);
  const double bytes =
      static_cast<double>(grid.width) * grid.height * src.bands * GDALGetDataTypeSizeBytes(type);
  bool compressed = false;
  for (const std::string& kv : opt.creation_options)
    compressed = compressed || STARTS_WITH_CI(kv.c_str(), "COMPRESS=");
  const double needed = (compressed ? 0.1 * bytes : bytes) + 1024.0 * 1024.0;
  if (static_cast<double>(space.available) < needed)
    throw Error(ErrorKind::Io, opt.output_path,
                "not enough free space in " + folder.string() + ": the output needs about " +
                    CPLSPrintf("%.1f", needed / 1048576.0) + " MiB, " +
                    CPLSPrintf("%.1f", static_cast<double>(space.available) / 1048576.0) +
                    " MiB are free; free some space or write elsewhere");
}

// The replaced output's permission bits for its replacement.
void keep_permissions(const std::string& target, const std::string& temporary) {
  const int fd = ::open(temporary.c_str(), O_RDONLY);
  if (fd < 0) return;
  give_permissions_of(target, fd);
  ::close(fd);
}

// Warps into `dst` (closed afterwards); rfm::Error when the warp fails.
void warp_into(GDALDatasetUniquePtr dst, const OrthoOptions& opt, const OrthoResult& grid,
               WarpSetup& warp) {
  warp.options()->hDstDS = detail::handle_of(dst);
  CPLErr err = CE_Failure;
  CPLErrorReset();  // a failure from here on is this output's
  if (const detail::WarpOperationPtr op{GDALCreateWarpOperation(warp.options())}) {
    err = opt.multi ? GDALChunkAndWarpMulti(op.get(), 0, 0, grid.width, grid.height)
                    : GDALChunkAndWarpImage(op.get(), 0, 0, grid.width, grid.height);
  }
  const std::string warp_error = last_gdal_error();
  const bool warp_reported_failure = CPLGetLastErrorType() == CE_Failure;
  warp.destroy();
  // A GeoTIFF whose strips cannot be written (disk full) is reported while
  // flushing and closing, which return nothing in GDAL 3.6: the output
  // must not be renamed into place then.
  // Blocks that the cache writes during the warp fail the same way.
  bool write_failed = err == CE_None && warp_reported_failure;
  std::string write_error = write_failed ? warp_error : "";
  CPLErrorReset();
  GDALFlushCache(detail::handle_of(dst));
  if (!write_failed && CPLGetLastErrorType() == CE_Failure) {
    write_failed = true;
    write_error = last_gdal_error();
  }
  CPLErrorReset();
  dst.reset();
  if (!write_failed && CPLGetLastErrorType() == CE_Failure) {
    write_failed = true;
    write_error = last_gdal_error();
  }
  if (err != CE_None) throw Error(ErrorKind::Io, opt.output_path, "the warp failed: " + warp_error);
  if (write_failed)
    throw Error(ErrorKind::Io, opt.output_path,
                "GDAL could not write the output (" + write_error +
                    "); nothing was written: is the disk full?");
}

// Warps into a temporary file of the output format and renames it into
// place. A format that can only CreateCopy (COG, PNG, JPEG, ...) is warped
// into a temporary GeoTIFF first and copied, as gdalwarp does.
void write_warped_raster(const OrthoOptions& opt, const SourceImage& src, const OrthoResult& grid,
                         const NodataPlan& nodata, WarpSetup& warp) {
  GDALDriverH driver = gdal::output_driver(opt.format);
  const bool gtiff = EQUAL(opt.format.c_str(), "GTiff");
  const bool direct = gdal::driver_can_create(driver);
  CPLStringList co;
  for (const std::string& kv : opt.creation_options) co.AddString(kv.c_str());
  // Through a symlink: the link stays, the file it points to is replaced.
  const std::string target = opt.overwrite ? replacement_target(opt.output_path) : opt.output_path;
  require_free_space(opt, src, grid, target);
  TemporaryOutput tmp(temporary_path(target), !gtiff);
  const TemporaryFileGuard on_signal(tmp.path());
  std::error_code ec;
  fs::remove(tmp.path(), ec);
  if (direct) {
    warp_into(create_output(driver, opt, src, grid, nodata, tmp.path(), co), opt, grid, warp);
  } else {
    TemporaryOutput stage(temporary_path(target + ".tif"));
    const TemporaryFileGuard stage_on_signal(stage.path());
    fs::remove(stage.path(), ec);
    const char* const tiled[] = {"TILED=YES", "BIGTIFF=IF_SAFER", nullptr};
    warp_into(create_output(GDALGetDriverByName("GTiff"), opt, src, grid, nodata, stage.path(),
                            CPLStringList(CSLDuplicate(const_cast<char**>(tiled)))),
              opt, grid, warp);
    GDALDatasetUniquePtr staged = detail::own_dataset(GDALOpen(stage.path().c_str(), GA_ReadOnly));
    GDALDatasetUniquePtr copy;
    CPLErrorReset();
    if (staged)
      copy =
          detail::own_dataset(GDALCreateCopy(driver, tmp.path().c_str(), detail::handle_of(staged),
                                             FALSE, co.List(), GDALDummyProgress, nullptr));
    if (!copy)
      throw Error(ErrorKind::Io, opt.output_path,
                  "GDAL's " + opt.format + " driver cannot write the output: " + last_gdal_error());
    copy.reset();
    if (CPLGetLastErrorType() == CE_Failure)
      throw Error(ErrorKind::Io, opt.output_path,
                  "GDAL could not write the output (" + last_gdal_error() +
                      "); nothing was written: is the disk full?");
  }
  if (fs::exists(opt.output_path) && !opt.overwrite)
    throw Error(ErrorKind::Io, ErrorLocation(opt.output_path).with_remedy("overwrite"),
                "the output appeared meanwhile; refusing to replace it");
  keep_permissions(target, tmp.path());
  tmp.commit(target);
}

}  // namespace

OrthoResult orthorectify(const OrthoOptions& opt) {
  GDALAllRegister();
  check_options(opt);
  const GDALResampleAlg alg = resample_alg(opt.resampling);
  HeightSource heights = opt.heights;
  gdal::apply_transformer_options(opt.transformer_options, heights);
  const SourceImage src(opt.image_path);
  const RfmModel model = resolve_model(opt);
  const RfmTransformer transformer = make_rfm_transformer(model, heights);
  const TargetCrs crs = make_target_crs(opt.target_srs);
  const NodataPlan nodata = plan_nodata(opt, src);

  const Extent footprint = image_footprint(src, transformer, model, crs, opt.target_srs);
  const std::array<double, 2> res = output_pixel_size(opt, src, transformer, crs);
  const Extent area = output_extent(opt, footprint, crs);
  OrthoResult result = output_grid(opt, area, res, crs.wkt);
  check_output_area(opt, area, footprint, transformer, model, crs);

  GDALTransformerFunc func = nullptr;
  void* targ = nullptr;
  if (is_vrt(opt)) {
    // GDAL's own transformer where it maps exactly as ours: the VRT then
    // opens without the plugin.
    result.vrt_plugin_reason =
        opt.vrt_plugin_transformer
            ? std::string("asked for")
            : gdal::gdal_rpc_limitation(model, transformer.options().heights);
    if (result.vrt_plugin_reason.empty()) {
      result.vrt_transformer = "RPC";
      // GDAL's ApproxTransformer interpolates the image position between
      // checked points, which a DEM's cell edges bend: over a DEM it misses
      // -et by pixels, so the VRT maps exactly, as gdalwarp's does with
      // RPC_DEM (at a constant height it holds -et).
      const double max_error = heights.dem_path.empty() ? opt.max_error : 0.0;
      targ = gdal::create_gdal_rpc_ortho_transformer(
          model, transformer.options().heights, {}, crs.wkt, result.geotransform, max_error, &func);
    } else {
      result.vrt_transformer = "RFM";
    }
  }
  if (!targ)
    targ = create_ortho_transformer(transformer, crs.wkt, result.geotransform, opt.max_error,
                                    default_knot_spacing(opt, heights), &func, opt.terrain_approx);
  WarpSetup warp(func, targ);
  fill_warp_options(warp.options(), opt, alg, src, nodata);
  const gdal::ApproxCounters before = gdal::approx_counters();
  CPLErrorReset();
  if (is_vrt(opt)) {
    write_warped_vrt(opt, src, result, nodata, warp);
    return result;
  }
  write_warped_raster(opt, src, result, nodata, warp);
  const gdal::ApproxCounters after = gdal::approx_counters();
  result.points = after.points - before.points;
  result.exact_points = after.exact - before.exact;
  return result;
}

}  // namespace rfm
