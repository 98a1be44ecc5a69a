#include "rfm/fit/terrain_independent_points.hpp"

#include <proj.h>
#include <proj_experimental.h>  // proj_crs_promote_to_3D

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>

#include "rfm/terrain/dem.hpp"
#include "rfm/util/error.hpp"
#include "util/proj_handles.hpp"

namespace rfm {

namespace {

using ContextPtr = detail::ProjContextPtr;
using detail::PjPtr;
using detail::proj_error;

// A PROJ transformation from a model CRS (promoted to 3D, so that Z is the
// ellipsoidal height) to another CRS, axes in lon/lat (easting/northing)
// order.
class Transformation {
 public:
  Transformation(const std::string& model_crs, const std::string& target,
                 const ErrorLocation& where)
      : ctx_(proj_context_create()) {
    PjPtr src(proj_create(ctx_.get(), model_crs.c_str()));
    PjPtr dst(proj_create(ctx_.get(), target.c_str()));
    if (!src || !dst)
      throw Error(ErrorKind::Unsupported, where,
                  "PROJ cannot read the CRS (" + proj_error(ctx_.get()) + ")");
    if (proj_get_type(src.get()) == PJ_TYPE_PROJECTED_CRS) {
      PjPtr src3d(proj_crs_promote_to_3D(ctx_.get(), nullptr, src.get()));
      if (src3d) src = std::move(src3d);
    }
    PjPtr op(proj_create_crs_to_crs_from_pj(ctx_.get(), src.get(), dst.get(), nullptr, nullptr));
    if (!op)
      throw Error(
          ErrorKind::Unsupported, where,
          "PROJ finds no transformation from '" + model_crs + "' (" + proj_error(ctx_.get()) + ")");
    op_.reset(proj_normalize_for_visualization(ctx_.get(), op.get()));
    if (!op_)
      throw Error(ErrorKind::Unsupported, where,
                  "PROJ cannot normalize the axis order (" + proj_error(ctx_.get()) + ")");
    where_ = where;
  }

  std::array<double, 3> forward(double x, double y, double z) const { return run(PJ_FWD, x, y, z); }
  std::array<double, 3> inverse(double x, double y, double z) const { return run(PJ_INV, x, y, z); }

 private:
  std::array<double, 3> run(PJ_DIRECTION dir, double x, double y, double z) const {
    PJ_COORD c = proj_coord(x, y, z, 0.0);
    proj_errno_reset(op_.get());
    const PJ_COORD r = proj_trans(op_.get(), dir, c);
    if (!std::isfinite(r.xyzt.x) || !std::isfinite(r.xyzt.y) || r.xyzt.x == HUGE_VAL)
      throw Error(ErrorKind::Numerical, where_,
                  "PROJ cannot transform the point (" + std::to_string(x) + ", " +
                      std::to_string(y) + ", " + std::to_string(z) + ")");
    return {r.xyzt.x, r.xyzt.y, r.xyzt.z};
  }

  ContextPtr ctx_;
  PjPtr op_;
  ErrorLocation where_;
};

// The DEM as the terrain-independent points need it, seen from the sensor
// model's CRS. The heights come from rfm::Dem, the reader of rfm ortho and
// of the GCP readers, so that every command reads a DEM alike: a vertical
// datum (a compound CRS, or DemOptions::vertical_crs) is converted to
// ellipsoidal heights, the RFM's height reference.
class ModelCrsDem {
 public:
  ModelCrsDem(const std::string& path, const DemOptions& options, const CartesianCrs& model_crs)
      : dem_(path, options),
        to_wgs84_(model_crs.definition, "EPSG:4979",
                  ErrorLocation().with_item("CRS " + model_crs.definition + " -> EPSG:4979")) {}

  /// DEM pixel/line (GDAL convention) of a model-CRS point.
  std::array<double, 2> pixel_of(const CartesianPoint& p) const {
    const std::array<double, 3> g = to_wgs84_.forward(p.x, p.y, p.z);
    double x = 0.0, y = 0.0;
    if (!dem_.to_pixel(g[0], g[1], x, y))
      throw Error(ErrorKind::Numerical, path(),
                  "PROJ cannot transform the ground point (" + std::to_string(g[0]) + ", " +
                      std::to_string(g[1]) + ") to the DEM's CRS");
    return {x, y};
  }

  /// The ellipsoidal height of the DEM under a model-CRS point (rfm::Dem's
  /// bilinear interpolation between pixel centres). Throws outside the DEM
  /// or where it has no data.
  double height_under(const CartesianPoint& p) const {
    const std::array<double, 3> g = to_wgs84_.forward(p.x, p.y, p.z);
    const DemSample s = dem_.sample(g[0], g[1]);
    if (s.ok()) return s.height;
    if (s.status == DemStatus::Outside)
      throw Error(ErrorKind::Numerical, path(),
                  "the DEM does not cover the ground point (" + std::to_string(p.x) + ", " +
                      std::to_string(p.y) + ", " + std::to_string(p.z) +
                      "); expected a DEM covering the image footprint");
    throw Error(ErrorKind::Numerical, path(),
                "the DEM has no data at the ground point (" + std::to_string(p.x) + ", " +
                    std::to_string(p.y) + ")");
  }

  /// Min and max of the valid heights at the pixel centres of a pixel box
  /// (clamped to the raster).
  HeightRange range_in(double c0, double c1, double r0, double r1) const {
    const int width = dem_.width(), height = dem_.height();
    if (c1 < 0.0 || r1 < 0.0 || c0 > width || r0 > height || c0 < -0.5 || r0 < -0.5 ||
        c1 > width + 0.5 || r1 > height + 0.5)
      throw Error(ErrorKind::Numerical, path(),
                  "the DEM does not cover the image footprint (DEM pixels " + std::to_string(c0) +
                      ".." + std::to_string(c1) + " x " + std::to_string(r0) + ".." +
                      std::to_string(r1) + " of " + std::to_string(width) + " x " +
                      std::to_string(height) + ")");
    const int i0 = std::max(0, static_cast<int>(std::floor(c0 - 0.5)));
    const int i1 = std::min(width - 1, static_cast<int>(std::ceil(c1 + 0.5)));
    const int j0 = std::max(0, static_cast<int>(std::floor(r0 - 0.5)));
    const int j1 = std::min(height - 1, static_cast<int>(std::ceil(r1 + 0.5)));
    HeightRange r{std::numeric_limits<double>::infinity(),
                  -std::numeric_limits<double>::infinity()};
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const DemSample s = dem_.sample_pixel(i + 0.5, j + 0.5);
        if (s.status != DemStatus::Ok) continue;
        r.min = std::min(r.min, s.height);
        r.max = std::max(r.max, s.height);
      }
    if (!(r.min <= r.max))
      throw Error(ErrorKind::InvalidContent, path(),
                  "the DEM has no data across the image footprint");
    return r;
  }

  /// The heights the DEM can return anywhere.
  HeightRange range() const {
    const HeightRange r{dem_.min_height(), dem_.max_height()};
    if (!(r.min <= r.max))
      throw Error(ErrorKind::InvalidContent, path(),
                  "the DEM has no data across the image footprint");
    return r;
  }
  const std::string& path() const { return dem_.path(); }

 private:
  Dem dem_;
  Transformation to_wgs84_;
};

HeightRange footprint_range(const SensorModel& model, const ModelCrsDem& dem) {
  const HeightRange all = dem.range();
  double c0 = std::numeric_limits<double>::infinity(), c1 = -c0, r0 = c0, r1 = -c0;
  const int n = 20;
  try {
    for (double h : {all.min, all.max})
      for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
          const ImagePoint ip{model.width() * double(i) / n, model.height() * double(j) / n};
          const auto px = dem.pixel_of(model.image_to_ground(ip, h));
          c0 = std::min(c0, px[0]), c1 = std::max(c1, px[0]);
          r0 = std::min(r0, px[1]), r1 = std::max(r1, px[1]);
        }
  } catch (const Error& e) {
    throw Error(e.kind(), dem.path(),
                "cannot intersect the image with the DEM's height range [" +
                    std::to_string(all.min) + ", " + std::to_string(all.max) + "] m: " + e.what());
  }
  return dem.range_in(c0, c1, r0, r1);
}

// The height where the image ray of `ip` meets the DEM: a root of
// DEM(ground(h)) - h inside [lo, hi], by the Illinois method.
double ray_dem_height(const SensorModel& model, const ModelCrsDem& dem, const ImagePoint& ip,
                      double lo, double hi) {
  auto phi = [&](double h) { return dem.height_under(model.image_to_ground(ip, h)) - h; };
  double flo = phi(lo), fhi = phi(hi);
  if (flo == 0.0) return lo;
  if (fhi == 0.0) return hi;
  if ((flo < 0.0) == (fhi < 0.0))
    throw Error(ErrorKind::Numerical, dem.path(),
                "the image ray at (" + std::to_string(ip.col) + ", " + std::to_string(ip.row) +
                    ") does not meet the DEM between " + std::to_string(lo) + " and " +
                    std::to_string(hi) + " m");
  int side = 0;
  double h = lo;
  for (int i = 0; i < 200; ++i) {
    h = (lo * fhi - hi * flo) / (fhi - flo);
    const double f = phi(h);
    if (std::abs(f) < 1e-7 || hi - lo < 1e-9) break;
    if ((f < 0.0) == (fhi < 0.0)) {
      hi = h, fhi = f;
      if (side == 1) flo *= 0.5;
      side = 1;
    } else {
      lo = h, flo = f;
      if (side == -1) fhi *= 0.5;
      side = -1;
    }
  }
  return h;
}

// An option of TerrainPointOptions, for errors.
ErrorLocation option(const char* key) {
  return ErrorLocation().with_item("terrain-independent points").with_option(key);
}

void check_grid(const char* key, int value, int minimum) {
  if (value < minimum || value > 1000)
    throw Error(ErrorKind::Usage, option(key),
                "expected an integer in [" + std::to_string(minimum) + ", 1000], got " +
                    std::to_string(value));
}

// The range of the layers: the given heights, else the DEM's across the
// footprint (`dem_footprint`).
HeightRange layer_range(const TerrainPointOptions& options, const ModelCrsDem* dem,
                        const HeightRange& dem_footprint) {
  const int layers = options.layers;
  if (options.heights) {
    const HeightRange r = *options.heights;
    if (!std::isfinite(r.min) || !std::isfinite(r.max))
      throw Error(ErrorKind::Usage, option("heights"), "expected finite heights");
    if (r.max < r.min || (layers > 1 && r.max == r.min))
      throw Error(ErrorKind::Usage, option("heights"),
                  "empty height range [" + std::to_string(r.min) + ", " + std::to_string(r.max) +
                      "] for " + std::to_string(layers) + " layers; expected min < max");
    return r;
  }
  if (!dem)
    throw Error(ErrorKind::Usage, option("heights"), "give a height range (min < max) or a DEM");
  if (layers > 1 && !(dem_footprint.max > dem_footprint.min))
    throw Error(ErrorKind::Usage, ErrorLocation(options.dem_path).with_remedy("heights"),
                "the DEM is flat across the footprint (" + std::to_string(dem_footprint.min) +
                    " m): give a height range for " + std::to_string(layers) + " layers");
  return dem_footprint;
}

// h_k = hmin + k (hmax - hmin) / (L - 1), the last exactly hmax; one layer:
// the middle of the range.
std::vector<double> layer_heights(const HeightRange& r, int layers) {
  std::vector<double> h;
  const double dh = layers > 1 ? (r.max - r.min) / (layers - 1) : 0.0;
  for (int k = 0; k < layers; ++k)
    h.push_back(layers > 1 ? (k == layers - 1 ? r.max : r.min + k * dh) : 0.5 * (r.min + r.max));
  return h;
}

// Makes the points of the two grids, one image point at a time, reporting
// progress over all of them.
class PointMaker {
 public:
  PointMaker(const SensorModel& model, std::size_t total, GDALProgressFunc progress,
             void* progress_data)
      : model_(model), total_(total), progress_(progress), progress_data_(progress_data) {}

  // The image point intersected through the rigorous model, then projected
  // back: a model whose two directions disagree is an error.
  CartesianFitPoint make(const ImagePoint& ip, double height, const std::string& id) {
    CartesianPoint p;
    try {
      p = model_.image_to_ground(ip, height);
      const ImagePoint back = model_.ground_to_image(p);
      if (!(std::hypot(back.col - ip.col, back.row - ip.row) < 1e-6))
        throw Error(ErrorKind::Numerical, {},
                    "rigorous model: ground->image does not return to the image point (" +
                        std::to_string(back.col - ip.col) + ", " +
                        std::to_string(back.row - ip.row) + ") px");
    } catch (const Error& e) {
      // The point that failed, around the model's own error.
      throw Error(
          e.kind(),
          ErrorLocation().with_item("terrain-independent point " + id + " (col " +
                                    std::to_string(ip.col) + ", row " + std::to_string(ip.row) +
                                    ", height " + std::to_string(height) + " m)"),
          e.what());
    }
    ++done_;
    if (progress_ && !progress_(double(done_) / double(total_), "", progress_data_))
      // The caller's progress function asked to stop.
      throw Error(ErrorKind::Usage, {}, "terrain-independent points: interrupted");
    return CartesianFitPoint{p.x, p.y, p.z, ip.col, ip.row, id};
  }

 private:
  const SensorModel& model_;
  std::size_t total_, done_ = 0;
  GDALProgressFunc progress_;
  void* progress_data_;
};

// Control: the G x G grid whose outer points are the image corners, on
// every layer.
CartesianFitPoints control_grid(const SensorModel& model, int g, const std::vector<double>& heights,
                                PointMaker& maker) {
  const double w = model.width(), h = model.height();
  CartesianFitPoints out;
  for (std::size_t k = 0; k < heights.size(); ++k)
    for (int j = 0; j < g; ++j)
      for (int i = 0; i < g; ++i)
        out.push_back(maker.make(
            {w * i / (g - 1), h * j / (g - 1)}, heights[k],
            "c" + std::to_string(j) + "_" + std::to_string(i) + "_h" + std::to_string(k)));
  return out;
}

// Check: the centres of a Gc x Gc partition, at the DEM height under each
// or, without a DEM, at the middles between adjacent layers in turn.
CartesianFitPoints check_grid_points(const SensorModel& model, int gc,
                                     const std::vector<double>& heights, const ModelCrsDem* dem,
                                     const HeightRange& dem_footprint, PointMaker& maker) {
  const double w = model.width(), h = model.height();
  const int layers = static_cast<int>(heights.size());
  const double half_gap =
      layers > 1 ? 0.5 * ((heights.back() - heights.front()) / (layers - 1)) : 0.0;
  CartesianFitPoints out;
  for (int j = 0; j < gc; ++j)
    for (int i = 0; i < gc; ++i) {
      const ImagePoint ip{w * (i + 0.5) / gc, h * (j + 0.5) / gc};
      double height;
      if (dem) {
        height = ray_dem_height(model, *dem, ip, dem_footprint.min - 1.0, dem_footprint.max + 1.0);
      } else if (layers > 1) {
        height = heights[static_cast<std::size_t>((j * gc + i) % (layers - 1))] + half_gap;
      } else {
        height = heights[0];
      }
      out.push_back(maker.make(ip, height, "k" + std::to_string(j) + "_" + std::to_string(i)));
    }
  return out;
}

// The same points in WGS84 longitude, latitude and ellipsoidal height.
FitPoints geographic_fit_points(const CartesianCrs& crs, const CartesianFitPoints& in) {
  std::vector<CartesianPoint> xyz;
  xyz.reserve(in.size());
  for (const auto& p : in) xyz.push_back({p.x, p.y, p.z});
  const std::vector<GroundPoint> geo = to_wgs84_geographic(crs, xyz);
  FitPoints fit;
  fit.reserve(in.size());
  for (std::size_t n = 0; n < in.size(); ++n) {
    FitPoint f;
    f.lon = geo[n].lon, f.lat = geo[n].lat, f.height = geo[n].height;
    f.col = in[n].col, f.row = in[n].row;
    f.id = in[n].id;
    fit.push_back(f);
  }
  return fit;
}

}  // namespace

std::vector<GroundPoint> to_wgs84_geographic(const CartesianCrs& crs,
                                             const std::vector<CartesianPoint>& points) {
  const Transformation t(crs.definition, "EPSG:4979",
                         ErrorLocation().with_item("CRS " + crs.definition + " -> EPSG:4979"));
  std::vector<GroundPoint> out;
  out.reserve(points.size());
  for (const CartesianPoint& p : points) {
    const auto g = t.forward(p.x, p.y, p.z);
    out.push_back({g[0], g[1], g[2]});
  }
  return out;
}

std::vector<CartesianPoint> from_wgs84_geographic(const CartesianCrs& crs,
                                                  const std::vector<GroundPoint>& points) {
  const Transformation t(crs.definition, "EPSG:4979",
                         ErrorLocation().with_item("CRS EPSG:4979 -> " + crs.definition));
  std::vector<CartesianPoint> out;
  out.reserve(points.size());
  for (const GroundPoint& g : points) {
    const auto p = t.inverse(g.lon, g.lat, g.height);
    out.push_back({p[0], p[1], p[2]});
  }
  return out;
}

HeightRange height_range_from_dem(const SensorModel& model, const std::string& dem_path,
                                  const DemOptions& dem_options) {
  const ModelCrsDem dem(dem_path, dem_options, model.crs());
  return footprint_range(model, dem);
}

TerrainIndependentPoints make_terrain_independent_points(const SensorModel& model,
                                                         const TerrainPointOptions& options,
                                                         GDALProgressFunc progress,
                                                         void* progress_data) {
  check_grid("control_grid", options.control_grid, 2);
  check_grid("layers", options.layers, 1);
  if (options.check_grid != 0) check_grid("check_grid", options.check_grid, 1);
  const int g = options.control_grid, layers = options.layers;
  const int gc = options.check_grid != 0 ? options.check_grid : 2 * (g - 1);

  std::unique_ptr<ModelCrsDem> dem;
  if (!options.dem_path.empty())
    dem = std::make_unique<ModelCrsDem>(options.dem_path, options.dem, model.crs());
  const HeightRange dem_footprint = dem ? footprint_range(model, *dem) : HeightRange{};

  TerrainIndependentPoints out;
  out.heights = layer_range(options, dem.get(), dem_footprint);
  out.layer_heights = layer_heights(out.heights, layers);
  const std::size_t total =
      static_cast<std::size_t>(g) * g * layers + static_cast<std::size_t>(gc) * gc;
  PointMaker maker(model, total, progress, progress_data);
  out.control_cartesian = control_grid(model, g, out.layer_heights, maker);
  out.check_cartesian =
      check_grid_points(model, gc, out.layer_heights, dem.get(), dem_footprint, maker);
  out.control = geographic_fit_points(model.crs(), out.control_cartesian);
  out.check = geographic_fit_points(model.crs(), out.check_cartesian);
  return out;
}

}  // namespace rfm
