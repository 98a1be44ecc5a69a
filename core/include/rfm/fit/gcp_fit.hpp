// The terrain-dependent RFM (Gong & Zhang 2003, section 3.2): the same solver
// as the terrain-independent fit (rfm_fit.hpp), fed with measured GCPs, plus
// what measured points need: the variant and regularization chosen by
// cross-validation (the paper advises a lower order when GCPs are few),
// gross errors found by a high-breakdown screen (least median of squares)
// before the choice and a residual test with the chosen model after it, no
// candidate with a pole in its domain, and a refusal, not a wild model, when
// the points cannot determine it (one height, one line, too many points that
// disagree).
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
  /// The test that removed it: "screen" (found by the high-breakdown screen
  /// and not re-admitted by the chosen model) or "residual" (found by the
  /// residual test with the chosen model).
  std::string test;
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
  /// Scored but not eligible: why (a pole in the domain); empty otherwise.
  std::string ineligible;
  bool chosen = false;
};

struct GcpFitOptions {
  FitOptions fit;  ///< order, denominator, regularization when not automatic
  /// Order and denominator chosen by cross-validation (the default): an
  /// order 3 separate model (78 unknowns) overfits any realistic GCP set.
  bool auto_order = true;
  bool auto_denominator = true;
  /// Only fit.regularization among the candidates (else none and automatic).
  bool fixed_regularization = false;
  /// Write (and choose) models whose denominators reach zero in the domain.
  bool allow_poles = false;
  /// Cross-validation folds; 0: leave-one-out up to 20 points, else 10-fold.
  int folds = 0;
  /// A point whose residual (Euclidean, px) exceeds this is removed, the
  /// worst first, then the model refitted; <= 0 disables the test.
  double outlier_threshold_px = 3.0;
  /// More outliers than this share of the points cannot be told apart from
  /// the good ones: the fit is refused.
  double max_outlier_fraction = 0.4;
};

struct GcpFitResult {
  RfmModel model;
  VariantReport report;  ///< the chosen variant on control and check points
  std::vector<CandidateScore> candidates;
  std::vector<GcpOutlier> outliers;
  FitPoints control;  ///< the points used (outliers removed)
  /// The cross-validation RMS (per axis, px) of the chosen variant on the
  /// points used: the error to expect away from the control points.
  double expected_rms_px = -1.0;
  /// The high-breakdown screen: noise estimate and threshold (px).
  double screen_noise_px = 0.0, screen_threshold_px = 0.0;
  std::vector<std::string> notes;
  std::vector<std::string> warnings;
};

/// The control RMS per axis (px) of the chosen variant.
double control_rms_px(const GcpFitResult& result);

/// The variants (order x denominator, Table 1) that `points` control points
/// support, as text: "order 2 common, order 2 none, order 1 separate...".
std::string supported_variants(std::size_t points);

/// Fits the RFM to GCPs. Throws rfm::Error when the points support no
/// requested variant (the message lists the variants they support), when
/// all points lie at one height or (nearly) on one line in the image or on
/// the ground, when more than max_outlier_fraction of them disagree, and
/// when every candidate has a pole in its domain (the message lists each).
GcpFitResult fit_rfm_to_gcps(const FitPoints& control, const FitPoints& check,
                             const GcpFitOptions& options);

/// Plain-text summary of the cross-validation and the outliers (the accuracy
/// table comes from format_fit_report_text).
std::string format_gcp_fit_text(const GcpFitResult& result);
/// The same as a JSON object (candidates, outliers, notes).
std::string format_gcp_fit_json(const GcpFitResult& result);

}  // namespace rfm
