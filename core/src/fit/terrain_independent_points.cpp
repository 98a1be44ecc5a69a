#include "rfm/fit/terrain_independent_points.hpp"

#include <gdal.h>
#include <proj.h>
#include <proj_experimental.h>  // proj_crs_promote_to_3D

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <new>

#include "rfm/util/error.hpp"
#include "util/open_failure.hpp"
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

// A DEM in memory, sampled bilinearly between pixel centres.
class Dem {
 public:
  Dem(const std::string& path, const CartesianCrs& model_crs) : path_(path) {
    GDALAllRegister();
    GDALDatasetH ds =
        GDALOpenEx(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, nullptr, nullptr, nullptr);
    if (!ds)
      throw Error(detail::open_failure_kind(path), path, "cannot open the DEM as a GDAL raster");
    struct Closer {
      GDALDatasetH d;
      ~Closer() { GDALClose(d); }
    } closer{ds};
    width_ = GDALGetRasterXSize(ds);
    height_ = GDALGetRasterYSize(ds);
    if (GDALGetRasterCount(ds) < 1 || width_ < 2 || height_ < 2)
      throw Error(ErrorKind::InvalidContent, path,
                  "the DEM must have a band of at least 2 x 2 pixels");
    double gt[6];
    if (GDALGetGeoTransform(ds, gt) != CE_None)
      throw Error(ErrorKind::InvalidContent, path,
                  "the DEM has no geotransform; expected a georeferenced raster");
    if (!GDALInvGeoTransform(gt, inv_.data()))
      throw Error(ErrorKind::InvalidContent, path, "the DEM geotransform is not invertible");
    const char* wkt = GDALGetProjectionRef(ds);
    if (!wkt || !*wkt)
      throw Error(ErrorKind::InvalidContent, path,
                  "the DEM has no CRS; expected a georeferenced raster");
    GDALRasterBandH band = GDALGetRasterBand(ds, 1);
    int has_nodata = 0;
    nodata_ = GDALGetRasterNoDataValue(band, &has_nodata);
    has_nodata_ = has_nodata != 0;
    try {
      values_.resize(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_));
    } catch (const std::bad_alloc&) {
      throw Error(ErrorKind::Io, path,
                  "out of memory while reading the DEM (" + std::to_string(width_) + " x " +
                      std::to_string(height_) + " pixels)");
    }
    if (GDALRasterIO(band, GF_Read, 0, 0, width_, height_, values_.data(), width_, height_,
                     GDT_Float64, 0, 0) != CE_None)
      throw Error(ErrorKind::Io, path, "cannot read the DEM values");
    to_dem_ = std::make_unique<Transformation>(model_crs.definition, wkt,
                                               ErrorLocation(path).with_item("CRS of the DEM"));
  }

  /// DEM pixel/line (GDAL convention) of a model-CRS point.
  std::array<double, 2> pixel_of(const CartesianPoint& p) const {
    const auto xy = to_dem_->forward(p.x, p.y, p.z);
    return {inv_[0] + inv_[1] * xy[0] + inv_[2] * xy[1],
            inv_[3] + inv_[4] * xy[0] + inv_[5] * xy[1]};
  }

  bool valid(double v) const {
    return std::isfinite(v) &&
           !(has_nodata_ && (v == nodata_ || (std::isnan(nodata_) && std::isnan(v))));
  }

  double value(int col, int row) const {
    return values_[static_cast<std::size_t>(row) * static_cast<std::size_t>(width_) +
                   static_cast<std::size_t>(col)];
  }

  /// Bilinear interpolation between pixel centres (constant in the outer
  /// half pixel). Throws outside the raster or on nodata.
  double sample(const CartesianPoint& p) const {
    const auto px = pixel_of(p);
    if (!(px[0] >= 0.0 && px[0] <= width_ && px[1] >= 0.0 && px[1] <= height_))
      throw Error(ErrorKind::Numerical, path_,
                  "the DEM does not cover the ground point (" + std::to_string(p.x) + ", " +
                      std::to_string(p.y) + ", " + std::to_string(p.z) +
                      "); expected a DEM covering the image footprint");
    const double fx = std::clamp(px[0] - 0.5, 0.0, width_ - 1.0);
    const double fy = std::clamp(px[1] - 0.5, 0.0, height_ - 1.0);
    const int i = std::min(static_cast<int>(fx), width_ - 2);
    const int j = std::min(static_cast<int>(fy), height_ - 2);
    const double ax = fx - i, ay = fy - j;
    const double v00 = value(i, j), v10 = value(i + 1, j), v01 = value(i, j + 1),
                 v11 = value(i + 1, j + 1);
    if (!valid(v00) || !valid(v10) || !valid(v01) || !valid(v11))
      throw Error(ErrorKind::Numerical, path_,
                  "the DEM has no data at the ground point (" + std::to_string(p.x) + ", " +
                      std::to_string(p.y) + ")");
    return (1 - ay) * ((1 - ax) * v00 + ax * v10) + ay * ((1 - ax) * v01 + ax * v11);
  }

  /// Min and max of the valid values in a pixel box (clamped to the raster).
  HeightRange range_in(double c0, double c1, double r0, double r1) const {
    if (c1 < 0.0 || r1 < 0.0 || c0 > width_ || r0 > height_ || c0 < -0.5 || r0 < -0.5 ||
        c1 > width_ + 0.5 || r1 > height_ + 0.5)
      throw Error(ErrorKind::Numerical, path_,
                  "the DEM does not cover the image footprint (DEM pixels " + std::to_string(c0) +
                      ".." + std::to_string(c1) + " x " + std::to_string(r0) + ".." +
                      std::to_string(r1) + " of " + std::to_string(width_) + " x " +
                      std::to_string(height_) + ")");
    const int i0 = std::max(0, static_cast<int>(std::floor(c0 - 0.5)));
    const int i1 = std::min(width_ - 1, static_cast<int>(std::ceil(c1 + 0.5)));
    const int j0 = std::max(0, static_cast<int>(std::floor(r0 - 0.5)));
    const int j1 = std::min(height_ - 1, static_cast<int>(std::ceil(r1 + 0.5)));
    HeightRange r{std::numeric_limits<double>::infinity(),
                  -std::numeric_limits<double>::infinity()};
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const double v = value(i, j);
        if (!valid(v)) continue;
        r.min = std::min(r.min, v);
        r.max = std::max(r.max, v);
      }
    if (!(r.min <= r.max))
      throw Error(ErrorKind::InvalidContent, path_,
                  "the DEM has no data across the image footprint");
    return r;
  }

  HeightRange range() const { return range_in(0, width_, 0, height_); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int width_ = 0, height_ = 0;
  std::array<double, 6> inv_{};
  bool has_nodata_ = false;
  double nodata_ = 0.0;
  std::vector<double> values_;
  std::unique_ptr<Transformation> to_dem_;
};

HeightRange footprint_range(const SensorModel& model, const Dem& dem) {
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
double ray_dem_height(const SensorModel& model, const Dem& dem, const ImagePoint& ip, double lo,
                      double hi) {
  auto phi = [&](double h) { return dem.sample(model.image_to_ground(ip, h)) - h; };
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

HeightRange height_range_from_dem(const SensorModel& model, const std::string& dem_path) {
  const Dem dem(dem_path, model.crs());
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

  std::unique_ptr<Dem> dem;
  if (!options.dem_path.empty()) dem = std::make_unique<Dem>(options.dem_path, model.crs());

  TerrainIndependentPoints out;
  HeightRange dem_footprint{};
  if (dem) dem_footprint = footprint_range(model, *dem);
  if (options.heights) {
    out.heights = *options.heights;
    if (!std::isfinite(out.heights.min) || !std::isfinite(out.heights.max))
      throw Error(ErrorKind::Usage, option("heights"), "expected finite heights");
    if (out.heights.max < out.heights.min || (layers > 1 && out.heights.max == out.heights.min))
      throw Error(ErrorKind::Usage, option("heights"),
                  "empty height range [" + std::to_string(out.heights.min) + ", " +
                      std::to_string(out.heights.max) + "] for " + std::to_string(layers) +
                      " layers; expected min < max");
  } else if (dem) {
    out.heights = dem_footprint;
    if (layers > 1 && !(out.heights.max > out.heights.min))
      throw Error(ErrorKind::Usage, ErrorLocation(options.dem_path).with_option("heights"),
                  "the DEM is flat across the footprint (" + std::to_string(out.heights.min) +
                      " m): give a height range for " + std::to_string(layers) + " layers");
  } else {
    throw Error(ErrorKind::Usage, option("heights"), "give a height range (min < max) or a DEM");
  }
  const double dh = layers > 1 ? (out.heights.max - out.heights.min) / (layers - 1) : 0.0;
  for (int k = 0; k < layers; ++k)
    out.layer_heights.push_back(layers > 1
                                    ? (k == layers - 1 ? out.heights.max : out.heights.min + k * dh)
                                    : 0.5 * (out.heights.min + out.heights.max));

  const double w = model.width(), h = model.height();
  const std::size_t total =
      static_cast<std::size_t>(g) * g * layers + static_cast<std::size_t>(gc) * gc;
  std::size_t done = 0;
  auto report = [&]() {
    ++done;
    if (progress && !progress(double(done) / double(total), "", progress_data))
      // The caller's progress function asked to stop.
      throw Error(ErrorKind::Usage, {}, "terrain-independent points: interrupted");
  };
  // Each image point is intersected through the rigorous model, then
  // projected back: a model whose two directions disagree is an error.
  auto make_point = [&](const ImagePoint& ip, double height, const std::string& id) {
    CartesianPoint p;
    try {
      p = model.image_to_ground(ip, height);
      const ImagePoint back = model.ground_to_image(p);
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
    return CartesianFitPoint{p.x, p.y, p.z, ip.col, ip.row, id};
  };

  for (int k = 0; k < layers; ++k)
    for (int j = 0; j < g; ++j)
      for (int i = 0; i < g; ++i) {
        const ImagePoint ip{w * i / (g - 1), h * j / (g - 1)};
        out.control_cartesian.push_back(make_point(
            ip, out.layer_heights[k],
            "c" + std::to_string(j) + "_" + std::to_string(i) + "_h" + std::to_string(k)));
        report();
      }

  for (int j = 0; j < gc; ++j)
    for (int i = 0; i < gc; ++i) {
      const ImagePoint ip{w * (i + 0.5) / gc, h * (j + 0.5) / gc};
      double height;
      if (dem) {
        height = ray_dem_height(model, *dem, ip, dem_footprint.min - 1.0, dem_footprint.max + 1.0);
      } else if (layers > 1) {
        const int gap = (j * gc + i) % (layers - 1);
        height = out.layer_heights[gap] + 0.5 * dh;
      } else {
        height = out.layer_heights[0];
      }
      out.check_cartesian.push_back(
          make_point(ip, height, "k" + std::to_string(j) + "_" + std::to_string(i)));
      report();
    }

  auto to_fit = [&](const CartesianFitPoints& in, FitPoints& fit) {
    std::vector<CartesianPoint> xyz;
    xyz.reserve(in.size());
    for (const auto& p : in) xyz.push_back({p.x, p.y, p.z});
    const std::vector<GroundPoint> geo = to_wgs84_geographic(model.crs(), xyz);
    fit.reserve(in.size());
    for (std::size_t n = 0; n < in.size(); ++n) {
      FitPoint f;
      f.lon = geo[n].lon, f.lat = geo[n].lat, f.height = geo[n].height;
      f.col = in[n].col, f.row = in[n].row;
      f.id = in[n].id;
      fit.push_back(f);
    }
  };
  to_fit(out.control_cartesian, out.control);
  to_fit(out.check_cartesian, out.check);
  return out;
}

}  // namespace rfm
