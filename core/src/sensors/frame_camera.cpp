#include "rfm/sensors/frame_camera.hpp"

#include <cmath>
#include <utility>

#include "rfm/util/error.hpp"
#include "rfm/util/geodesy.hpp"

namespace rfm {

namespace {

Matrix3 rx(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {{{1, 0, 0}, {0, c, -s}, {0, s, c}}};
}
Matrix3 ry(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {{{c, 0, s}, {0, 1, 0}, {-s, 0, c}}};
}
Matrix3 rz(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {{{c, -s, 0}, {s, c, 0}, {0, 0, 1}}};
}

}  // namespace

const char* to_string(AngleConvention c) {
  return c == AngleConvention::OmegaPhiKappa ? "omega-phi-kappa" : "phi-omega-kappa";
}

Matrix3 rotation_from_angles(const std::array<double, 3>& opk, AngleConvention convention) {
  const double d = kPi / 180.0;
  const double omega = opk[0] * d, phi = opk[1] * d, kappa = opk[2] * d;
  if (convention == AngleConvention::OmegaPhiKappa)
    return multiply(multiply(rx(omega), ry(phi)), rz(kappa));
  return multiply(multiply(ry(phi), rx(omega)), rz(kappa));
}

ImagePlanePoint pixel_to_image_plane(const ImagePoint& pixel, int width, int height,
                                     double pixel_size_mm) {
  return {(pixel.col - 0.5 * width) * pixel_size_mm, -(pixel.row - 0.5 * height) * pixel_size_mm};
}

ImagePoint image_plane_to_pixel(const ImagePlanePoint& plane, int width, int height,
                                double pixel_size_mm) {
  return {0.5 * width + plane.x / pixel_size_mm, 0.5 * height - plane.y / pixel_size_mm};
}

ImagePlanePoint collinearity(const CartesianPoint& ground, const CartesianPoint& centre,
                             const Matrix3& r, double f, double x0, double y0, double* w_out) {
  const double dx = ground.x - centre.x, dy = ground.y - centre.y, dz = ground.z - centre.z;
  // (u, v, w) = R^T (P - S)
  const double u = r[0][0] * dx + r[1][0] * dy + r[2][0] * dz;
  const double v = r[0][1] * dx + r[1][1] * dy + r[2][1] * dz;
  const double w = r[0][2] * dx + r[1][2] * dy + r[2][2] * dz;
  if (w_out) *w_out = w;
  return {x0 - f * u / w, y0 - f * v / w};
}

CartesianPoint ray_direction(const ImagePlanePoint& ideal, const Matrix3& r, double f, double x0,
                             double y0) {
  const double cx = ideal.x - x0, cy = ideal.y - y0, cz = -f;
  return {r[0][0] * cx + r[0][1] * cy + r[0][2] * cz, r[1][0] * cx + r[1][1] * cy + r[1][2] * cz,
          r[2][0] * cx + r[2][1] * cy + r[2][2] * cz};
}

FrameCamera::FrameCamera(CartesianCrs crs, int width, int height, InteriorOrientation interior,
                         ExteriorOrientation exterior)
    : SensorModel(std::move(crs), width, height),
      interior_(interior),
      exterior_(exterior),
      rotation_(rotation_from_angles(exterior.angles_deg, exterior.convention)) {
  if (!(interior_.focal_length_mm > 0.0))
    throw Error(ErrorKind::InvalidContent, {}, "frame camera: the focal length must be positive");
  if (!(interior_.pixel_size_mm > 0.0))
    throw Error(ErrorKind::InvalidContent, {}, "frame camera: the pixel size must be positive");
}

ImagePlanePoint FrameCamera::distort(const ImagePlanePoint& ideal) const {
  const Distortion& d = interior_.distortion;
  if (d.is_zero()) return ideal;
  const double f = interior_.focal_length_mm;
  const double xn = (ideal.x - interior_.x0_mm) / f, yn = (ideal.y - interior_.y0_mm) / f;
  const double r2 = xn * xn + yn * yn;
  const double radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
  const double xd = xn * radial + 2.0 * d.p1 * xn * yn + d.p2 * (r2 + 2.0 * xn * xn);
  const double yd = yn * radial + d.p1 * (r2 + 2.0 * yn * yn) + 2.0 * d.p2 * xn * yn;
  return {interior_.x0_mm + f * xd, interior_.y0_mm + f * yd};
}

ImagePlanePoint FrameCamera::undistort(const ImagePlanePoint& observed) const {
  const Distortion& d = interior_.distortion;
  if (d.is_zero()) return observed;
  const double f = interior_.focal_length_mm;
  const double xd = (observed.x - interior_.x0_mm) / f, yd = (observed.y - interior_.y0_mm) / f;
  double xn = xd, yn = yd;
  for (int i = 0; i < 100; ++i) {
    const double r2 = xn * xn + yn * yn;
    const double radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
    const double dradial = d.k1 + r2 * (2.0 * d.k2 + 3.0 * d.k3 * r2);  // d radial / d r2
    const double fx = xn * radial + 2.0 * d.p1 * xn * yn + d.p2 * (r2 + 2.0 * xn * xn) - xd;
    const double fy = yn * radial + d.p1 * (r2 + 2.0 * yn * yn) + 2.0 * d.p2 * xn * yn - yd;
    // Jacobian of (xd, yd) with respect to (xn, yn); d r2 / d xn = 2 xn.
    const double jxx = radial + 2.0 * xn * xn * dradial + 2.0 * d.p1 * yn + 6.0 * d.p2 * xn;
    const double jxy = 2.0 * xn * yn * dradial + 2.0 * d.p1 * xn + 2.0 * d.p2 * yn;
    const double jyx = 2.0 * xn * yn * dradial + 2.0 * d.p1 * xn + 2.0 * d.p2 * yn;
    const double jyy = radial + 2.0 * yn * yn * dradial + 6.0 * d.p1 * yn + 2.0 * d.p2 * xn;
    const double det = jxx * jyy - jxy * jyx;
    if (!(std::abs(det) > 1e-12)) break;
    const double sx = (jyy * fx - jxy * fy) / det, sy = (jxx * fy - jyx * fx) / det;
    xn -= sx;
    yn -= sy;
    if (std::abs(sx) + std::abs(sy) < 1e-16) {
      return {interior_.x0_mm + f * xn, interior_.y0_mm + f * yn};
    }
  }
  // Accept a final state that reproduces the observation to 1e-6 pixel.
  const ImagePlanePoint back = distort({interior_.x0_mm + f * xn, interior_.y0_mm + f * yn});
  if (std::hypot(back.x - observed.x, back.y - observed.y) < 1e-6 * interior_.pixel_size_mm)
    return {interior_.x0_mm + f * xn, interior_.y0_mm + f * yn};
  throw Error(ErrorKind::Numerical, {},
              "frame camera: the lens distortion cannot be inverted at image-plane point (" +
                  std::to_string(observed.x) + ", " + std::to_string(observed.y) +
                  ") mm; expected a distortion that is monotonic over the image");
}

ImagePoint FrameCamera::ground_to_image(const CartesianPoint& ground) const {
  double w = 0.0;
  const ImagePlanePoint ideal =
      collinearity(ground, exterior_.position, rotation_, interior_.focal_length_mm,
                   interior_.x0_mm, interior_.y0_mm, &w);
  if (!(w < 0.0))
    throw Error(ErrorKind::Numerical, {},
                "frame camera: the ground point is not in front of the camera (w >= 0)");
  return image_plane_to_pixel(distort(ideal), width(), height(), interior_.pixel_size_mm);
}

CartesianPoint FrameCamera::image_to_ground(const ImagePoint& image, double h) const {
  const ImagePlanePoint ideal =
      undistort(pixel_to_image_plane(image, width(), height(), interior_.pixel_size_mm));
  const CartesianPoint dir =
      ray_direction(ideal, rotation_, interior_.focal_length_mm, interior_.x0_mm, interior_.y0_mm);
  return intersect_height_surface(crs(), exterior_.position, dir, h, true);
}

}  // namespace rfm
