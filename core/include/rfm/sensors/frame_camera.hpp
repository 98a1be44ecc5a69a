// The frame camera: the collinearity equations (Gong & Zhang 2003, eq. 5)
// with optional Brown-Conrady lens distortion.
//
// * Image plane (mm) of GDAL pixel (col, row) in a W x H image with pixel
//   size p: x = (col - W/2) p, y = -(row - H/2) p.
// * R = Rx(omega) Ry(phi) Rz(kappa) ("omega-phi-kappa") or
//   Ry(phi) Rx(omega) Rz(kappa) ("phi-omega-kappa") turns camera axes into
//   ground axes; the camera looks along its -z axis.
// * With (u, v, w) = R^T (P - S): x - x0 = -f u / w, y - y0 = -f v / w.
// * Distortion maps ideal to observed image coordinates in normalized units
//   xn = (x - x0)/f, yn = (y - y0)/f, r^2 = xn^2 + yn^2:
//   xd = xn (1 + k1 r^2 + k2 r^4 + k3 r^6) + 2 p1 xn yn + p2 (r^2 + 2 xn^2)
//   yd = yn (1 + k1 r^2 + k2 r^4 + k3 r^6) + p1 (r^2 + 2 yn^2) + 2 p2 xn yn
//   observed x = x0 + f xd, y = y0 + f yd.
#pragma once

#include <array>

#include "rfm/sensors/sensor_model.hpp"

namespace rfm {

enum class AngleConvention { OmegaPhiKappa, PhiOmegaKappa };

/// "omega-phi-kappa" or "phi-omega-kappa".
const char* to_string(AngleConvention c);

/// The rotation camera -> ground of the angles (degrees) in a convention.
Matrix3 rotation_from_angles(const std::array<double, 3>& omega_phi_kappa_deg,
                             AngleConvention convention);

/// A point on the image plane, millimetres.
struct ImagePlanePoint {
  double x = 0.0, y = 0.0;
};

ImagePlanePoint pixel_to_image_plane(const ImagePoint& pixel, int width, int height,
                                     double pixel_size_mm);
ImagePoint image_plane_to_pixel(const ImagePlanePoint& plane, int width, int height,
                                double pixel_size_mm);

struct Distortion {
  double k1 = 0.0, k2 = 0.0, k3 = 0.0, p1 = 0.0, p2 = 0.0;
  bool is_zero() const { return k1 == 0 && k2 == 0 && k3 == 0 && p1 == 0 && p2 == 0; }
};

struct InteriorOrientation {
  double focal_length_mm = 0.0;
  double pixel_size_mm = 0.0;
  double x0_mm = 0.0, y0_mm = 0.0;  ///< principal point
  Distortion distortion;
};

struct ExteriorOrientation {
  CartesianPoint position;             ///< perspective centre S, model CRS
  std::array<double, 3> angles_deg{};  ///< omega, phi, kappa
  AngleConvention convention = AngleConvention::OmegaPhiKappa;
};

/// Eq. 5 at a given perspective centre and rotation: the ideal image-plane
/// point of P. `w` receives the third camera coordinate (< 0 in front).
ImagePlanePoint collinearity(const CartesianPoint& ground, const CartesianPoint& centre,
                             const Matrix3& rotation, double focal_length_mm, double x0_mm,
                             double y0_mm, double* w = nullptr);

/// The ground direction (not normalized) of the ray through an ideal
/// image-plane point: R (x - x0, y - y0, -f).
CartesianPoint ray_direction(const ImagePlanePoint& ideal, const Matrix3& rotation,
                             double focal_length_mm, double x0_mm, double y0_mm);

class FrameCamera : public SensorModel {
 public:
  /// Throws rfm::Error on a non-positive focal length or pixel size.
  FrameCamera(CartesianCrs crs, int width, int height, InteriorOrientation interior,
              ExteriorOrientation exterior);

  const char* type() const override { return "frame"; }
  ImagePoint ground_to_image(const CartesianPoint& ground) const override;
  CartesianPoint image_to_ground(const ImagePoint& image, double height) const override;

  /// Ideal -> observed image-plane coordinates (the distortion model).
  ImagePlanePoint distort(const ImagePlanePoint& ideal) const;
  /// Observed -> ideal, by Newton's method on the distortion model. Throws
  /// rfm::Error when it does not converge (distortion not invertible there).
  ImagePlanePoint undistort(const ImagePlanePoint& observed) const;

  const InteriorOrientation& interior() const { return interior_; }
  const ExteriorOrientation& exterior() const { return exterior_; }
  const Matrix3& rotation() const { return rotation_; }

 private:
  InteriorOrientation interior_;
  ExteriorOrientation exterior_;
  Matrix3 rotation_;
};

}  // namespace rfm
