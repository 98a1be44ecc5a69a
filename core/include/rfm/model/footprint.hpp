// The ground footprint of an image: its four corners (GDAL convention, the
// outer corners of the corner pixels: (0,0), (width,0), (width,height),
// (0,height)) through the exact inverse (image_to_ground.hpp) at constant
// heights, usually the ends of the model's height range. The affine
// correction, when the model has one, is applied first (the corners are
// true image positions); the ground points are in the model's ground
// coordinates (WGS 84 lon/lat unless it has a ground CRS).
#pragma once

#include <array>
#include <vector>

#include "rfm/model/image_to_ground.hpp"
#include "rfm/model/points.hpp"
#include "rfm/model/rfm_model.hpp"

namespace rfm {

struct Footprint {
  double height = 0.0;  ///< metres above the WGS84 ellipsoid
  /// Top-left, top-right, bottom-right, bottom-left (GDAL pixel convention).
  std::array<ImagePoint, 4> image{};
  std::array<GroundPoint, 4> ground{};
  std::array<InverseStatus, 4> status{};
  bool corner_ok(int c) const { return status[c] == InverseStatus::Converged; }
  bool complete() const;
};

/// The corners of `image` (min/max col/row, GDAL convention) on the ground
/// at each height.
std::vector<Footprint> image_footprint(const RfmModel& model, const ImageBox& image,
                                       const std::vector<double>& heights);

}  // namespace rfm
