// The image-space correction of an RFM fitted to a rigorous sensor model
// (Gong & Zhang 2003, section 5.2), solved apart from the RFM coefficients it
// correlates with, as the paper advises:
// * distortion: a frame camera's known lens distortion is carried over
//   exactly (RfmModel::distortion, no refit) and the RFM is fitted to the
//   ideal central projection (the control points' image positions
//   undistorted), which a cubic RFM follows;
// * grid: the RFM is fitted first; then a correction grid
//   (RfmModel::correction_grid) to its residuals on a dense image grid at
//   the layers' heights, its resolution chosen by the residuals at
//   independent check points (another grid at heights between the layers);
//   a second pass refits the RFM to the points without the grid's
//   displacement and the grid to its residuals (each alone, never jointly).
// The report gives the plain and the corrected model's accuracy at the
// control and the check points.
#pragma once

#include <optional>
#include <string>

#include "rfm/fit/fit_report.hpp"
#include "rfm/fit/rfm_fit.hpp"
#include "rfm/fit/terrain_independent_points.hpp"
#include "rfm/model/rfm_model.hpp"
#include "rfm/sensors/sensor_model.hpp"

namespace rfm {

enum class ImageCorrectionMode { None, Distortion, Grid, Auto };

const char* to_string(ImageCorrectionMode m);
/// "none", "distortion", "grid" or "auto"; rfm::Error (usage, option
/// SensorFitOptions.image_correction) otherwise.
ImageCorrectionMode image_correction_mode_from_string(const std::string& s);

/// What Auto means for a sensor: distortion for a frame camera with lens
/// distortion, grid for orbital pushbrooms and location grids (attitude
/// jitter), none otherwise. Other modes are returned as they are.
ImageCorrectionMode resolve_image_correction(ImageCorrectionMode mode, const SensorModel& sensor);

/// Pixel differences model - point (image = C(RFM(ground))).
struct CorrectionAccuracy {
  std::size_t points = 0;
  ErrorStats row_px, col_px;
  double max_px = 0.0;  ///< largest Euclidean difference
};

/// The accuracy of a (corrected) model at points with known image positions.
CorrectionAccuracy correction_accuracy(const RfmModel& model, const FitPoints& points);

struct ImageCorrectionResult {
  ImageCorrectionMode requested = ImageCorrectionMode::Auto;
  /// What the corrected model carries: None when no correction was made
  /// (not asked, or not better than the plain RFM; `note` says why).
  ImageCorrectionMode applied = ImageCorrectionMode::None;
  RfmModel model;  ///< the corrected model (valid when applied != None)
  CorrectionAccuracy plain_control, plain_check;
  CorrectionAccuracy corrected_control, corrected_check;
  /// The grid: its nodes and the check points of its resolution choice.
  int grid_rows = 0, grid_cols = 0;
  /// The fitted inverse RFM (eq. 4) of the corrected model's RFM, when asked.
  std::optional<InverseRfm> inverse;
  /// ERR_RAND of the corrected model (check points), -1 when unknown.
  double err_rand = -1.0;
  std::string note;
};

/// The corrected model of `sensor` for `mode` (resolved first). `plain` is
/// the RFM fitted to `points` with `fit`; `options` made `points`;
/// `with_inverse` also fits the corrected RFM's inverse (eq. 4). Throws
/// rfm::Error (unsupported) for distortion on a sensor without lens
/// distortion.
ImageCorrectionResult fit_image_correction(const SensorModel& sensor,
                                           const TerrainIndependentPoints& points,
                                           const TerrainPointOptions& options,
                                           const FitOptions& fit, const RfmModel& plain,
                                           ImageCorrectionMode mode, bool with_inverse = false);

/// The report's text section ("Image-space correction: ...").
std::string format_image_correction_text(const ImageCorrectionResult& r);
/// The same as a JSON object.
std::string format_image_correction_json(const ImageCorrectionResult& r);

}  // namespace rfm
