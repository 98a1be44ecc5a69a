// The image-space-corrected RFM (Gong & Zhang 2003, section 5.2): the image
// point is C(RFM(ground)), with C composed, from the RFM outwards, of
//   1. the Brown-Conrady distortion (RfmModel::distortion): the RFM gives the
//      ideal central projection, the distortion the observed point;
//   2. the residual correction grid (RfmModel::correction_grid): q + d(q);
//   3. the inverse of the affine correction (RfmModel::affine_correction),
//      which relates the whole model to the true image (a GCP refinement):
//      affine(image) = grid(distortion(RFM)).
// Each part is optional; a model with none is the plain RFM. The terms are
// stored and fitted apart from the RFM coefficients they correlate with, as
// the paper advises.
//
// Units: pixels, RPC00B convention ((0,0) = centre of the first pixel).
// ground_to_image() and ImageToGround evaluate the plain RFM; RfmTransformer
// (rfm_transformer.hpp) applies C.
#pragma once

#include "rfm/model/points.hpp"
#include "rfm/model/rfm_model.hpp"

namespace rfm {

/// Whether the distortion is defined at the ideal point (row, col): its
/// Jacobian is positive and the radial part still grows at every radius up
/// to the point's. Beyond that fold (e.g. k3 < 0 far outside the image) the
/// polynomial turns back and would image points far outside the view a
/// second time; the corrected model has no image point there.
bool distortion_unfolded(const BrownConradyDistortion& d, double row, double col);
/// distort() where distortion_unfolded(); false (the output unspecified)
/// beyond the fold.
bool distort_unfolded(const BrownConradyDistortion& d, double row, double col, double& drow,
                      double& dcol);

/// Whether the model has any part of C (affine, distortion, grid).
bool has_image_correction(const RfmModel& model);

/// The RFM without C (the affine correction, distortion and grid removed).
RfmModel without_image_correction(RfmModel model);

/// RFM output (row, col) -> image (row, col): C. False where a part fails
/// (a singular affine correction).
bool image_from_rfm_pixel(const RfmModel& model, double rfm_row, double rfm_col, double& row,
                          double& col);

/// image_from_rfm_pixel prepared for many points of one model: the
/// reciprocal scales and spacings and the distortion's fold radius computed
/// once (the results agree with image_from_rfm_pixel to rounding). Keeps a
/// pointer to the model's grid: the model must outlive it.
class ImageCorrectionKernel {
 public:
  ImageCorrectionKernel() = default;
  explicit ImageCorrectionKernel(const RfmModel& model);
  /// Whether the model has any part of C.
  bool active() const { return active_; }
  bool image_from_rfm(double rfm_row, double rfm_col, double& row, double& col) const;

 private:
  bool active_ = false;
  const BrownConradyDistortion* distortion_ = nullptr;
  double inv_scale_col_ = 1.0, inv_scale_row_ = 1.0, fold_r2_ = 0.0;
  const CorrectionGrid* grid_ = nullptr;
  double inv_row_spacing_ = 1.0, inv_col_spacing_ = 1.0;
  const AffineCorrection* affine_ = nullptr;
};

/// Image (row, col) -> RFM output (row, col): the inverse of C, the grid by
/// fixed-point iteration and the distortion by Newton's method, each to
/// 1e-10 px. False where it does not converge.
bool rfm_from_image_pixel(const RfmModel& model, double row, double col, double& rfm_row,
                          double& rfm_col);

/// Ground -> image through the RFM and C, GDAL pixel convention (a model
/// without a ground CRS; NaN where it fails). RfmTransformer does the same
/// with heights, ground CRSs and overviews.
ImagePoint ground_to_corrected_image(const RfmModel& model, const GroundPoint& ground);

}  // namespace rfm
