// Fitting an RFM to ground/image correspondences: the terrain-independent
// solution of Gong & Zhang (2003, eq. 10-13) with the improvements this
// project makes:
// * normalization from the data without any minimum scale, so that a small
//   aerial scene fits as well as a satellite scene;
// * rows and columns solved jointly when they share the denominator;
// * the paper's iteration (weights W = 1/B^2) followed by Gauss-Newton steps
//   on the true image residuals, so that the result is the least-squares
//   model, not only the fixed point of the reweighting;
// * column scaling, QR/SVD (no normal equations), the condition number
//   reported, Tikhonov regularization with lambda chosen by generalized
//   cross-validation;
// * terms the points cannot determine (one or two height layers) are dropped
//   and reported, too few points is an error that says what is needed, and a
//   denominator near zero inside the domain is a warning.
#pragma once

#include <string>
#include <vector>

#include "rfm/fit/fit_normalization.hpp"
#include "rfm/fit/fit_requirements.hpp"
#include "rfm/fit/tikhonov_regularization.hpp"
#include "rfm/model/fit_point.hpp"
#include "rfm/model/inverse_rfm.hpp"
#include "rfm/model/rfm_model.hpp"

namespace rfm {

struct FitOptions {
  int order = 3;                                    ///< 1, 2 or 3
  Denominator denominator = Denominator::Separate;  ///< the paper's three variants
  /// auto: lambda by GCV, raised when a denominator would change sign.
  Regularization regularization = Regularization::automatic();
  int max_iterations = 30;   ///< iterations of the reweighting (eq. 12-13)
  int max_refinements = 10;  ///< Gauss-Newton steps after it (0: the paper's result)
  /// Round offsets and scales to what RPC00B's fixed-width fields hold (4
  /// decimals of a degree, whole metres and pixels; scales rounded up), so
  /// that any RPC writer keeps the model exactly. The fit is made in the
  /// rounded normalization, so nothing is lost.
  bool rpc00b_normalization = true;
  /// Edge of the n x n x n grid over the normalized domain on which the
  /// denominators are checked.
  int denominator_check_grid = 21;
};

/// One least-squares system that the fit solved (separate and none: one per
/// image axis; common: one joint system for rows and columns).
struct FitSystem {
  std::string name;  ///< "line", "sample" or "line+sample"
  int unknowns = 0;  ///< after dropped terms
  int equations = 0;
  int rank = 0;
  double condition_number = 0.0;  ///< of the column-scaled weighted design
  double lambda = 0.0;            ///< Tikhonov parameter used (0: none)
  int iterations = 0;             ///< reweighting iterations (eq. 12-13)
  int refinements = 0;            ///< accepted Gauss-Newton steps
  bool converged = true;
};

struct FitDiagnostics {
  int order = 3;
  Denominator denominator = Denominator::Separate;
  Regularization regularization;
  FitRequirements requirements;  ///< Table 1, all terms
  std::size_t points = 0;
  int height_layers = 0;                   ///< distinct control-point heights
  std::vector<std::string> dropped_terms;  ///< RPC00B term names not fitted (e.g. "H^2")
  std::vector<FitSystem> systems;
  std::vector<std::string> warnings;  ///< denominator near zero, rank deficiency...
  /// Smallest denominator value on the check grid (the constant term is 1 at
  /// the domain centre); <= 0 means a sign change inside the domain.
  double min_denominator = 1.0;

  double max_condition_number() const;
  double max_lambda() const;
  int max_iterations() const;
};

struct FitResult {
  RfmModel model;
  FitDiagnostics diagnostics;
};

/// Fits the ground -> image RFM (eq. 1-3) of the given variant. Throws
/// rfm::Error when the points are too few for the variant ("order 3 separate
/// needs >= 39 control points, got 25; use --order 2 or add points") or
/// invalid; terms the points cannot determine are dropped and listed in the
/// diagnostics.
FitResult fit_rfm(const FitPoints& control, const FitOptions& options);

/// The inverse form (eq. 4): longitude and latitude as ratios of cubic
/// polynomials of the normalized (sample, line, height), the variables taking
/// the places of (L, P, H) in RPC00B term order (as DIMAP's inverse models
/// do). Evaluate it with evaluate_inverse_rfm(inverse, norm, ...).
struct InverseFitResult {
  InverseRfm inverse;
  /// The normalization it was fitted in, the one fit_rfm() gives for the same
  /// points and options; samp_off/line_off are RPC00B (centre-based) values.
  Normalization norm;
  FitDiagnostics diagnostics;  ///< systems named "lon", "lat" or "lon+lat"
};

/// Fits the inverse form from the same correspondences. Residuals are weighed
/// in metres (a local ellipsoid approximation at the scene centre).
InverseFitResult fit_inverse_rfm(const FitPoints& control, const FitOptions& options);

}  // namespace rfm
