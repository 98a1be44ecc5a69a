// The affine-corrected RFM (Gong & Zhang 2003, the image-space affine
// correction of the RFM): an affine map of the true image coordinates equals
// the RFM's output,
//   u1*r + v1*c + w1 = p1/p2   (RFM row),
//   u2*r + v2*c + w2 = p3/p4   (RFM column),
// with r, c the true row and column. It absorbs the bias of a vendor RFM
// found with ground control points without refitting the 80 coefficients.
//
// Units: pixels, RPC00B convention ((0,0) = centre of the first pixel), the
// convention of the JSON file ("affine_correction", docs/plugin.md). The RFM
// output is the de-normalized row/column (p1/p2 * LINE_SCALE + LINE_OFF).
// ground_to_image() and ImageToGround evaluate the plain RFM; RfmTransformer
// (rfm_transformer.hpp) applies the correction.
#pragma once

#include <array>

namespace rfm {

struct AffineCorrection {
  /// {u1, v1, w1}: RFM row = u1*row + v1*col + w1.
  std::array<double, 3> row{1.0, 0.0, 0.0};
  /// {u2, v2, w2}: RFM column = u2*row + v2*col + w2.
  std::array<double, 3> col{0.0, 1.0, 0.0};

  /// True image (row, col) -> RFM (row, col), RPC00B pixels.
  void to_rfm(double r, double c, double& rfm_r, double& rfm_c) const {
    rfm_r = row[0] * r + row[1] * c + row[2];
    rfm_c = col[0] * r + col[1] * c + col[2];
  }
  /// RFM (row, col) -> true image (row, col); false when the 2x2 part is
  /// singular.
  bool to_image(double rfm_r, double rfm_c, double& r, double& c) const {
    const double det = row[0] * col[1] - row[1] * col[0];
    if (!(det != 0.0)) return false;
    const double a = rfm_r - row[2], b = rfm_c - col[2];
    r = (col[1] * a - row[1] * b) / det;
    c = (row[0] * b - col[0] * a) / det;
    return true;
  }
  /// Determinant of the 2x2 part (non-zero for a usable correction).
  double determinant() const { return row[0] * col[1] - row[1] * col[0]; }
};

}  // namespace rfm
