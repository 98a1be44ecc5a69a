#include "rfm/terrain/dem.hpp"

#include <cpl_conv.h>
#include <cpl_vsi.h>
#include <gdal.h>
#include <ogr_srs_api.h>
#include <proj.h>
#include <proj_experimental.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <new>
#include <set>
#include <vector>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "model/simd.hpp"
#include "rfm/util/error.hpp"
#include "util/gdal_handles.hpp"
#include "util/open_failure.hpp"
#include "util/proj_handles.hpp"

namespace rfm {

const char* to_string(DemStatus status) {
  switch (status) {
    case DemStatus::Ok:
      return "ok";
    case DemStatus::Fallback:
      return "fallback height (no DEM data)";
    case DemStatus::NoData:
      return "the DEM has no data there";
    case DemStatus::Outside:
      return "outside the DEM";
  }
  return "unknown";
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Tiled DEMs: 256 x 256 cells per tile; a whole read up to 128 MB, a tile
// cache of 32 MB per Dem (a warp walks the DEM by rows: a few rows of tiles
// are what it reuses; rfm ortho holds up to three Dems of one DEM).
constexpr int kTileShift = 8;
constexpr int kTile = 1 << kTileShift;
constexpr std::size_t kResidentBytes = std::size_t{128} << 20;
constexpr std::size_t kCacheBytes = std::size_t{32} << 20;

struct GdalInit {
  GdalInit() { GDALAllRegister(); }
};

using detail::PjPtr;
using detail::proj_error;

}  // namespace

// The georeferencing and, for a whole-read DEM, the heights; shared by clones.
struct Dem::Raster {
  int width = 0, height = 0;
  double gt[6] = {0, 1, 0, 0, 0, 1};
  double inv_gt[6] = {0, 1, 0, 0, 0, 1};
  std::string crs_wkt;  // the DEM's CRS (WKT2)
  double valid_min = kNaN, valid_max = kNaN;
  // How band values become heights (NaN where there is no data).
  bool has_nodata = false, single = true;  // single: stored as float
  double nodata = 0.0, scale = 1.0, offset = 0.0;
  // Whole-read heights (row-major), one of the two; both empty when tiled.
  std::vector<float> f;
  std::vector<double> d;
  bool resident() const { return !f.empty() || !d.empty(); }
  int tiles_x() const { return (width + kTile - 1) / kTile; }
  int tiles_y() const { return (height + kTile - 1) / kTile; }

  double convert(double v) const {
    if (!std::isfinite(v) || (has_nodata && v == nodata)) return kNaN;
    return v * scale + offset;
  }
};

// Per Dem (clone): PROJ objects, and for a tiled DEM its dataset and cache.
struct Dem::State {
  PJ_CONTEXT* ctx = nullptr;
  PjPtr horizontal;  // EPSG:4326 (lon, lat) -> DEM horizontal CRS (east, north order)
  PjPtr vertical;    // DEM CRS (x, y, H) -> EPSG:4979 (lon, lat, h); null when none
  std::mutex mutex;
  // Tile cache (tiled DEMs): slot_of[tile] is its slot or -1; slots are
  // reused in the order they were filled.
  GDALDatasetUniquePtr dataset;
  GDALRasterBandH band = nullptr;
  std::vector<int> slot_of;
  struct Slot {
    long long tile = -1;
    std::vector<float> f;
    std::vector<double> d;
  };
  std::vector<Slot> slots;
  std::size_t next_slot = 0;
  bool reported_io_error = false;

  State() : ctx(proj_context_create()) { proj_log_level(ctx, PJ_LOG_NONE); }
  ~State() {
    horizontal.reset();
    vertical.reset();
    proj_context_destroy(ctx);
  }
};

namespace {

// The vertical conversion (DEM compound CRS -> WGS84 ellipsoidal heights)
// that does not rely on a missing grid; throws naming the missing grids.
PjPtr make_vertical_operation(PJ_CONTEXT* ctx, const PJ* source, const ErrorLocation& where,
                              const double area[4]) {
  PjPtr target(proj_create(ctx, "EPSG:4979"));
  if (!target)
    throw Error(ErrorKind::Unsupported, where, "PROJ cannot create EPSG:4979: " + proj_error(ctx));
  PJ_OPERATION_FACTORY_CONTEXT* fctx = proj_create_operation_factory_context(ctx, nullptr);
  proj_operation_factory_context_set_grid_availability_use(ctx, fctx,
                                                           PROJ_GRID_AVAILABILITY_USED_FOR_SORTING);
  proj_operation_factory_context_set_spatial_criterion(ctx, fctx,
                                                       PROJ_SPATIAL_CRITERION_PARTIAL_INTERSECTION);
  if (std::isfinite(area[0]))
    proj_operation_factory_context_set_area_of_interest(ctx, fctx, area[0], area[1], area[2],
                                                        area[3]);
  PJ_OBJ_LIST* ops = proj_create_operations(ctx, source, target.get(), fctx);
  proj_operation_factory_context_destroy(fctx);
  PjPtr chosen;
  std::set<std::string> missing;
  const int count = ops ? proj_list_get_count(ops) : 0;
  for (int i = 0; i < count && !chosen; ++i) {
    PjPtr op(proj_list_get(ctx, ops, i));
    if (!op) continue;
    // A "ballpark" vertical transformation ignores the geoid: exactly the
    // silent error this check exists to prevent.
    if (proj_coordoperation_has_ballpark_transformation(ctx, op.get())) continue;
    if (proj_coordoperation_is_instantiable(ctx, op.get())) {
      chosen = std::move(op);
      break;
    }
    const int grids = proj_coordoperation_get_grid_used_count(ctx, op.get());
    for (int g = 0; g < grids; ++g) {
      const char *short_name = nullptr, *full = nullptr, *package = nullptr, *url = nullptr;
      int direct = 0, open = 0, available = 0;
      if (proj_coordoperation_get_grid_used(ctx, op.get(), g, &short_name, &full, &package, &url,
                                            &direct, &open, &available) &&
          !available && short_name)
        missing.insert(std::string(short_name) +
                       (url && *url ? " (" + std::string(url) + ")" : ""));
    }
  }
  if (ops) proj_list_destroy(ops);
  if (!chosen) {
    std::string what = "the DEM's heights refer to a vertical datum ('" +
                       std::string(proj_get_name(source) ? proj_get_name(source) : "?") +
                       "') and PROJ has no usable transformation to WGS84 ellipsoidal heights";
    if (!missing.empty()) {
      what += "; missing PROJ grid(s):";
      for (const std::string& m : missing) what += " " + m;
    }
    const PJ_INFO info = proj_info();
    what += ". PROJ searches: ";
    what += info.searchpath ? info.searchpath : "?";
    what += proj_context_is_network_enabled(ctx)
                ? ""
                : ". Network access is off (PROJ_NETWORK=ON would fetch grids from cdn.proj.org)";
    what +=
        ". Install the grid (Debian: apt install proj-data; or projsync --file <grid>; or "
        "download it into a directory on PROJ_DATA), or set assume_ellipsoidal if the heights "
        "are above the WGS84 ellipsoid";
    throw Error(ErrorKind::Unsupported, where, what);
  }
  PjPtr normalized(proj_normalize_for_visualization(ctx, chosen.get()));
  if (!normalized) throw Error(ErrorKind::Unsupported, where, "PROJ: " + proj_error(ctx));
  return normalized;
}

}  // namespace

namespace {

// Band types whose every value a float holds exactly.
bool fits_in_float(GDALDataType t) {
  switch (t) {
    case GDT_Byte:
    case GDT_Int16:
    case GDT_UInt16:
    case GDT_Float32:
      return true;
    default:
      return false;
  }
}

// Reads a w x h window at (x0, y0) into `out` (row stride `stride`),
// converted to heights.
template <typename T>
bool read_window(GDALRasterBandH band, const Dem::Raster& r, int x0, int y0, int w, int h, T* out,
                 int stride) {
  constexpr GDALDataType type = sizeof(T) == 4 ? GDT_Float32 : GDT_Float64;
  if (GDALRasterIO(band, GF_Read, x0, y0, w, h, out, w, h, type, 0,
                   stride * static_cast<int>(sizeof(T))) != CE_None)  // GDALRasterIO takes int
    return false;
  for (int j = 0; j < h; ++j) {
    T* row = out + static_cast<std::size_t>(j) * stride;
    for (int i = 0; i < w; ++i) row[i] = static_cast<T>(r.convert(row[i]));
  }
  return true;
}

// Cell values of a whole-read DEM.
template <typename T>
struct ResidentCells {
  const T* v;
  int width;
  double operator()(int i, int j) const { return v[static_cast<std::size_t>(j) * width + i]; }
};

}  // namespace

// Cell values of a tiled DEM through the Dem's cache; the caller holds the
// State's mutex. A value is read out at once: a later tile may reuse a slot.
template <typename T>
struct TiledCells {
  const Dem::Raster& r;
  Dem::State& st;
  const std::string& path;

  const std::vector<T>& data(Dem::State::Slot& s) const {
    if constexpr (sizeof(T) == 4)
      return s.f;
    else
      return s.d;
  }

  double operator()(int i, int j) const {
    const int ti = i >> kTileShift, tj = j >> kTileShift;
    const long long tile = static_cast<long long>(tj) * r.tiles_x() + ti;
    int slot = st.slot_of[static_cast<std::size_t>(tile)];
    if (slot < 0) slot = load(tile, ti, tj);
    return data(st.slots[static_cast<std::size_t>(slot)])[static_cast<std::size_t>(
        ((j & (kTile - 1)) << kTileShift) + (i & (kTile - 1)))];
  }

  int load(long long tile, int ti, int tj) const {
    const int slot = static_cast<int>(st.next_slot);
    st.next_slot = (st.next_slot + 1) % st.slots.size();
    Dem::State::Slot& s = st.slots[static_cast<std::size_t>(slot)];
    if (s.tile >= 0) st.slot_of[static_cast<std::size_t>(s.tile)] = -1;
    auto& v = const_cast<std::vector<T>&>(data(s));
    v.resize(static_cast<std::size_t>(kTile) * kTile);
    const int x0 = ti * kTile, y0 = tj * kTile;
    const int w = std::min(kTile, r.width - x0), h = std::min(kTile, r.height - y0);
    if (!read_window(st.band, r, x0, y0, w, h, v.data(), kTile)) {
      // A failed read gives no data there, said once.
      std::fill(v.begin(), v.end(), static_cast<T>(kNaN));
      if (!st.reported_io_error)
        CPLError(CE_Failure, CPLE_FileIO, "%s: cannot read DEM tile at %d,%d: %s", path.c_str(), x0,
                 y0, CPLGetLastErrorMsg());
      st.reported_io_error = true;
    }
    s.tile = tile;
    st.slot_of[static_cast<std::size_t>(tile)] = slot;
    return slot;
  }
};

namespace {

// Reads the georeferencing and (when it fits) the heights of band
// options_.band.
std::shared_ptr<const Dem::Raster> read_raster(const std::string& path,
                                               const DemOptions& options_) {
  using Raster = Dem::Raster;
  auto raster = std::make_shared<Raster>();
  const GDALDatasetUniquePtr owned = detail::own_dataset(GDALOpen(path.c_str(), GA_ReadOnly));
  if (!owned)
    throw Error(detail::open_failure_kind(path), path,
                "cannot open the DEM with GDAL: " + std::string(CPLGetLastErrorMsg()));
  const GDALDatasetH ds = detail::handle_of(owned);
  if (options_.band < 1 || options_.band > GDALGetRasterCount(ds))
    throw Error(ErrorKind::Usage, ErrorLocation(path).with_option("DemOptions.band"),
                "no band " + std::to_string(options_.band) + " (the DEM has " +
                    std::to_string(GDALGetRasterCount(ds)) + ")");
  if (GDALGetGeoTransform(ds, raster->gt) != CE_None)
    throw Error(ErrorKind::InvalidContent, path,
                "the DEM has no geotransform (a georeferenced raster is expected)");
  if (!GDALInvGeoTransform(raster->gt, raster->inv_gt))
    throw Error(ErrorKind::InvalidContent, path, "the DEM's geotransform is not invertible");
  OGRSpatialReferenceH srs = GDALGetSpatialRef(ds);
  if (!srs)
    throw Error(ErrorKind::InvalidContent, path,
                "the DEM has no CRS (expected e.g. EPSG:4326 or a UTM zone)");
  char* wkt = nullptr;
  const char* wkt_options[] = {"FORMAT=WKT2_2019", nullptr};
  const OGRErr exported = OSRExportToWktEx(srs, &wkt, wkt_options);
  const detail::CplCharPtr owned_wkt(wkt);
  if (exported != OGRERR_NONE || !wkt)
    throw Error(ErrorKind::Unsupported, path, "cannot export the DEM's CRS as WKT");
  raster->crs_wkt = wkt;

  raster->width = GDALGetRasterXSize(ds);
  raster->height = GDALGetRasterYSize(ds);
  GDALRasterBandH band = GDALGetRasterBand(ds, options_.band);
  int has_nodata = 0;
  raster->nodata = GDALGetRasterNoDataValue(band, &has_nodata);
  raster->has_nodata = has_nodata != 0;
  if (options_.nodata) {
    raster->nodata = *options_.nodata;
    raster->has_nodata = true;
  }
  int has_scale = 0, has_offset = 0;
  const double scale = GDALGetRasterScale(band, &has_scale);
  const double offset = GDALGetRasterOffset(band, &has_offset);
  if (has_scale) raster->scale = scale;
  if (has_offset) raster->offset = offset;
  raster->single =
      fits_in_float(GDALGetRasterDataType(band)) && raster->scale == 1.0 && raster->offset == 0.0;
  const std::size_t cells = static_cast<std::size_t>(raster->width) * raster->height;
  const std::size_t bytes = cells * (raster->single ? sizeof(float) : sizeof(double));
  if (bytes <= kResidentBytes) {
    // Read whole: exact height bounds, no lock to sample it.
    bool read = false;
    try {
      if (raster->single) {
        raster->f.resize(cells);
        read = read_window(band, *raster, 0, 0, raster->width, raster->height, raster->f.data(),
                           raster->width);
      } else {
        raster->d.resize(cells);
        read = read_window(band, *raster, 0, 0, raster->width, raster->height, raster->d.data(),
                           raster->width);
      }
    } catch (const std::bad_alloc&) {
      throw Error(ErrorKind::Io, path,
                  "out of memory while reading the DEM whole: " + std::to_string(raster->width) +
                      " x " + std::to_string(raster->height) + " pixels of " +
                      std::to_string(raster->single ? sizeof(float) : sizeof(double)) +
                      " bytes need " + std::to_string(bytes) + " bytes (" +
                      std::to_string((bytes + (1u << 20) - 1) >> 20) +
                      " MiB); free that much memory, or cut the DEM to the area needed "
                      "(gdal_translate -projwin)");
    }
    if (!read)
      throw Error(
          ErrorKind::Io, path,
          "cannot read band " + std::to_string(options_.band) + ": " + CPLGetLastErrorMsg());
    double lo = INFINITY, hi = -INFINITY;
    auto bounds = [&](const auto& values) {
      for (const auto v : values)
        if (v == v)
          lo = std::min(lo, static_cast<double>(v)), hi = std::max(hi, static_cast<double>(v));
    };
    if (raster->single)
      bounds(raster->f);
    else
      bounds(raster->d);
    if (lo <= hi) {
      raster->valid_min = lo;
      raster->valid_max = hi;
    }
  } else {
    // Tiled: the band's own bounds when it states them, else GDAL's
    // approximate ones widened (a sampled minimum and maximum can miss a peak).
    int has_min = 0, has_max = 0;
    double lo = GDALGetRasterMinimum(band, &has_min), hi = GDALGetRasterMaximum(band, &has_max);
    if (!(has_min && has_max)) {
      double mm[2] = {kNaN, kNaN};
      if (GDALComputeRasterMinMax(band, TRUE, mm) == CE_None && mm[0] <= mm[1]) {
        const double margin = 0.25 * (mm[1] - mm[0]) + 10.0;
        lo = mm[0] - margin;
        hi = mm[1] + margin;
      } else {
        lo = hi = kNaN;
      }
    }
    lo = raster->convert(lo);
    hi = raster->convert(hi);
    if (lo <= hi) {
      raster->valid_min = lo;
      raster->valid_max = hi;
    } else if (hi < lo) {
      raster->valid_min = hi;  // a negative scale
      raster->valid_max = lo;
    }
  }
  return raster;
}

// The rasters of the Dems alive, by file and what the raster depends on
// (band, nodata) and the file's size and time: Dems of one DEM (rfm ortho's,
// its warp transformer's, the terrain approximation's) read it once.
std::shared_ptr<const Dem::Raster> shared_raster(const std::string& path,
                                                 const DemOptions& options) {
  VSIStatBufL st;
  if (VSIStatL(path.c_str(), &st) != 0 || !VSI_ISREG(st.st_mode))
    return read_raster(path, options);  // not a plain file: nothing to tell a change by
  std::string key = path + '\n' + std::to_string(options.band) + '\n' +
                    std::to_string(static_cast<long long>(st.st_size)) + '\n' +
                    std::to_string(static_cast<long long>(st.st_mtime));
#if defined(__linux__)
  key += '.' + std::to_string(static_cast<long long>(st.st_mtim.tv_nsec));
#endif
  if (options.nodata) key += '\n' + std::to_string(*options.nodata);
  static std::mutex mutex;
  static std::map<std::string, std::weak_ptr<const Dem::Raster>> rasters;
  {
    const std::lock_guard<std::mutex> lock(mutex);
    const auto it = rasters.find(key);
    if (it != rasters.end())
      if (std::shared_ptr<const Dem::Raster> r = it->second.lock()) return r;
  }
  std::shared_ptr<const Dem::Raster> r = read_raster(path, options);
  const std::lock_guard<std::mutex> lock(mutex);
  for (auto it = rasters.begin(); it != rasters.end();)
    it = it->second.expired() ? rasters.erase(it) : std::next(it);
  rasters[key] = r;
  return r;
}

}  // namespace

Dem::Dem(const std::string& path, DemOptions options) : path_(path), options_(std::move(options)) {
  static const GdalInit gdal_init;
  raster_ = shared_raster(path, options_);
  // Reuse the clone path for PROJ and the tile cache: one code path builds them.
  Dem tmp(*this, 0);
  state_ = std::move(tmp.state_);
  converts_vertical_ = tmp.converts_vertical_;
  geographic_ = tmp.geographic_;
  projects_ = tmp.projects_;
  locks_ = tmp.locks_;
  min_height_ = tmp.min_height_;
  max_height_ = tmp.max_height_;
}

Dem::Dem(const Dem& from, int /*clone tag*/)
    : path_(from.path_),
      options_(from.options_),
      raster_(from.raster_),
      state_(std::make_unique<State>()) {
  const Raster& r = *raster_;
  PJ_CONTEXT* ctx = state_->ctx;
  PjPtr crs(proj_create(ctx, r.crs_wkt.c_str()));
  if (!crs)
    throw Error(ErrorKind::Unsupported, path_,
                "PROJ cannot read the DEM's CRS: " + proj_error(ctx));
  PjPtr horizontal_crs;
  const bool compound = proj_get_type(crs.get()) == PJ_TYPE_COMPOUND_CRS;
  horizontal_crs.reset(compound ? proj_crs_get_sub_crs(ctx, crs.get(), 0)
                                : proj_clone(ctx, crs.get()));
  if (!horizontal_crs) throw Error(ErrorKind::Unsupported, path_, "PROJ: " + proj_error(ctx));
  const PJ_TYPE htype = proj_get_type(horizontal_crs.get());
  geographic_ = htype == PJ_TYPE_GEOGRAPHIC_2D_CRS || htype == PJ_TYPE_GEOGRAPHIC_3D_CRS;
  {
    PjPtr wgs84(proj_create(ctx, "EPSG:4326"));
    // WGS84 lon/lat itself (any axis order): the geotransform alone maps it.
    projects_ =
        !(wgs84 && proj_is_equivalent_to_with_ctx(ctx, horizontal_crs.get(), wgs84.get(),
                                                  PJ_COMP_EQUIVALENT_EXCEPT_AXIS_ORDER_GEOGCRS));
    PjPtr op(
        proj_create_crs_to_crs_from_pj(ctx, wgs84.get(), horizontal_crs.get(), nullptr, nullptr));
    if (!op)
      throw Error(ErrorKind::Unsupported, path_,
                  "PROJ cannot transform WGS84 lon/lat to the DEM's CRS: " + proj_error(ctx));
    state_->horizontal.reset(proj_normalize_for_visualization(ctx, op.get()));
    if (!state_->horizontal) throw Error(ErrorKind::Unsupported, path_, "PROJ: " + proj_error(ctx));
  }

  // The DEM's extent in lon/lat: the area of interest for the vertical
  // transformation and the region where the height bounds are evaluated.
  double area[4] = {INFINITY, INFINITY, -INFINITY, -INFINITY};
  std::vector<std::array<double, 2>> probe;  // DEM map coordinates
  for (int i = 0; i <= 8; ++i)
    for (int j = 0; j <= 8; ++j) {
      const double px = r.width * i / 8.0, py = r.height * j / 8.0;
      probe.push_back(
          {r.gt[0] + px * r.gt[1] + py * r.gt[2], r.gt[3] + px * r.gt[4] + py * r.gt[5]});
    }
  for (const auto& m : probe) {
    PJ_COORD c = proj_coord(m[0], m[1], 0, 0);
    c = proj_trans(state_->horizontal.get(), PJ_INV, c);
    if (!std::isfinite(c.xy.x) || !std::isfinite(c.xy.y)) continue;
    area[0] = std::min(area[0], c.xy.x);
    area[1] = std::min(area[1], c.xy.y);
    area[2] = std::max(area[2], c.xy.x);
    area[3] = std::max(area[3], c.xy.y);
  }
  if (!(area[0] <= area[2])) area[0] = kNaN;

  PjPtr vertical_source;
  if (!options_.assume_ellipsoidal) {
    if (!options_.vertical_crs.empty()) {
      PjPtr vert(proj_create(ctx, options_.vertical_crs.c_str()));
      if (!vert || proj_get_type(vert.get()) != PJ_TYPE_VERTICAL_CRS)
        throw Error(ErrorKind::Usage, ErrorLocation(path_).with_option("DemOptions.vertical_crs"),
                    "vertical CRS '" + options_.vertical_crs +
                        "' is not a vertical CRS PROJ knows (e.g. EPSG:5773)");
      vertical_source.reset(proj_create_compound_crs(ctx, "DEM", horizontal_crs.get(), vert.get()));
    } else if (compound) {
      vertical_source = std::move(crs);
    }
  }
  double n_lo = 0.0, n_hi = 0.0;
  if (vertical_source) {
    state_->vertical = make_vertical_operation(ctx, vertical_source.get(), path_, area);
    converts_vertical_ = true;
    // Range of the vertical shift over the DEM (geoids are smooth; a 9x9
    // probe plus a metre of margin bounds it).
    n_lo = INFINITY;
    n_hi = -INFINITY;
    for (const auto& m : probe) {
      PJ_COORD c = proj_trans(state_->vertical.get(), PJ_FWD, proj_coord(m[0], m[1], 0, 0));
      if (!std::isfinite(c.xyz.z) || std::fabs(c.xyz.z) > 1e5) continue;
      n_lo = std::min(n_lo, c.xyz.z);
      n_hi = std::max(n_hi, c.xyz.z);
    }
    if (!(n_lo <= n_hi)) n_lo = n_hi = 0.0;
    n_lo -= 1.0;
    n_hi += 1.0;
  }
  min_height_ = r.valid_min + n_lo;
  max_height_ = r.valid_max + n_hi;
  if (options_.fallback_height) {
    if (std::isnan(min_height_)) min_height_ = max_height_ = *options_.fallback_height;
    min_height_ = std::min(min_height_, *options_.fallback_height);
    max_height_ = std::max(max_height_, *options_.fallback_height);
  }

  if (!r.resident()) {
    // Its own dataset: GDAL datasets are not thread-safe.
    state_->dataset = detail::own_dataset(GDALOpen(path_.c_str(), GA_ReadOnly));
    if (!state_->dataset)
      throw Error(detail::open_failure_kind(path_), path_,
                  "cannot open the DEM with GDAL: " + std::string(CPLGetLastErrorMsg()));
    state_->band = GDALGetRasterBand(detail::handle_of(state_->dataset), options_.band);
    const std::size_t tile_bytes =
        static_cast<std::size_t>(kTile) * kTile * (r.single ? sizeof(float) : sizeof(double));
    state_->slots.resize(std::max<std::size_t>(16, kCacheBytes / tile_bytes));
    state_->slot_of.assign(static_cast<std::size_t>(r.tiles_x()) * r.tiles_y(), -1);
  }
  locks_ = projects_ || converts_vertical_ || !r.resident();
}

Dem::~Dem() = default;

std::unique_ptr<Dem> Dem::clone() const {
  return std::unique_ptr<Dem>(new Dem(*this, 0));
}

int Dem::width() const {
  return raster_->width;
}
int Dem::height() const {
  return raster_->height;
}

namespace {

// A lock of the State's mutex when the Dem needs one.
std::unique_lock<std::mutex> guard(std::mutex& m, bool needed) {
  return needed ? std::unique_lock<std::mutex>(m) : std::unique_lock<std::mutex>();
}

}  // namespace

bool Dem::map_to_pixel(double mx, double my, double& x, double& y) const {
  if (!std::isfinite(mx) || !std::isfinite(my) || mx == HUGE_VAL) return false;
  const Raster& r = *raster_;
  const double* ig = r.inv_gt;
  x = ig[0] + mx * ig[1] + my * ig[2];
  y = ig[3] + mx * ig[4] + my * ig[5];
  if (geographic_ && !(x >= 0.0 && x <= r.width)) {
    // The same longitude 360 degrees east or west, when that is inside.
    for (const double shift : {360.0, -360.0}) {
      const double wx = ig[0] + (mx + shift) * ig[1] + my * ig[2];
      const double wy = ig[3] + (mx + shift) * ig[4] + my * ig[5];
      if (wx >= 0.0 && wx <= r.width && wy >= 0.0 && wy <= r.height) {
        x = wx;
        y = wy;
        break;
      }
    }
  }
  return true;
}

bool Dem::to_pixel_unlocked(double lon, double lat, double& x, double& y) const {
  if (!projects_) return map_to_pixel(lon, lat, x, y);
  const PJ_COORD c = proj_trans(state_->horizontal.get(), PJ_FWD, proj_coord(lon, lat, 0, 0));
  return map_to_pixel(c.xy.x, c.xy.y, x, y);
}

bool Dem::to_pixel(double lon, double lat, double& x, double& y) const {
  const auto lock = guard(state_->mutex, projects_);
  return to_pixel_unlocked(lon, lat, x, y);
}

namespace {

// Keys' cubic convolution kernel weights (a = -0.5) for a fraction t in [0,1).
inline void keys_weights(double t, double w[4]) {
  const double a = -0.5;
  auto near = [a](double s) { return ((a + 2) * s - (a + 3)) * s * s + 1; };       // |s| <= 1
  auto far = [a](double s) { return ((a * s - 5 * a) * s + 8 * a) * s - 4 * a; };  // 1<|s|<2
  w[0] = far(1 + t);
  w[1] = near(t);
  w[2] = near(1 - t);
  w[3] = far(2 - t);
}

// Bilinear between cell centres; in the outer half pixel the edge value is
// held. NaN where a cell has no data.
template <typename Cells>
inline double bilinear(const Cells& at, int width, int height, double fx, double fy) {
  int i0 = static_cast<int>(std::floor(fx)), j0 = static_cast<int>(std::floor(fy));
  double tx = fx - i0, ty = fy - j0;
  if (i0 < 0) i0 = 0, tx = 0.0;
  if (i0 >= width - 1) i0 = width - 1, tx = 0.0;
  if (j0 < 0) j0 = 0, ty = 0.0;
  if (j0 >= height - 1) j0 = height - 1, ty = 0.0;
  const int i1 = tx > 0.0 ? i0 + 1 : i0, j1 = ty > 0.0 ? j0 + 1 : j0;
  const double v00 = at(i0, j0), v10 = at(i1, j0), v01 = at(i0, j1), v11 = at(i1, j1);
  return (1 - ty) * ((1 - tx) * v00 + tx * v10) + ty * ((1 - tx) * v01 + tx * v11);
}

// Keys cubic on the 4 x 4 cells around (fx, fy); cells beyond the edge are
// extrapolated linearly from the two nearest rows/columns, so that a plane is
// reproduced up to the edge.
template <typename Cells>
double cubic(const Cells& at, int width, int height, double fx, double fy) {
  const int i0 = static_cast<int>(std::floor(fx)), j0 = static_cast<int>(std::floor(fy));
  double wx[4], wy[4];
  keys_weights(fx - i0, wx);
  keys_weights(fy - j0, wy);
  auto extend = [](int k, int n, int& near_k, int& next_k, double& f) {
    // v(k) = v(near_k) + f * (v(near_k) - v(next_k))
    if (k < 0) {
      near_k = 0, next_k = 1, f = static_cast<double>(-k);
    } else if (k > n - 1) {
      near_k = n - 1, next_k = n - 2, f = static_cast<double>(k - (n - 1));
    } else {
      near_k = next_k = k, f = 0.0;
    }
  };
  auto value = [&](int i, int j) {
    int ia = 0, ib = 0, ja = 0, jb = 0;
    double fi = 0.0, fj = 0.0;
    extend(i, width, ia, ib, fi);
    extend(j, height, ja, jb, fj);
    auto along_x = [&](int jj) {
      const double va = at(ia, jj);
      return fi == 0.0 ? va : va + fi * (va - at(ib, jj));
    };
    const double va = along_x(ja);
    return fj == 0.0 ? va : va + fj * (va - along_x(jb));
  };
  double acc = 0.0;
  for (int dj = 0; dj < 4; ++dj) {
    double row_acc = 0.0;
    for (int di = 0; di < 4; ++di) row_acc += wx[di] * value(i0 - 1 + di, j0 - 1 + dj);
    acc += wy[dj] * row_acc;
  }
  return acc;
}

template <typename Cells>
DemSample interpolate(const Cells& at, int width, int height, bool use_cubic, double x, double y) {
  // Pixel-centre convention: value (i, j) sits at (i + 0.5, j + 0.5).
  DemSample s;
  s.height = kNaN;
  if (!(x >= 0.0 && x <= width && y >= 0.0 && y <= height)) {
    s.status = DemStatus::Outside;
    return s;
  }
  const double fx = x - 0.5, fy = y - 0.5;
  double v = bilinear(at, width, height, fx, fy);
  if (!std::isfinite(v)) {
    s.status = DemStatus::NoData;
    return s;
  }
  if (use_cubic && width >= 2 && height >= 2) {
    const double c = cubic(at, width, height, fx, fy);
    if (std::isfinite(c)) v = c;  // else keep bilinear (no data among the 16)
  }
  s.height = v;
  s.status = DemStatus::Ok;
  return s;
}

// Bilinear heights of a whole-read DEM at many pixel positions: the values
// of interpolate() (bilinear) and of the fallback height, in one loop without
// a call or a branch on the storage per point (the warp asks for rows).
template <typename T>
void bilinear_points_scalar(const T* v, int width, int height, std::size_t n, const double* x,
                            const double* y, double fallback, double* out) {
  const ResidentCells<T> at{v, width};
  for (std::size_t i = 0; i < n; ++i) {
    const double px = x[i], py = y[i];
    double h = kNaN;
    if (px >= 0.0 && px <= width && py >= 0.0 && py <= height)  // false for NaN
      h = bilinear(at, width, height, px - 0.5, py - 0.5);
    out[i] = std::isfinite(h) ? h : fallback;
  }
}

#if RFM_HAVE_X86_DISPATCH
#define RFM_AVX2_NO_FMA __attribute__((target("avx2")))
// The same on 4 points at once (AVX2 gathers). The operations and their order
// are bilinear()'s, without FMA (target "avx2" only), so every height is
// bit-identical to the scalar loop's. Cell indices are 32-bit: callers keep
// larger rasters on the scalar loop.
RFM_AVX2_NO_FMA inline __m256d gather_cells(const float* v, __m128i index) {
  // The masked forms: GCC 12 warns that the plain ones read an undefined register.
  const __m128 all = _mm_castsi128_ps(_mm_set1_epi32(-1));
  return _mm256_cvtps_pd(_mm_mask_i32gather_ps(_mm_setzero_ps(), v, index, all, 4));
}
RFM_AVX2_NO_FMA inline __m256d gather_cells(const double* v, __m128i index) {
  const __m256d all = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));
  return _mm256_mask_i32gather_pd(_mm256_setzero_pd(), v, index, all, 8);
}

// One axis of bilinear(): the clamped cell, its weight, the next cell.
RFM_AVX2_NO_FMA inline void bilinear_axis(__m256d f, __m256d last, __m256d& c0, __m256d& c1,
                                          __m256d& t) {
  const __m256d zero = _mm256_setzero_pd();
  c0 = _mm256_floor_pd(f);
  t = _mm256_sub_pd(f, c0);
  const __m256d below = _mm256_cmp_pd(c0, zero, _CMP_LT_OQ);
  c0 = _mm256_blendv_pd(c0, zero, below);
  t = _mm256_blendv_pd(t, zero, below);
  const __m256d beyond = _mm256_cmp_pd(c0, last, _CMP_GE_OQ);
  c0 = _mm256_blendv_pd(c0, last, beyond);
  t = _mm256_blendv_pd(t, zero, beyond);
  c1 = _mm256_blendv_pd(c0, _mm256_add_pd(c0, _mm256_set1_pd(1.0)),
                        _mm256_cmp_pd(t, zero, _CMP_GT_OQ));
}

// Cell (i, j)'s index j * width + i, exact in double below 2^31.
RFM_AVX2_NO_FMA inline __m128i cell_index(__m256d i, __m256d j, __m256d width) {
  return _mm256_cvttpd_epi32(_mm256_add_pd(_mm256_mul_pd(j, width), i));
}

// Do the four lanes of each index vector name one cell?
RFM_AVX2_NO_FMA inline bool same_cells(__m128i a, __m128i b, __m128i c, __m128i d) {
  const auto lane0 = [](__m128i k, __m128i all) {
    return _mm_and_si128(all, _mm_cmpeq_epi32(k, _mm_shuffle_epi32(k, 0)));
  };
  const __m128i all = lane0(d, lane0(c, lane0(b, lane0(a, _mm_set1_epi32(-1)))));
  return _mm_movemask_epi8(all) == 0xFFFF;
}

template <typename T>
RFM_AVX2_NO_FMA void bilinear_points_avx2(const T* v, int width, int height, std::size_t n,
                                          const double* x, const double* y, double fallback,
                                          double* out) {
  const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0), half = _mm256_set1_pd(0.5);
  const __m256d w = _mm256_set1_pd(width), h = _mm256_set1_pd(height);
  const __m256d last_i = _mm256_set1_pd(width - 1), last_j = _mm256_set1_pd(height - 1);
  const __m256d nan = _mm256_set1_pd(kNaN), fall = _mm256_set1_pd(fallback);
  const __m256d inf = _mm256_set1_pd(HUGE_VAL);
  std::size_t k = 0;
  for (; k + 4 <= n; k += 4) {
    __m256d px = _mm256_loadu_pd(x + k), py = _mm256_loadu_pd(y + k);
    // px >= 0 && px <= width && py >= 0 && py <= height (false for NaN)
    const __m256d inside = _mm256_and_pd(
        _mm256_and_pd(_mm256_cmp_pd(px, zero, _CMP_GE_OQ), _mm256_cmp_pd(px, w, _CMP_LE_OQ)),
        _mm256_and_pd(_mm256_cmp_pd(py, zero, _CMP_GE_OQ), _mm256_cmp_pd(py, h, _CMP_LE_OQ)));
    px = _mm256_and_pd(px, inside);  // outside lanes read cell (0, 0), then NaN
    py = _mm256_and_pd(py, inside);
    __m256d i0, i1, tx, j0, j1, ty;
    bilinear_axis(_mm256_sub_pd(px, half), last_i, i0, i1, tx);
    bilinear_axis(_mm256_sub_pd(py, half), last_j, j0, j1, ty);
    const __m128i k00 = cell_index(i0, j0, w), k10 = cell_index(i1, j0, w);
    const __m128i k01 = cell_index(i0, j1, w), k11 = cell_index(i1, j1, w);
    __m256d v00, v10, v01, v11;
    if (same_cells(k00, k10, k01, k11)) {
      // All four points in one DEM cell (along a warp row, the usual case
      // when output pixels are smaller than DEM cells): four loads instead of
      // four gathers, the same values.
      v00 = _mm256_set1_pd(static_cast<double>(v[_mm_cvtsi128_si32(k00)]));
      v10 = _mm256_set1_pd(static_cast<double>(v[_mm_cvtsi128_si32(k10)]));
      v01 = _mm256_set1_pd(static_cast<double>(v[_mm_cvtsi128_si32(k01)]));
      v11 = _mm256_set1_pd(static_cast<double>(v[_mm_cvtsi128_si32(k11)]));
    } else {
      v00 = gather_cells(v, k00), v10 = gather_cells(v, k10);
      v01 = gather_cells(v, k01), v11 = gather_cells(v, k11);
    }
    const __m256d sx = _mm256_sub_pd(one, tx), sy = _mm256_sub_pd(one, ty);
    const __m256d a = _mm256_add_pd(_mm256_mul_pd(sx, v00), _mm256_mul_pd(tx, v10));
    const __m256d b = _mm256_add_pd(_mm256_mul_pd(sx, v01), _mm256_mul_pd(tx, v11));
    __m256d r = _mm256_add_pd(_mm256_mul_pd(sy, a), _mm256_mul_pd(ty, b));
    r = _mm256_blendv_pd(nan, r, inside);
    // isfinite(r): |r| < inf (false for NaN)
    const __m256d abs = _mm256_andnot_pd(_mm256_set1_pd(-0.0), r);
    _mm256_storeu_pd(out + k, _mm256_blendv_pd(fall, r, _mm256_cmp_pd(abs, inf, _CMP_LT_OQ)));
  }
  bilinear_points_scalar(v, width, height, n - k, x + k, y + k, fallback, out + k);
}
#endif

template <typename T>
void bilinear_points(const T* v, int width, int height, std::size_t n, const double* x,
                     const double* y, double fallback, double* out) {
#if RFM_HAVE_X86_DISPATCH
  static const bool avx2 = simd::level() != simd::Level::Baseline;
  if (avx2 && static_cast<double>(width) * height < 2147483647.0)
    return bilinear_points_avx2(v, width, height, n, x, y, fallback, out);
#endif
  bilinear_points_scalar(v, width, height, n, x, y, fallback, out);
}

}  // namespace

// Whole-read, bilinear, no vertical conversion, no status wanted: the batch
// samplers' fast path (no lock is needed, nothing shared is written).
bool Dem::batch_bilinear(std::size_t n, const double* x, const double* y, double* height,
                         const DemStatus* status) const {
  const Raster& r = *raster_;
  if (status || converts_vertical_ || options_.interpolation != DemInterpolation::Bilinear ||
      !r.resident())
    return false;
  const double fallback = options_.fallback_height ? *options_.fallback_height : kNaN;
  if (!r.f.empty())
    bilinear_points(r.f.data(), r.width, r.height, n, x, y, fallback, height);
  else
    bilinear_points(r.d.data(), r.width, r.height, n, x, y, fallback, height);
  return true;
}

DemSample Dem::sample_raw(double x, double y) const {
  const Raster& r = *raster_;
  const bool use_cubic = options_.interpolation == DemInterpolation::Cubic;
  if (!r.f.empty())
    return interpolate(ResidentCells<float>{r.f.data(), r.width}, r.width, r.height, use_cubic, x,
                       y);
  if (!r.d.empty())
    return interpolate(ResidentCells<double>{r.d.data(), r.width}, r.width, r.height, use_cubic, x,
                       y);
  if (r.single)
    return interpolate(TiledCells<float>{r, *state_, path_}, r.width, r.height, use_cubic, x, y);
  return interpolate(TiledCells<double>{r, *state_, path_}, r.width, r.height, use_cubic, x, y);
}

DemSample Dem::sample_pixel_unlocked(double x, double y) const {
  DemSample s;
  s.height = kNaN;
  if (!std::isfinite(x) || !std::isfinite(y)) {
    s.status = DemStatus::Outside;
  } else {
    s = sample_raw(x, y);
    if (s.status == DemStatus::Ok && converts_vertical_) {
      const double* g = raster_->gt;
      const double mx = g[0] + x * g[1] + y * g[2], my = g[3] + x * g[4] + y * g[5];
      const PJ_COORD c =
          proj_trans(state_->vertical.get(), PJ_FWD, proj_coord(mx, my, s.height, 0));
      if (!std::isfinite(c.xyz.z) || c.xyz.z == HUGE_VAL) {
        s.height = kNaN;
        s.status = DemStatus::NoData;  // the geoid grid does not cover the point
      } else {
        s.height = c.xyz.z;
      }
    }
  }
  if (!s.ok() && options_.fallback_height) {
    s.height = *options_.fallback_height;
    s.status = DemStatus::Fallback;
  }
  return s;
}

DemSample Dem::sample_pixel(double x, double y) const {
  const auto lock = guard(state_->mutex, locks_);
  return sample_pixel_unlocked(x, y);
}

DemSample Dem::sample(double lon, double lat) const {
  const auto lock = guard(state_->mutex, locks_);
  double x = 0, y = 0;
  if (!std::isfinite(lon) || !std::isfinite(lat) || !to_pixel_unlocked(lon, lat, x, y))
    x = y = kNaN;
  return sample_pixel_unlocked(x, y);
}

void Dem::sample_pixels(std::size_t n, const double* x, const double* y, double* height,
                        DemStatus* status) const {
  if (batch_bilinear(n, x, y, height, status)) return;
  const auto lock = guard(state_->mutex, locks_);
  for (std::size_t i = 0; i < n; ++i) {
    const DemSample s = sample_pixel_unlocked(x[i], y[i]);
    height[i] = s.ok() ? s.height : kNaN;
    if (status) status[i] = s.status;
  }
}

void Dem::sample(std::size_t n, const double* lon, const double* lat, double* height,
                 DemStatus* status) const {
  // The lock guards PROJ and the tile cache; the fast path reads neither
  // but the PROJ objects.
  const bool fast = !status && !converts_vertical_ &&
                    options_.interpolation == DemInterpolation::Bilinear && raster_->resident();
  const auto lock = guard(state_->mutex, locks_);
  // Chunks on the stack: PROJ transforms each with one proj_trans_generic.
  constexpr std::size_t kChunk = 256;
  double mx[kChunk], my[kChunk], px[kChunk], py[kChunk];
  for (std::size_t start = 0; start < n; start += kChunk) {
    const std::size_t m = std::min(kChunk, n - start);
    for (std::size_t k = 0; k < m; ++k) {
      const double lo = lon[start + k], la = lat[start + k];
      const bool finite = std::isfinite(lo) && std::isfinite(la);
      mx[k] = finite ? lo : HUGE_VAL;
      my[k] = finite ? la : HUGE_VAL;
    }
    if (projects_)
      proj_trans_generic(state_->horizontal.get(), PJ_FWD, mx, sizeof(double), m, my,
                         sizeof(double), m, nullptr, 0, 0, nullptr, 0, 0);
    if (fast) {
      // map_to_pixel() without branches; points outside the raster of a
      // geographic DEM (the longitude wrap) go through it again.
      const double* ig = raster_->inv_gt;
      const double width = raster_->width;
      bool wrap = false;
      for (std::size_t k = 0; k < m; ++k) {
        const double a = mx[k], b = my[k];
        const bool finite = std::isfinite(a) && std::isfinite(b);
        const double x = ig[0] + a * ig[1] + b * ig[2];
        const double y = ig[3] + a * ig[4] + b * ig[5];
        wrap |= finite && !(x >= 0.0 && x <= width);
        px[k] = finite ? x : kNaN;
        py[k] = finite ? y : kNaN;
      }
      if (wrap && geographic_)
        for (std::size_t k = 0; k < m; ++k)
          if (!map_to_pixel(mx[k], my[k], px[k], py[k])) px[k] = py[k] = kNaN;
      batch_bilinear(m, px, py, height + start, status);
      continue;
    }
    for (std::size_t k = 0; k < m; ++k) {
      double x = kNaN, y = kNaN;
      if (!map_to_pixel(mx[k], my[k], x, y)) x = y = kNaN;
      const DemSample s = sample_pixel_unlocked(x, y);
      height[start + k] = s.ok() ? s.height : kNaN;
      if (status) status[start + k] = s.status;
    }
  }
}

}  // namespace rfm
