// The direct linear transformation (Gong & Zhang 2003, eq. 8): 11 parameters
// that map ground X, Y, Z of a Cartesian CRS straight to the image,
//   col = (L1 X + L2 Y + L3 Z + L4) / (L9 X + L10 Y + L11 Z + 1)
//   row = (L5 X + L6 Y + L7 Z + L8) / (L9 X + L10 Y + L11 Z + 1)
// with (col, row) in GDAL's pixel convention. It is a projective camera: an
// order-1 RFM with a common denominator fitted in the same CRS reproduces it
// exactly.
#pragma once

#include <array>

#include "rfm/sensors/sensor_model.hpp"

namespace rfm {

using DltParameters = std::array<double, 11>;  ///< L1 ... L11

class DltCamera : public SensorModel {
 public:
  /// Throws rfm::Error when the parameters are not finite or the left 3x3
  /// block of the projection matrix is singular (no perspective centre).
  DltCamera(CartesianCrs crs, int width, int height, const DltParameters& parameters);

  const char* type() const override { return "dlt"; }
  /// Throws rfm::Error where the denominator is zero (the vanishing plane).
  ImagePoint ground_to_image(const CartesianPoint& ground) const override;
  /// The line of points that project to `image`, through the perspective
  /// centre, intersected with the surface at height h (the intersection
  /// nearest to the centre).
  CartesianPoint image_to_ground(const ImagePoint& image, double height) const override;

  const DltParameters& parameters() const { return l_; }
  /// The perspective centre: the null vector of the 3x4 projection matrix.
  const CartesianPoint& perspective_centre() const { return centre_; }

 private:
  DltParameters l_;
  CartesianPoint centre_;
};

}  // namespace rfm
