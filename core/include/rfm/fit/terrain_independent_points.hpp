// Control and check points for the terrain-independent fit (Gong & Zhang
// 2003, section 3): a grid over the whole image intersected, through a
// rigorous sensor model, with evenly spaced height layers; check points on a
// denser grid offset from it, at heights from a DEM or between the layers.
//
// * Control: a G x G image grid (default 10 x 10) whose outer points are the
//   image corners: col = W i / (G - 1), row = H j / (G - 1) (GDAL convention),
//   times L height layers (default 5) h_k = hmin + k (hmax - hmin) / (L - 1)
//   (one layer: the middle of the range).
// * Check: a Gc x Gc grid at the centres of a Gc x Gc partition of the image,
//   col = W (i + 1/2) / Gc; the default Gc = 2 (G - 1) is twice as dense as the
//   control grid and offset from it by half a (check) cell, so no check point
//   is a control point. Heights: the DEM under the image point (the image ray
//   intersected with the DEM, a bracketed iteration on the height), or without
//   a DEM the middle heights between adjacent layers in turn.
// * Ground coordinates are converted to WGS84 longitude, latitude and
//   ellipsoidal height (EPSG:4979) through PROJ. The DEM is read by rfm::Dem
//   (terrain/dem.hpp), as rfm ortho and the GCP readers read it: sampled
//   bilinearly between pixel centres at the point's longitude and latitude,
//   a vertical datum converted to ellipsoidal heights.
#pragma once

#include <cpl_progress.h>

#include <optional>
#include <string>
#include <vector>

#include "rfm/model/fit_point.hpp"
#include "rfm/sensors/sensor_model.hpp"
#include "rfm/terrain/dem.hpp"

namespace rfm {

/// A correspondence in the sensor model's own Cartesian CRS (metres): the
/// input of fits "in the camera's own CRS", e.g. an order-1 RFM that must
/// reproduce a DLT exactly. Same order and ids as the FitPoints.
struct CartesianFitPoint {
  double x = 0.0, y = 0.0, z = 0.0;  ///< model CRS, metres
  double col = 0.0, row = 0.0;       ///< GDAL pixel convention
  std::string id;
};
using CartesianFitPoints = std::vector<CartesianFitPoint>;

struct HeightRange {
  double min = 0.0, max = 0.0;  ///< ellipsoidal, metres
};

struct TerrainPointOptions {
  int control_grid = 10;  ///< G >= 2
  int layers = 5;         ///< L >= 1
  int check_grid = 0;     ///< Gc >= 1; 0: 2 (G - 1)
  /// The height range of the layers. When not given, the range of the DEM
  /// across the footprint (dem_path is then required).
  std::optional<HeightRange> heights;
  /// A GDAL raster of heights in any CRS PROJ knows (ellipsoidal, or in the
  /// vertical datum its CRS or `dem.vertical_crs` names): gives the
  /// check-point heights and, unless `heights` is set, the height range.
  std::string dem_path;
  DemOptions dem;  ///< how rfm::Dem reads dem_path
};

struct TerrainIndependentPoints {
  FitPoints control, check;                               ///< lon/lat (EPSG:4979)
  CartesianFitPoints control_cartesian, check_cartesian;  ///< model CRS
  HeightRange heights;                                    ///< the range of the layers
  std::vector<double> layer_heights;
};

/// Converts points of a model CRS to WGS84 (EPSG:4979) longitude, latitude
/// (degrees) and ellipsoidal height through PROJ. Throws rfm::Error naming the
/// CRS when PROJ cannot.
std::vector<GroundPoint> to_wgs84_geographic(const CartesianCrs& crs,
                                             const std::vector<CartesianPoint>& points);
/// The inverse: WGS84 longitude, latitude, ellipsoidal height -> model CRS.
std::vector<CartesianPoint> from_wgs84_geographic(const CartesianCrs& crs,
                                                  const std::vector<GroundPoint>& points);

/// The range of the DEM across the model's footprint: the minimum and maximum
/// ellipsoidal height at the DEM pixels inside the bounding box (in DEM
/// pixels) of the footprints at the DEM's own lowest and highest height. Throws rfm::Error naming
/// the DEM when it cannot be read or does not cover the footprint.
HeightRange height_range_from_dem(const SensorModel& model, const std::string& dem_path,
                                  const DemOptions& dem_options = {});

/// Control and check points. Throws rfm::Error (key named, e.g. "layers")
/// on a grid < 2, no layers, an empty or inverted height range with more than
/// one layer, a missing DEM, or a rigorous model that fails on a grid point.
TerrainIndependentPoints make_terrain_independent_points(const SensorModel& model,
                                                         const TerrainPointOptions& options,
                                                         GDALProgressFunc progress = nullptr,
                                                         void* progress_data = nullptr);

}  // namespace rfm
