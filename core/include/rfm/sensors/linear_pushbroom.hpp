// The linear pushbroom sensor (Gong & Zhang 2003, eq. 7): each image row is
// one instant t = row - reference_row (rows, not seconds), at which the
// perspective centre and the attitude angles move linearly:
//   S(t) = S + t * position_rate,  angles(t) = angles + t * angles_rate.
// The sensor line is the image-plane line y = 0 (image plane and rotation
// conventions as frame_camera.hpp). A ground point is imaged at the instant t
// where the collinearity equations at S(t), R(t) give y = 0; its column
// follows from x at that t: col = W/2 + x/p. No lens distortion.
#pragma once

#include <array>

#include "rfm/sensors/frame_camera.hpp"

namespace rfm {

struct PushbroomMotion {
  CartesianPoint position_rate;             ///< metres per row, model CRS
  std::array<double, 3> angles_rate_deg{};  ///< degrees per row
  double reference_row = 0.0;               ///< the row (GDAL convention) of t = 0
};

class LinearPushbroom : public SensorModel {
 public:
  /// Throws rfm::Error on a non-positive focal length or pixel size, or on
  /// distortion (not part of this model).
  LinearPushbroom(CartesianCrs crs, int width, int height, InteriorOrientation interior,
                  ExteriorOrientation exterior, PushbroomMotion motion);

  const char* type() const override { return "linear_pushbroom"; }
  /// Solves y(t) = 0 for the instant by a safeguarded secant (regula falsi)
  /// iteration inside a bracket found by scanning; throws rfm::Error when no
  /// instant within three image heights of the image images the point.
  ImagePoint ground_to_image(const CartesianPoint& ground) const override;
  CartesianPoint image_to_ground(const ImagePoint& image, double height) const override;

  CartesianPoint position_at(double t) const;
  Matrix3 rotation_at(double t) const;
  /// The image-plane y (mm) of a ground point at instant t, and w (< 0 in
  /// front of the sensor).
  double sensor_line_offset(const CartesianPoint& ground, double t, double* w = nullptr) const;

  const InteriorOrientation& interior() const { return interior_; }
  const ExteriorOrientation& exterior() const { return exterior_; }
  const PushbroomMotion& motion() const { return motion_; }

 private:
  InteriorOrientation interior_;
  ExteriorOrientation exterior_;
  PushbroomMotion motion_;
};

}  // namespace rfm
