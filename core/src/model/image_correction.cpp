#include "rfm/model/image_correction.hpp"

#include <cmath>
#include <limits>

#include "rfm/model/ground_to_image.hpp"

namespace rfm {

bool has_image_correction(const RfmModel& m) {
  return m.affine_correction || m.distortion || m.correction_grid;
}

RfmModel without_image_correction(RfmModel m) {
  m.affine_correction.reset();
  m.distortion.reset();
  m.correction_grid.reset();
  return m;
}

bool image_from_rfm_pixel(const RfmModel& m, double rfm_row, double rfm_col, double& row,
                          double& col) {
  double r = rfm_row, c = rfm_col;
  if (m.distortion && !distort_unfolded(*m.distortion, r, c, r, c)) return false;
  if (m.correction_grid) {
    double dr = 0.0, dc = 0.0;
    m.correction_grid->displacement(r, c, dr, dc);
    r += dr;
    c += dc;
  }
  if (m.affine_correction && !m.affine_correction->to_image(r, c, r, c)) return false;
  row = r;
  col = c;
  return std::isfinite(row) && std::isfinite(col);
}

ImageCorrectionKernel::ImageCorrectionKernel(const RfmModel& m) : active_(has_image_correction(m)) {
  if (m.distortion) {
    distortion_ = &*m.distortion;
    inv_scale_col_ = 1.0 / distortion_->scale_col;
    inv_scale_row_ = 1.0 / distortion_->scale_row;
    fold_r2_ = distortion_->fold_radius2();
  }
  if (m.correction_grid) {
    grid_ = &*m.correction_grid;
    inv_row_spacing_ = 1.0 / grid_->row_spacing;
    inv_col_spacing_ = 1.0 / grid_->col_spacing;
  }
  if (m.affine_correction) affine_ = &*m.affine_correction;
}

bool ImageCorrectionKernel::image_from_rfm(double rfm_row, double rfm_col, double& row,
                                           double& col) const {
  double r = rfm_row, c = rfm_col;
  if (distortion_) {
    // distort_unfolded: the Brown-Conrady formula, a positive Jacobian and
    // the radius inside the fold.
    const BrownConradyDistortion& d = *distortion_;
    const double x = (c - d.principal_col) * inv_scale_col_;
    const double y = (r - d.principal_row) * inv_scale_row_;
    const double r2 = x * x + y * y;
    const double radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
    const double dradial = d.k1 + r2 * (2.0 * d.k2 + 3.0 * d.k3 * r2);
    const double xd = x * radial + 2.0 * d.p1 * x * y + d.p2 * (r2 + 2.0 * x * x);
    const double yd = y * radial + d.p1 * (r2 + 2.0 * y * y) + 2.0 * d.p2 * x * y;
    const double jxx = radial + 2.0 * x * x * dradial + 2.0 * d.p1 * y + 6.0 * d.p2 * x;
    const double jxy = 2.0 * x * y * dradial + 2.0 * d.p1 * x + 2.0 * d.p2 * y;
    const double jyy = radial + 2.0 * y * y * dradial + 6.0 * d.p1 * y + 2.0 * d.p2 * x;
    if (!(jxx * jyy - jxy * jxy > 0.0) || !(r2 < fold_r2_)) return false;
    c = d.principal_col + d.scale_col * xd;
    r = d.principal_row + d.scale_row * yd;
  }
  if (grid_) {
    double dr = 0.0, dc = 0.0;
    grid_->displacement_at_lattice((r - grid_->row_origin) * inv_row_spacing_,
                                   (c - grid_->col_origin) * inv_col_spacing_, dr, dc);
    r += dr;
    c += dc;
  }
  if (affine_ && !affine_->to_image(r, c, r, c)) return false;
  row = r;
  col = c;
  return std::isfinite(row) && std::isfinite(col);
}

bool rfm_from_image_pixel(const RfmModel& m, double row, double col, double& rfm_row,
                          double& rfm_col) {
  double r = row, c = col;
  if (m.affine_correction) m.affine_correction->to_rfm(row, col, r, c);
  if (m.correction_grid) {
    // q + d(q) = (r, c): a contraction (slope bound < 0.5, validated), each
    // step shrinks the error by the slope.
    const double tr = r, tc = c;
    bool converged = false;
    for (int i = 0; i < 60 && !converged; ++i) {
      double dr = 0.0, dc = 0.0;
      m.correction_grid->displacement(r, c, dr, dc);
      const double nr = tr - dr, nc = tc - dc;
      converged = std::fabs(nr - r) <= 1e-11 && std::fabs(nc - c) <= 1e-11;
      r = nr;
      c = nc;
    }
    if (!converged) return false;
  }
  if (m.distortion && !m.distortion->undistort(r, c, r, c)) return false;
  rfm_row = r;
  rfm_col = c;
  return std::isfinite(rfm_row) && std::isfinite(rfm_col);
}

ImagePoint ground_to_corrected_image(const RfmModel& m, const GroundPoint& ground) {
  const ImagePoint p = ground_to_image(m, ground);
  if (!has_image_correction(m)) return p;
  double r = 0.0, c = 0.0;
  if (!image_from_rfm_pixel(m, p.row - kRpcToGdalPixelShift, p.col - kRpcToGdalPixelShift, r, c)) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {nan, nan};
  }
  return {c + kRpcToGdalPixelShift, r + kRpcToGdalPixelShift};
}

}  // namespace rfm
