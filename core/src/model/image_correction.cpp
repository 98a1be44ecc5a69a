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
