// The accuracy report of an RFM fit, laid out as Gong & Zhang (2003) Tables
// 2-5: one row per variant (order x denominator), control and check points,
// image space (pixels, and millimetres given a pixel size) and object space
// (metres: the ground recovered from the image position at the known height
// through the fitted model, minus the known ground).
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "rfm/fit/rfm_fit.hpp"
#include "rfm/model/fit_point.hpp"
#include "rfm/model/rfm_model.hpp"
#include "rfm/util/error.hpp"

namespace rfm {

/// RMS and largest absolute value of one error component.
struct ErrorStats {
  double rms = 0.0, max = 0.0;
};

struct AccuracyStats {
  std::size_t points = 0;
  ErrorStats row_px, col_px;  ///< model(ground) - image, pixels
  ErrorStats x_m, y_m;        ///< east, north: ground(image, h) - ground, metres
  /// Points whose image -> ground did not converge (left out of x_m, y_m).
  std::size_t object_failures = 0;
  /// The RPC00B ERR_RAND value these statistics imply: the RMS per
  /// horizontal axis, sqrt((x_rms^2 + y_rms^2) / 2), metres.
  double horizontal_rms_per_axis_m() const;
};

/// Image and object space errors of a model on correspondences. Metres from
/// degrees by the WGS84 radii of curvature at each point.
AccuracyStats evaluate_accuracy(const RfmModel& model, const FitPoints& points);

/// One row of the report.
struct VariantReport {
  int order = 3;
  Denominator denominator = Denominator::Separate;
  bool fitted = false;
  std::string error;  ///< why the variant could not be fitted (too few points...)
  /// That error itself (kind, location, suggestion), for callers that throw
  /// it on.
  std::optional<Error> failure;
  FitDiagnostics diagnostics;
  AccuracyStats control;
  std::optional<AccuracyStats> check;
};

struct FitReport {
  std::vector<VariantReport> variants;
  std::optional<double> pixel_size_mm;  ///< for the image-space columns in mm
  std::string title;                    ///< e.g. the sensor model's name
};

/// The nine variants in the order of the paper's tables: order 3, 2, 1, each
/// with separate, common and no denominator.
std::vector<std::pair<int, Denominator>> all_fit_variants();

/// Fits one variant and evaluates it on the control and (when not empty)
/// check points. A variant that cannot be fitted (rfm::Error) becomes a row
/// with `error` set; `model` (optional) receives the fitted model.
VariantReport fit_and_evaluate(const FitPoints& control, const FitPoints& check,
                               const FitOptions& options, RfmModel* model = nullptr);

/// Plain-text tables (image space px [and mm], object space m, diagnostics),
/// then the warnings of each variant.
std::string format_fit_report_text(const FitReport& report);

/// The same as JSON (numbers; null where not available).
std::string format_fit_report_json(const FitReport& report);

}  // namespace rfm
