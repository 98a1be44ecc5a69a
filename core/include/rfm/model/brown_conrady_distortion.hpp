// Brown-Conrady lens distortion in image space: the radial (symmetric) and
// tangential (decentring) terms of the image-space correction of the RFM
// (Gong & Zhang 2003, section 5.2), about an explicit principal point and
// normalization, in OpenCV's convention (y down):
//   x = (col - principal_col) / scale_col,  y = (row - principal_row) / scale_row,
//   r^2 = x^2 + y^2,  radial = 1 + k1 r^2 + k2 r^4 + k3 r^6,
//   xd = x radial + 2 p1 x y + p2 (r^2 + 2 x^2),
//   yd = y radial + p1 (r^2 + 2 y^2) + 2 p2 x y,
//   distorted col = principal_col + scale_col xd, row = principal_row + scale_row yd.
// The ideal (undistorted) point is what a central projection gives; for a
// frame camera the scales are the focal length in pixels.
//
// Units: pixels, RPC00B convention ((0,0) = centre of the first pixel), as
// the affine correction (affine_correction.hpp).
#pragma once

#include "rfm/util/error.hpp"

namespace rfm {

struct BrownConradyDistortion {
  double principal_col = 0.0, principal_row = 0.0;  ///< RPC00B pixels
  double scale_col = 1.0, scale_row = 1.0;          ///< pixels per normalized unit
  double k1 = 0.0, k2 = 0.0, k3 = 0.0;              ///< radial
  double p1 = 0.0, p2 = 0.0;                        ///< tangential

  /// Ideal (row, col) -> distorted (row, col), pixels.
  void distort(double row, double col, double& drow, double& dcol) const;
  /// Distorted -> ideal by Newton's method, to 1e-10 px of the distorted
  /// point; false where it does not converge (a distortion folding over).
  bool undistort(double drow, double dcol, double& row, double& col) const;

  /// The squared normalized radius x^2 + y^2 up to which the radial part
  /// r (1 + k1 r^2 + k2 r^4 + k3 r^6) still grows (beyond it the distortion
  /// folds over); infinity when it grows everywhere.
  double fold_radius2() const;

  /// Throws rfm::Error (invalid content at `where`, key "distortion...")
  /// unless every value is finite and the scales are positive.
  void validate(const ErrorLocation& where) const;
};

}  // namespace rfm
