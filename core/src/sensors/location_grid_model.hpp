// A location-grid sensor model: image -> ground grids at several heights, as
// CNES distributes them for Pleiades (GRID_*.tif: GeoTIFF Float64, nx x ny
// nodes, two bands per altitude: longitude then latitude in degrees; the
// geotransform places node (i, j) at col = x0 + j dx, row = y0 + i dy in
// GDAL's image convention; ALTITUDE_B<n> metadata give each band's height;
// REF names the geographic CRS, taken as WGS84 lon/lat).
//
// Image + height -> ground: cubic (4 x 4 node Lagrange) interpolation in the
// image at the two
// altitude layers around h (the end layers extrapolate), the two points
// taken to ECEF, and the straight line through them (the line of sight)
// intersected with the surface at height h. Ground -> image: Newton's method
// on that, with a finite-difference Jacobian in a local tangent plane.
// Ground coordinates are ECEF (EPSG:4978).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "rfm/sensors/sensor_model.hpp"

namespace rfm {

struct LocationGrid {
  int nx = 0, ny = 0;                     ///< nodes per row and per column
  double x0 = 0, y0 = 0, dx = 1, dy = 1;  ///< node (i, j): col = x0 + j dx, row = y0 + i dy
  std::vector<double> heights;            ///< increasing, metres
  /// lon[k][i * nx + j], lat[k][...] in degrees at heights[k].
  std::vector<std::vector<double>> lon, lat;
};

class LocationGridModel : public SensorModel {
 public:
  /// Throws rfm::Error (invalid content at `where`) on fewer than 2 x 2 nodes or 2 heights,
  /// heights not increasing, or non-finite values.
  LocationGridModel(LocationGrid grid, int width, int height, const std::string& where);

  const char* type() const override { return "location_grid"; }
  ImagePoint ground_to_image(const CartesianPoint& ground) const override;
  CartesianPoint image_to_ground(const ImagePoint& image, double height) const override;

  const LocationGrid& grid() const { return grid_; }

 private:
  CartesianPoint layer_point(const ImagePoint& image, std::size_t layer) const;
  LocationGrid grid_;
  std::string where_;
};

/// Reads a CNES location grid GeoTIFF. `width` and `height` are the image
/// size (e.g. NCOLS/NROWS of the DIMAP file); 0 takes the grid's extent.
std::unique_ptr<LocationGridModel> read_location_grid(const std::string& path, int width = 0,
                                                      int height = 0);

/// True when a GDAL dataset looks like a location grid (ALTITUDE_B0 metadata).
bool is_location_grid(const std::string& path);

}  // namespace rfm
