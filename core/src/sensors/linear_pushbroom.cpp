#include "rfm/sensors/linear_pushbroom.hpp"

#include <cmath>
#include <utility>

#include "rfm/util/error.hpp"

namespace rfm {

LinearPushbroom::LinearPushbroom(CartesianCrs crs, int width, int height,
                                 InteriorOrientation interior, ExteriorOrientation exterior,
                                 PushbroomMotion motion)
    : SensorModel(std::move(crs), width, height),
      interior_(interior),
      exterior_(exterior),
      motion_(motion) {
  if (!(interior_.focal_length_mm > 0.0))
    throw Error(ErrorKind::InvalidContent, {},
                "linear pushbroom: the focal length must be positive");
  if (!(interior_.pixel_size_mm > 0.0))
    throw Error(ErrorKind::InvalidContent, {}, "linear pushbroom: the pixel size must be positive");
  if (!interior_.distortion.is_zero())
    throw Error(ErrorKind::Unsupported, {},
                "linear pushbroom: lens distortion is only supported for frame cameras");
}

CartesianPoint LinearPushbroom::position_at(double t) const {
  const CartesianPoint& s = exterior_.position;
  const CartesianPoint& r = motion_.position_rate;
  return {s.x + t * r.x, s.y + t * r.y, s.z + t * r.z};
}

Matrix3 LinearPushbroom::rotation_at(double t) const {
  std::array<double, 3> a = exterior_.angles_deg;
  for (int i = 0; i < 3; ++i) a[i] += t * motion_.angles_rate_deg[i];
  return rotation_from_angles(a, exterior_.convention);
}

double LinearPushbroom::sensor_line_offset(const CartesianPoint& ground, double t,
                                           double* w) const {
  return collinearity(ground, position_at(t), rotation_at(t), interior_.focal_length_mm,
                      interior_.x0_mm, interior_.y0_mm, w)
      .y;
}

ImagePoint LinearPushbroom::ground_to_image(const CartesianPoint& ground) const {
  // Bracket: scan t over three image heights centred on the image, in steps
  // of a quarter image, for a sign change of y with the point in front.
  const double h = static_cast<double>(height());
  const double t_first = -motion_.reference_row - h, t_last = -motion_.reference_row + 2.0 * h;
  const int steps = 12;
  double lo = 0.0, hi = 0.0, glo = 0.0, ghi = 0.0;
  bool found = false;
  double t_prev = t_first, w_prev = 0.0;
  double g_prev = sensor_line_offset(ground, t_prev, &w_prev);
  // Prefer the bracket nearest to the image centre.
  double best_distance = 0.0;
  const double t_centre = -motion_.reference_row + 0.5 * h;
  for (int i = 1; i <= steps; ++i) {
    const double t = t_first + (t_last - t_first) * i / steps;
    double w = 0.0;
    const double g = sensor_line_offset(ground, t, &w);
    if (w < 0.0 && w_prev < 0.0 && std::isfinite(g) && std::isfinite(g_prev) &&
        (g == 0.0 || g_prev == 0.0 || (g < 0.0) != (g_prev < 0.0))) {
      const double distance = std::abs(0.5 * (t + t_prev) - t_centre);
      if (!found || distance < best_distance) {
        lo = t_prev, hi = t, glo = g_prev, ghi = g;
        best_distance = distance;
        found = true;
      }
    }
    t_prev = t, g_prev = g, w_prev = w;
  }
  if (!found)
    throw Error(ErrorKind::Numerical, {},
                "linear pushbroom: no instant within three image heights of the image sees the "
                "ground point (" +
                    std::to_string(ground.x) + ", " + std::to_string(ground.y) + ", " +
                    std::to_string(ground.z) + ") on the sensor line");
  // Illinois variant of regula falsi: superlinear, never leaves the bracket.
  double t = lo;
  if (glo == 0.0) {
    t = lo;
  } else if (ghi == 0.0) {
    t = hi;
  } else {
    int side = 0;
    double t_last_step = lo;
    for (int i = 0; i < 200; ++i) {
      t = (lo * ghi - hi * glo) / (ghi - glo);
      const double g = sensor_line_offset(ground, t);
      if (g == 0.0 || hi - lo < 1e-12 || std::abs(t - t_last_step) < 1e-13 * (1.0 + std::abs(t)))
        break;
      t_last_step = t;
      if ((g < 0.0) == (ghi < 0.0)) {
        hi = t, ghi = g;
        if (side == 1) glo *= 0.5;
        side = 1;
      } else {
        lo = t, glo = g;
        if (side == -1) ghi *= 0.5;
        side = -1;
      }
    }
  }
  const ImagePlanePoint p =
      collinearity(ground, position_at(t), rotation_at(t), interior_.focal_length_mm,
                   interior_.x0_mm, interior_.y0_mm);
  return {0.5 * width() + p.x / interior_.pixel_size_mm, t + motion_.reference_row};
}

CartesianPoint LinearPushbroom::image_to_ground(const ImagePoint& image, double h) const {
  const double t = image.row - motion_.reference_row;
  const ImagePlanePoint ideal{(image.col - 0.5 * width()) * interior_.pixel_size_mm, 0.0};
  const CartesianPoint dir = ray_direction(ideal, rotation_at(t), interior_.focal_length_mm,
                                           interior_.x0_mm, interior_.y0_mm);
  return intersect_height_surface(crs(), position_at(t), dir, h, true);
}

}  // namespace rfm
