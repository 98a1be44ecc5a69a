// rfm ortho's logic: model, heights, footprint, grid, warp, atomic output.
#include "rfm/gdal/orthorectify.hpp"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_string.h>
#include <gdal_alg.h>
#include <gdalwarper.h>
#include <ogr_srs_api.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>

#include "rfm/formats/model_io.hpp"
#include "rfm/gdal/gdal_rfm_transformer.hpp"
#include "rfm/util/atomic_file.hpp"
#include "rfm/util/error.hpp"
#include "util/open_failure.hpp"

namespace fs = std::filesystem;

namespace rfm {

namespace {

std::string last_gdal_error() {
  const char* m = CPLGetLastErrorMsg();
  return (m && *m) ? m : "no message from GDAL";
}

struct SrsDeleter {
  void operator()(void* s) const {
    OSRDestroySpatialReference(static_cast<OGRSpatialReferenceH>(s));
  }
};
using SrsPtr = std::unique_ptr<void, SrsDeleter>;

SrsPtr make_srs(const std::string& text, const ErrorLocation& where) {
  OGRSpatialReferenceH s = OSRNewSpatialReference(nullptr);
  if (OSRSetFromUserInput(s, text.c_str()) != OGRERR_NONE) {
    OSRDestroySpatialReference(s);
    throw Error(ErrorKind::Unsupported, where, "GDAL does not understand the CRS '" + text + "'");
  }
  OSRSetAxisMappingStrategy(s, OAMS_TRADITIONAL_GIS_ORDER);
  return SrsPtr(s);
}

std::string wkt_of(OGRSpatialReferenceH s) {
  char* w = nullptr;
  OSRExportToWkt(s, &w);
  std::string r = w ? w : "";
  CPLFree(w);
  return r;
}

struct CtDeleter {
  void operator()(void* c) const {
    OCTDestroyCoordinateTransformation(static_cast<OGRCoordinateTransformationH>(c));
  }
};
using CtPtr = std::unique_ptr<void, CtDeleter>;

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
  explicit TemporaryOutput(std::string path) : path_(std::move(path)) {}
  ~TemporaryOutput() {
    if (path_.empty()) return;
    std::error_code ec;
    fs::remove(path_, ec);
    fs::remove(path_ + ".aux.xml", ec);
  }
  const std::string& path() const { return path_; }
  void commit(const std::string& target) {
    std::error_code ec;
    fs::rename(path_, target, ec);
    if (ec)
      throw Error(ErrorKind::Io, target,
                  "cannot rename the temporary output into place: " + ec.message());
    fs::remove(path_ + ".aux.xml", ec);
    path_.clear();
  }

 private:
  std::string path_;
};

std::string absolute(const std::string& path) {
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
  SrsPtr wgs84 = make_srs("EPSG:4326", "EPSG:4326");
  const std::string src_wkt = wkt_of(static_cast<OGRSpatialReferenceH>(wgs84.get()));
  double identity[6] = {0, 1, 0, 0, 0, 1};
  double gt[6];
  std::copy(geotransform.begin(), geotransform.end(), gt);
  void* genimg =
      GDALCreateGenImgProjTransformer3(src_wkt.c_str(), identity, target_wkt.c_str(), gt);
  if (!genimg)
    throw Error(ErrorKind::Unsupported, {},
                "GDAL: cannot create the GenImgProj transformer: " + last_gdal_error());
  CPLXMLNode* tree = GDALSerializeTransformer(GDALGenImgProjTransform, genimg);
  GDALDestroyGenImgProjTransformer(genimg);
  if (!tree)
    throw Error(ErrorKind::Unsupported, {}, "GDAL: cannot serialize the GenImgProj transformer");
  for (const char* name : {"SrcGeoTransform", "SrcInvGeoTransform"})
    if (CPLXMLNode* n = CPLGetXMLNode(tree, name)) {
      CPLRemoveXMLChild(tree, n);
      CPLDestroyXMLNode(n);
    }
  CPLXMLNode* src = CPLCreateXMLNode(nullptr, CXT_Element,
                                     (std::string("Src") + gdal::kTransformerElement).c_str());
  CPLAddXMLChild(src, gdal::serialize(transformer));
  // The source goes first, as GDAL writes it.
  src->psNext = tree->psChild;
  tree->psChild = src;
  GDALTransformerFunc func = nullptr;
  void* arg = nullptr;
  const CPLErr err = GDALDeserializeTransformer(tree, &func, &arg);
  CPLDestroyXMLNode(tree);
  if (err != CE_None || !arg)
    throw Error(ErrorKind::Unsupported, {},
                "GDAL: cannot build GenImgProj with the RFM source: " + last_gdal_error());
  if (max_error > 0.0) {
    gdal::ApproxOptions o;
    o.max_error = max_error;
    o.knot_spacing = knot_spacing;
    o.terrain = terrain_approx;
    arg = gdal::create_approx_transformer(func, arg, o);
    func = gdal::approx_transform;
  }
  *function = func;
  return arg;
}

OrthoResult orthorectify(const OrthoOptions& opt) {
  if (opt.format != "GTiff" && opt.format != "VRT")
    throw Error(ErrorKind::Usage, ErrorLocation().with_option("OrthoOptions.format"),
                "expected GTiff or VRT, found '" + opt.format + "'");
  if (fs::exists(opt.output_path) && !opt.overwrite)
    throw Error(ErrorKind::Io, ErrorLocation(opt.output_path).with_remedy("overwrite"),
                "the output exists; refusing to replace it");
  if (!(opt.max_error >= 0.0))
    throw Error(ErrorKind::Usage, ErrorLocation().with_option("OrthoOptions.max_error"),
                "the error threshold must be >= 0");
  const GDALResampleAlg alg = resample_alg(opt.resampling);
  GDALAllRegister();

  // The image.
  CPLErrorReset();
  GDALDatasetH src = GDALOpen(absolute(opt.image_path).c_str(), GA_ReadOnly);
  if (!src)
    throw Error(detail::open_failure_kind(absolute(opt.image_path)), opt.image_path,
                "GDAL cannot open the image: " + last_gdal_error());
  struct SrcCloser {
    GDALDatasetH ds;
    ~SrcCloser() { GDALClose(ds); }
  } src_closer{src};
  const int src_w = GDALGetRasterXSize(src), src_h = GDALGetRasterYSize(src);
  const int bands = GDALGetRasterCount(src);
  if (bands < 1)
    throw Error(ErrorKind::InvalidContent, opt.image_path, "the image has no raster band");

  // The model and the heights.
  RfmModel model;
  if (!opt.model_path.empty()) {
    model = read_model(opt.model_path);
  } else {
    try {
      model = read_model(opt.image_path, ModelFormat::GdalDataset);
    } catch (const Error& e) {
      // The image is the input here, not a candidate model: an image
      // without RPC needs the model option, whatever read_model called it.
      const bool about_the_image = e.location().text() == opt.image_path;
      throw Error(ErrorKind::InvalidContent,
                  ErrorLocation(opt.image_path).with_remedy("OrthoOptions.model_path"),
                  "no RPC found for the image: " + (about_the_image ? e.message() : e.what()));
    }
  }
  RfmTransformerOptions topt;
  topt.heights = opt.heights;
  if (!topt.heights.dem_path.empty()) topt.heights.dem_path = absolute(topt.heights.dem_path);
  const RfmTransformer transformer(model, topt);

  // Output CRS and the transformations between it and lon/lat.
  SrsPtr target = make_srs(opt.target_srs, ErrorLocation().with_option("OrthoOptions.target_srs"));
  SrsPtr wgs84 = make_srs("EPSG:4326", {});
  const std::string target_wkt = wkt_of(static_cast<OGRSpatialReferenceH>(target.get()));
  CtPtr to_target(OCTNewCoordinateTransformation(static_cast<OGRSpatialReferenceH>(wgs84.get()),
                                                 static_cast<OGRSpatialReferenceH>(target.get())));
  CtPtr to_lonlat(OCTNewCoordinateTransformation(static_cast<OGRSpatialReferenceH>(target.get()),
                                                 static_cast<OGRSpatialReferenceH>(wgs84.get())));
  if (!to_target || !to_lonlat)
    throw Error(ErrorKind::Unsupported, ErrorLocation().with_option("OrthoOptions.target_srs"),
                "no transformation between EPSG:4326 and '" + opt.target_srs + "'");

  // The footprint: the image border on the heights (21 points a side).
  std::vector<double> fx, fy;
  const int steps = 20;
  for (int i = 0; i <= steps; ++i) {
    const double t = static_cast<double>(i) / steps;
    const double pts[4][2] = {
        {t * src_w, 0.0}, {t * src_w, 1.0 * src_h}, {0.0, t * src_h}, {1.0 * src_w, t * src_h}};
    for (const auto& p : pts) {
      GroundPoint g;
      if (!transformer.image_to_ground(p[0], p[1], 0.0, g)) {
        if (transformer.dem())
          throw Error(ErrorKind::Numerical, transformer.dem()->path(),
                      "the DEM does not cover the image footprint: the line of sight of image "
                      "point (" +
                          std::to_string(p[0]) + ", " + std::to_string(p[1]) +
                          ") does not meet it (give a DEM that covers the scene, or a fallback "
                          "height)");
        throw Error(ErrorKind::Numerical, model.source_path,
                    "the model cannot map image point (" + std::to_string(p[0]) + ", " +
                        std::to_string(p[1]) + ") to the ground");
      }
      fx.push_back(g.lon);
      fy.push_back(g.lat);
    }
  }
  std::vector<double> tx = fx, ty = fy;
  std::vector<int> ok(fx.size(), 0);
  if (!OCTTransformEx(static_cast<OGRCoordinateTransformationH>(to_target.get()),
                      static_cast<int>(tx.size()), tx.data(), ty.data(), nullptr, ok.data()) ||
      std::find(ok.begin(), ok.end(), 0) != ok.end())
    throw Error(ErrorKind::Numerical, ErrorLocation().with_option("OrthoOptions.target_srs"),
                "the image footprint cannot be transformed to '" + opt.target_srs + "'");
  const double fminx = *std::min_element(tx.begin(), tx.end());
  const double fmaxx = *std::max_element(tx.begin(), tx.end());
  const double fminy = *std::min_element(ty.begin(), ty.end());
  const double fmaxy = *std::max_element(ty.begin(), ty.end());

  // Pixel size: the image's ground sampling at its centre (area preserving).
  double resx = 0, resy = 0;
  if (opt.resolution) {
    resx = (*opt.resolution)[0];
    resy = (*opt.resolution)[1];
    if (!(resx > 0) || !(resy > 0))
      throw Error(ErrorKind::Usage, ErrorLocation().with_option("OrthoOptions.resolution"),
                  "the resolution must be positive");
  } else {
    GroundPoint g[3];
    const double c[3][2] = {
        {src_w / 2.0, src_h / 2.0}, {src_w / 2.0 + 1, src_h / 2.0}, {src_w / 2.0, src_h / 2.0 + 1}};
    double x[3], y[3];
    int s[3];
    for (int i = 0; i < 3; ++i) {
      if (!transformer.image_to_ground(c[i][0], c[i][1], 0.0, g[i]))
        throw Error(ErrorKind::Numerical, opt.image_path,
                    "cannot map the image centre to the ground");
      x[i] = g[i].lon;
      y[i] = g[i].lat;
    }
    OCTTransformEx(static_cast<OGRCoordinateTransformationH>(to_target.get()), 3, x, y, nullptr, s);
    const double area = std::fabs((x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]));
    resx = resy = std::sqrt(area);
    if (!(resx > 0) || !std::isfinite(resx))
      throw Error(ErrorKind::Numerical,
                  ErrorLocation(opt.image_path).with_remedy("OrthoOptions.resolution"),
                  "cannot derive a pixel size; give one");
  }
  double minx = fminx, miny = fminy, maxx = fmaxx, maxy = fmaxy;
  if (opt.extent) {
    minx = (*opt.extent)[0];
    miny = (*opt.extent)[1];
    maxx = (*opt.extent)[2];
    maxy = (*opt.extent)[3];
    if (!(maxx > minx) || !(maxy > miny))
      throw Error(ErrorKind::Usage, ErrorLocation().with_option("OrthoOptions.extent"),
                  "expected xmin ymin xmax ymax with xmin < xmax and ymin < ymax");
  }
  const double wd = (maxx - minx) / resx, hd = (maxy - miny) / resy;
  OrthoResult result;
  // As gdalwarp: -te and -tr together give round(extent / resolution).
  result.width = static_cast<int>(opt.extent ? std::floor(wd + 0.5) : std::ceil(wd - 1e-9));
  result.height = static_cast<int>(opt.extent ? std::floor(hd + 0.5) : std::ceil(hd - 1e-9));
  if (result.width < 1 || result.height < 1 || wd > 1e6 || hd > 1e6)
    throw Error(ErrorKind::Usage, ErrorLocation().with_option("OrthoOptions.resolution"),
                "the output grid (extent / resolution) would be " + std::to_string(wd) + " x " +
                    std::to_string(hd) + " pixels");
  result.geotransform = {minx, resx, 0.0, maxy, 0.0, -resy};
  result.srs_wkt = target_wkt;

  // The output area must meet the model's domain and the image footprint.
  {
    std::vector<double> ox, oy;
    for (int i = 0; i <= steps; ++i) {
      const double t = static_cast<double>(i) / steps;
      const double px[4] = {minx + t * (maxx - minx), minx + t * (maxx - minx), minx, maxx};
      const double py[4] = {miny, maxy, miny + t * (maxy - miny), miny + t * (maxy - miny)};
      for (int k = 0; k < 4; ++k) {
        ox.push_back(px[k]);
        oy.push_back(py[k]);
      }
    }
    std::vector<int> s(ox.size(), 0);
    OCTTransformEx(static_cast<OGRCoordinateTransformationH>(to_lonlat.get()),
                   static_cast<int>(ox.size()), ox.data(), oy.data(), nullptr, s.data());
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
      return "lon " + std::to_string(a) + " .. " + std::to_string(b) + ", lat " +
             std::to_string(c) + " .. " + std::to_string(e);
    };
    if (lo0 > lo1 || lo1 < d.min_lon || lo0 > d.max_lon || la1 < d.min_lat || la0 > d.max_lat)
      throw Error(ErrorKind::Numerical,
                  model.source_path.empty() ? opt.image_path : model.source_path,
                  "the model's ground domain (" + text(d.min_lon, d.max_lon, d.min_lat, d.max_lat) +
                      ") misses the output area (" + text(lo0, lo1, la0, la1) + ")");
    if (maxx < fminx || minx > fmaxx || maxy < fminy || miny > fmaxy)
      throw Error(ErrorKind::Numerical, ErrorLocation().with_option("OrthoOptions.extent"),
                  "the output area does not overlap the image footprint");
  }

  // The warp.
  GDALTransformerFunc func = nullptr;
  void* targ = create_ortho_transformer(transformer, target_wkt, result.geotransform, opt.max_error,
                                        opt.knot_spacing > 0           ? opt.knot_spacing
                                        : opt.heights.dem_path.empty() ? 64
                                                                       : 16,
                                        &func, opt.terrain_approx);
  GDALWarpOptions* wo = GDALCreateWarpOptions();
  wo->eResampleAlg = alg;
  wo->hSrcDS = src;
  wo->nBandCount = bands;
  wo->panSrcBands = static_cast<int*>(CPLMalloc(sizeof(int) * bands));
  wo->panDstBands = static_cast<int*>(CPLMalloc(sizeof(int) * bands));
  for (int b = 0; b < bands; ++b) wo->panSrcBands[b] = wo->panDstBands[b] = b + 1;
  int has_nodata = 0;
  const double nodata = GDALGetRasterNoDataValue(GDALGetRasterBand(src, 1), &has_nodata);
  if (has_nodata) {
    wo->padfSrcNoDataReal = static_cast<double*>(CPLMalloc(sizeof(double) * bands));
    wo->padfDstNoDataReal = static_cast<double*>(CPLMalloc(sizeof(double) * bands));
    for (int b = 0; b < bands; ++b) wo->padfSrcNoDataReal[b] = wo->padfDstNoDataReal[b] = nodata;
  }
  wo->papszWarpOptions =
      CSLSetNameValue(wo->papszWarpOptions, "INIT_DEST", has_nodata ? "NO_DATA" : "0");
  wo->papszWarpOptions = CSLSetNameValue(wo->papszWarpOptions, "SAMPLE_GRID", "YES");
  for (const std::string& kv : opt.warp_options) {
    char* key = nullptr;
    const char* value = CPLParseNameValue(kv.c_str(), &key);
    if (!key || !value) {
      CPLFree(key);
      GDALDestroyTransformer(targ);
      GDALDestroyWarpOptions(wo);
      throw Error(ErrorKind::Usage, ErrorLocation().with_option("OrthoOptions.warp_options"),
                  "expected KEY=VALUE, found '" + kv + "'");
    }
    wo->papszWarpOptions = CSLSetNameValue(wo->papszWarpOptions, key, value);
    CPLFree(key);
  }
  wo->pfnTransformer = func;
  wo->pTransformerArg = targ;
  wo->pfnProgress = opt.progress ? opt.progress : GDALDummyProgress;
  wo->pProgressArg = opt.progress_arg;
  const GDALDataType type = GDALGetRasterDataType(GDALGetRasterBand(src, 1));
  wo->eWorkingDataType = type;

  TemporaryOutput tmp(temporary_path(opt.output_path));
  std::error_code ec;
  fs::remove(tmp.path(), ec);
  double gt[6];
  std::copy(result.geotransform.begin(), result.geotransform.end(), gt);
  const gdal::ApproxCounters before = gdal::approx_counters();
  CPLErrorReset();
  if (opt.format == "VRT") {
    // The warped VRT owns the transformer from here on.
    GDALDatasetH vrt = GDALCreateWarpedVRT(src, result.width, result.height, gt, wo);
    GDALDestroyWarpOptions(wo);
    if (!vrt)
      throw Error(ErrorKind::Io, opt.output_path,
                  "GDAL cannot create the warped VRT: " + last_gdal_error());
    GDALSetProjection(vrt, target_wkt.c_str());
    if (has_nodata)
      for (int b = 1; b <= bands; ++b) GDALSetRasterNoDataValue(GDALGetRasterBand(vrt, b), nodata);
    // Paths in the VRT are relative to where it will be.
    GDALSetDescription(vrt, absolute(opt.output_path).c_str());
    char** xml = GDALGetMetadata(vrt, "xml:VRT");
    const std::string text = (xml && xml[0]) ? xml[0] : "";
    GDALSetDescription(vrt, "");
    GDALClose(vrt);
    if (text.empty())
      throw Error(ErrorKind::Io, opt.output_path, "GDAL did not serialize the warped VRT");
    write_file_atomically(opt.output_path, text, opt.overwrite);
    return result;
  }

  GDALDriverH drv = GDALGetDriverByName("GTiff");
  char** co = nullptr;
  for (const std::string& kv : opt.creation_options) co = CSLAddString(co, kv.c_str());
  GDALDatasetH dst =
      GDALCreate(drv, tmp.path().c_str(), result.width, result.height, bands, type, co);
  CSLDestroy(co);
  if (!dst) {
    GDALDestroyTransformer(targ);
    GDALDestroyWarpOptions(wo);
    throw Error(ErrorKind::Io, opt.output_path,
                "GDAL cannot create the output: " + last_gdal_error());
  }
  GDALSetGeoTransform(dst, gt);
  GDALSetProjection(dst, target_wkt.c_str());
  for (int b = 1; b <= bands; ++b) {
    GDALRasterBandH sb = GDALGetRasterBand(src, b), db = GDALGetRasterBand(dst, b);
    if (has_nodata) GDALSetRasterNoDataValue(db, nodata);
    GDALSetRasterColorInterpretation(db, GDALGetRasterColorInterpretation(sb));
  }
  wo->hDstDS = dst;
  GDALWarpOperationH op = GDALCreateWarpOperation(wo);
  CPLErr err = CE_Failure;
  if (op) {
    err = opt.multi ? GDALChunkAndWarpMulti(op, 0, 0, result.width, result.height)
                    : GDALChunkAndWarpImage(op, 0, 0, result.width, result.height);
    GDALDestroyWarpOperation(op);
  }
  const std::string warp_error = last_gdal_error();
  GDALDestroyTransformer(targ);
  GDALDestroyWarpOptions(wo);
  GDALFlushCache(dst);
  GDALClose(dst);
  if (err != CE_None) throw Error(ErrorKind::Io, opt.output_path, "the warp failed: " + warp_error);
  const gdal::ApproxCounters after = gdal::approx_counters();
  result.points = after.points - before.points;
  result.exact_points = after.exact - before.exact;
  if (fs::exists(opt.output_path) && !opt.overwrite)
    throw Error(ErrorKind::Io, ErrorLocation(opt.output_path).with_remedy("overwrite"),
                "the output appeared meanwhile; refusing to replace it");
  tmp.commit(opt.output_path);
  return result;
}

}  // namespace rfm
