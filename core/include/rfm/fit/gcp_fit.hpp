// The terrain-dependent RFM (Gong & Zhang 2003, section 3.2): the same solver
// as the terrain-independent fit (rfm_fit.hpp), fed with measured GCPs, plus
// what measured points need: the variant and regularization chosen by
// cross-validation (the paper advises a lower order when GCPs are few),
// outliers found by an iterative residual test, and a refusal, not a wild
// model, when the heights cannot determine the height terms.
#pragma once

#include <string>
#include <vector>

#include "rfm/fit/fit_report.hpp"
#include "rfm/fit/rfm_fit.hpp"

namespace rfm {

/// A point removed as an outlier, with its residual (model - measured, px)
/// in the fit it was removed from.
struct GcpOutlier {
  std::string id;
  double row_px = 0.0, col_px = 0.0;
  double norm_px() const;
};

/// One candidate of the cross-validation.
struct CandidateScore {
  int order = 3;
  Denominator denominator = Denominator::Separate;
  Regularization regularization;
  bool fitted = false;
  double cv_rms_px = 0.0;  ///< RMS of the held-out residuals, sqrt(mean(dr^2 + dc^2) / 2)
  std::string error;       ///< why it could not be scored
};

struct GcpFitOptions {
  FitOptions fit;  ///< order, denominator, regularization when not automatic
  bool auto_order = false;
  bool auto_denominator = false;
  /// Cross-validation folds; 0: leave-one-out up to 40 points, else 10-fold.
  int folds = 0;
  /// A point whose residual (Euclidean, px) exceeds this is removed, the
  /// worst first, then the model refitted; <= 0 disables the test.
  double outlier_threshold_px = 3.0;
  /// At most this share of the points may be removed as outliers.
  double max_outlier_fraction = 0.2;
};

struct GcpFitResult {
  RfmModel model;
  VariantReport report;  ///< the chosen variant on control and check points
  std::vector<CandidateScore> candidates;
  std::vector<GcpOutlier> outliers;
  FitPoints control;  ///< the points used (outliers removed)
  std::vector<std::string> notes;
};

/// The variants (order x denominator, Table 1) that `points` control points
/// support, as text: "order 2 common, order 2 none, order 1 separate...".
std::string supported_variants(std::size_t points);

/// Fits the RFM to GCPs. Throws rfm::Error when the points support no
/// requested variant (the message lists the variants they support) or when
/// all points lie at one height and a 3D model was asked for.
GcpFitResult fit_rfm_to_gcps(const FitPoints& control, const FitPoints& check,
                             const GcpFitOptions& options);

/// Plain-text summary of the cross-validation and the outliers (the accuracy
/// table comes from format_fit_report_text).
std::string format_gcp_fit_text(const GcpFitResult& result);
/// The same as a JSON object (candidates, outliers, notes).
std::string format_gcp_fit_json(const GcpFitResult& result);

}  // namespace rfm
