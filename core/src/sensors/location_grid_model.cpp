#include "sensors/location_grid_model.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>

#include "rfm/util/error.hpp"
#include "rfm/util/geodesy.hpp"
#include "rfm/util/number_text.hpp"
#include "util/gdal_handles.hpp"
#include "util/open_failure.hpp"

namespace rfm {

namespace {

CartesianPoint to_ecef(const CartesianCrs& crs, double lon, double lat, double h) {
  return geodetic_to_ecef({crs.semi_major, crs.semi_minor}, {lon, lat, h});
}

}  // namespace

LocationGridModel::LocationGridModel(LocationGrid grid, int width, int height,
                                     const std::string& where)
    : SensorModel(resolve_cartesian_crs("EPSG:4978", where), width, height),
      grid_(std::move(grid)),
      where_(where) {
  if (grid_.nx < 2 || grid_.ny < 2)
    throw Error(ErrorKind::InvalidContent, where, "a location grid needs at least 2 x 2 nodes");
  if (grid_.heights.size() < 2)
    throw Error(ErrorKind::InvalidContent, where, "a location grid needs at least 2 altitudes");
  if (grid_.lon.size() != grid_.heights.size() || grid_.lat.size() != grid_.heights.size())
    throw Error(ErrorKind::InvalidContent, where,
                "one longitude and one latitude grid are needed per altitude");
  for (std::size_t k = 0; k < grid_.heights.size(); ++k) {
    if (k > 0 && !(grid_.heights[k] > grid_.heights[k - 1]))
      throw Error(ErrorKind::InvalidContent, where,
                  "altitudes out of order: " + std::to_string(grid_.heights[k]) + " m after " +
                      std::to_string(grid_.heights[k - 1]) + " m");
    const std::size_t n = static_cast<std::size_t>(grid_.nx) * static_cast<std::size_t>(grid_.ny);
    if (grid_.lon[k].size() != n || grid_.lat[k].size() != n)
      throw Error(ErrorKind::InvalidContent, where,
                  "grid size mismatch at altitude " + std::to_string(grid_.heights[k]));
    for (std::size_t i = 0; i < n; ++i)
      if (!std::isfinite(grid_.lon[k][i]) || !std::isfinite(grid_.lat[k][i]))
        throw Error(ErrorKind::InvalidContent, where,
                    "non-finite node at altitude " + std::to_string(grid_.heights[k]) +
                        " m (node " + std::to_string(i) + ")");
  }
  if (!(grid_.dx != 0.0) || !(grid_.dy != 0.0))
    throw Error(ErrorKind::InvalidContent, where, "zero node spacing");
}

CartesianPoint LocationGridModel::layer_point(const ImagePoint& image, std::size_t k) const {
  // Cubic Lagrange interpolation over the 4 x 4 nodes around the point (the
  // stencil shifted inward at the edges, extrapolating beyond them): the
  // lon/lat fields are smooth, and bilinear cells of ~600 px leave 0.02 px.
  const double u = (image.col - grid_.x0) / grid_.dx, v = (image.row - grid_.y0) / grid_.dy;
  auto stencil = [](double x, int n, int& start, double w[4]) {
    const int m = std::min(4, n);
    start = static_cast<int>(std::floor(x)) - (m == 4 ? 1 : 0);
    start = std::clamp(start, 0, n - m);
    const double t = x - start;
    for (int a = 0; a < 4; ++a) {
      w[a] = 0.0;
      if (a >= m) continue;
      double l = 1.0;
      for (int b = 0; b < m; ++b)
        if (b != a) l *= (t - b) / (a - b);
      w[a] = l;
    }
  };
  int j0 = 0, i0 = 0;
  double wu[4], wv[4];
  stencil(u, grid_.nx, j0, wu);
  stencil(v, grid_.ny, i0, wv);
  const std::size_t nx = static_cast<std::size_t>(grid_.nx);
  auto interpolate = [&](const std::vector<double>& g) {
    double sum = 0.0;
    for (int a = 0; a < 4; ++a) {
      if (wv[a] == 0.0) continue;
      const std::size_t row = static_cast<std::size_t>(i0 + a) * nx;
      double line = 0.0;
      for (int b = 0; b < 4; ++b)
        if (wu[b] != 0.0) line += wu[b] * g[row + static_cast<std::size_t>(j0 + b)];
      sum += wv[a] * line;
    }
    return sum;
  };
  return to_ecef(crs(), interpolate(grid_.lon[k]), interpolate(grid_.lat[k]), grid_.heights[k]);
}

CartesianPoint LocationGridModel::image_to_ground(const ImagePoint& image, double h) const {
  const auto& hs = grid_.heights;
  std::size_t k = static_cast<std::size_t>(std::upper_bound(hs.begin(), hs.end(), h) - hs.begin());
  k = k == 0 ? 0 : std::min(k - 1, hs.size() - 2);
  const CartesianPoint a = layer_point(image, k), b = layer_point(image, k + 1);
  const CartesianPoint d{b.x - a.x, b.y - a.y, b.z - a.z};
  return intersect_height_surface(crs(), a, d, h, false);
}

ImagePoint LocationGridModel::ground_to_image(const CartesianPoint& ground) const {
  const double h = height_of(ground);
  // Local tangent plane at the point: east and north unit vectors.
  const double lon = std::atan2(ground.y, ground.x);
  const double r = std::hypot(ground.x, ground.y);
  const double lat = std::atan2(ground.z, r);  // geocentric is enough for a frame
  const CartesianPoint east{-std::sin(lon), std::cos(lon), 0.0};
  const CartesianPoint north{-std::sin(lat) * std::cos(lon), -std::sin(lat) * std::sin(lon),
                             std::cos(lat)};
  auto residual = [&](const ImagePoint& p, double& e, double& n) {
    const CartesianPoint g = image_to_ground(p, h);
    const double dx = g.x - ground.x, dy = g.y - ground.y, dz = g.z - ground.z;
    e = dx * east.x + dy * east.y + dz * east.z;
    n = dx * north.x + dy * north.y + dz * north.z;
  };
  ImagePoint p{0.5 * width(), 0.5 * height()};
  double last = 1e300;
  for (int it = 0; it < 60; ++it) {
    double e = 0, n = 0, ec = 0, nc = 0, er = 0, nr = 0;
    residual(p, e, n);
    const double step = 1.0;
    residual({p.col + step, p.row}, ec, nc);
    residual({p.col, p.row + step}, er, nr);
    const double a11 = (ec - e) / step, a21 = (nc - n) / step;
    const double a12 = (er - e) / step, a22 = (nr - n) / step;
    const double det = a11 * a22 - a12 * a21;
    if (det == 0.0 || !std::isfinite(det)) break;
    const double dc = (a22 * e - a12 * n) / det, dr = (-a21 * e + a11 * n) / det;
    p.col -= dc;
    p.row -= dr;
    last = std::hypot(dc, dr);
    if (last < 1e-9) return p;
  }
  // The piecewise cubic's Jacobian jumps slightly at cell edges; a last
  // step this small is converged for any use.
  if (last < 1e-6) return p;
  throw Error(ErrorKind::Numerical, where_,
              "the ground point is not imaged by the location grid (no convergence)");
}

bool is_location_grid(const std::string& path) {
  GDALDatasetUniquePtr ds;
  {
    CPLErrorHandlerPusher quiet(CPLQuietErrorHandler);
    ds = detail::own_dataset(GDALOpen(path.c_str(), GA_ReadOnly));
  }
  if (!ds) return false;
  return ds->GetMetadataItem("ALTITUDE_B0", nullptr) != nullptr && ds->GetRasterCount() >= 4;
}

std::unique_ptr<LocationGridModel> read_location_grid(const std::string& path, int width,
                                                      int height) {
  GDALDatasetUniquePtr owned;
  {
    CPLErrorHandlerPusher quiet(CPLQuietErrorHandler);
    owned = detail::own_dataset(GDALOpen(path.c_str(), GA_ReadOnly));
  }
  if (!owned)
    throw Error(detail::open_failure_kind(path), path, "GDAL cannot open the location grid");
  const GDALDatasetH ds = detail::handle_of(owned);
  const int bands = GDALGetRasterCount(ds);
  if (bands < 4 || bands % 2)
    throw Error(ErrorKind::InvalidContent, path,
                "expected an even number (>= 4) of bands (longitude, latitude per "
                "altitude), found " +
                    std::to_string(bands));
  double gt[6];
  if (GDALGetGeoTransform(ds, gt) != CE_None || gt[2] != 0.0 || gt[4] != 0.0)
    throw Error(ErrorKind::InvalidContent, path,
                "expected a north-up geotransform placing the nodes in the image");
  LocationGrid grid;
  grid.nx = GDALGetRasterXSize(ds);
  grid.ny = GDALGetRasterYSize(ds);
  grid.x0 = gt[0];
  grid.y0 = gt[3];
  grid.dx = gt[1];
  grid.dy = gt[5];
  const std::size_t n = static_cast<std::size_t>(grid.nx) * static_cast<std::size_t>(grid.ny);
  for (int k = 0; k < bands / 2; ++k) {
    const std::string key_lon = "ALTITUDE_B" + std::to_string(2 * k);
    const std::string key_lat = "ALTITUDE_B" + std::to_string(2 * k + 1);
    const char* a = GDALGetMetadataItem(ds, key_lon.c_str(), nullptr);
    const char* b = GDALGetMetadataItem(ds, key_lat.c_str(), nullptr);
    if (!a || !b)
      throw Error(ErrorKind::InvalidContent,
                  ErrorLocation(path, 0, a ? key_lat : key_lon, "metadata"), "missing");
    const std::optional<double> ha = parse_double(a);
    if (!ha)
      throw Error(ErrorKind::InvalidContent, ErrorLocation(path, 0, key_lon, "metadata"),
                  "expected a height");
    const std::optional<double> hb = parse_double(b);
    if (!hb || *ha != *hb)
      throw Error(ErrorKind::InvalidContent, ErrorLocation(path, 0, key_lat, "metadata"),
                  "expected the height of " + key_lon + " (" + a + "), found '" + b + "'");
    grid.heights.push_back(*ha);
    for (int band = 0; band < 2; ++band) {
      std::vector<double> values(n);
      if (GDALRasterIO(GDALGetRasterBand(ds, 2 * k + band + 1), GF_Read, 0, 0, grid.nx, grid.ny,
                       values.data(), grid.nx, grid.ny, GDT_Float64, 0, 0) != CE_None)
        throw Error(ErrorKind::Io, path, "cannot read band " + std::to_string(2 * k + band + 1));
      (band == 0 ? grid.lon : grid.lat).push_back(std::move(values));
    }
  }
  // Heights may be listed in any band order: sort the layers.
  std::vector<std::size_t> order(grid.heights.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t x, std::size_t y) { return grid.heights[x] < grid.heights[y]; });
  LocationGrid sorted = grid;
  for (std::size_t i = 0; i < order.size(); ++i) {
    sorted.heights[i] = grid.heights[order[i]];
    sorted.lon[i] = grid.lon[order[i]];
    sorted.lat[i] = grid.lat[order[i]];
  }
  if (width <= 0) width = static_cast<int>(std::floor(grid.x0 + (grid.nx - 1) * grid.dx));
  if (height <= 0) height = static_cast<int>(std::floor(grid.y0 + (grid.ny - 1) * grid.dy));
  return std::make_unique<LocationGridModel>(std::move(sorted), width, height, path);
}

}  // namespace rfm
