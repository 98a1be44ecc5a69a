// Refining an existing RPC with GCPs: the affine-corrected RFM of Gong &
// Zhang (2003, section 5.2),
//   u1*r + v1*c + w1 = p1/p2,   u2*r + v2*c + w2 = p3/p4,
// i.e. RPC bias compensation (Grodecki & Dial 2003; Fraser & Hanley 2003),
// with r, c the true image coordinates. Three corrections: a shift (2
// parameters, >= 1 GCP), shift and drift along the lines (4, >= 2) and the
// full affine (6, >= 3). Least squares, the same iterative outlier test as
// the GCP fit, residuals before and after at the control, check and (by
// leave-one-out) held-out points.
//
// Radial terms (section 5.2's symmetric radial distortion): the affine plus
// k1 ("radial", 7 parameters) or k1 and k2 ("radial-k2", 8) of a
// Brown-Conrady distortion about the image centre, normalized by the half
// diagonal R,
//   u1*r + v1*c + w1 = D_row(RFM),  u2*r + v2*c + w2 = D_col(RFM),
//   D(q) = q + (q - centre) (k1 rho^2 + k2 rho^4),  rho = |q - centre| / R,
// i.e. the corrected model's distortion and affine correction
// (image_correction.hpp). D acts on the RFM's known output, so the system is
// linear in the 7 or 8 unknowns; the RFM's coefficients, which the radial
// terms correlate with, stay as they are (the paper's advice). Offered only
// with enough well-spread GCPs (radial_spread) and chosen only when the
// leave-one-out error supports it.
//
// A source that already carries an image correction is refined on top of
// it: the new affine correction composes with the source's, exactly; the
// radial kinds are not offered there (a second distortion cannot be
// composed into the model's one chain), and asking for one is refused.
//
// Two results: the exact affine-corrected model (RfmModel::affine_correction,
// JSON only) and a standard RPC that every RPC reader uses directly, with the
// correction folded into the coefficients when that is exact (a shift into
// LINE_OFF/SAMP_OFF; a correction without cross terms into the offsets and
// scales; any affine when line and sample share the denominator: the new
// numerators are linear combinations of the old numerators and the
// denominator), otherwise refitted over the RPC's domain with fit_rfm and
// its approximation error measured on a denser grid.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "rfm/fit/gcp_fit.hpp"
#include "rfm/model/affine_correction.hpp"
#include "rfm/model/brown_conrady_distortion.hpp"
#include "rfm/model/fit_point.hpp"
#include "rfm/model/rfm_model.hpp"

namespace rfm {

/// In order of complexity (the parsimony order of the automatic choice).
enum class CorrectionKind { Shift, ShiftDrift, Affine, Radial, RadialK2 };
const char* to_string(CorrectionKind k);
/// "shift", "shift-drift", "affine", "radial" or "radial-k2"; throws
/// rfm::Error otherwise.
CorrectionKind correction_from_string(const std::string& s);
/// Parameters and the minimum number of GCPs for the estimate: shift 2/1,
/// shift-drift 4/2, affine 6/3, radial 7/4, radial-k2 8/4. The radial kinds
/// are offered only with more (RefineOptions::radial_min_points).
int correction_parameters(CorrectionKind k);
int correction_minimum_points(CorrectionKind k);
bool is_radial(CorrectionKind k);

struct RefineOptions {
  /// The correction chosen by leave-one-out error (the default): the
  /// simplest of shift, shift-drift, affine and (when radial_spread allows)
  /// radial and radial-k2 within `parsimony_margin` of the best score.
  bool auto_kind = true;
  double parsimony_margin = 0.1;
  CorrectionKind kind = CorrectionKind::Affine;  ///< when not auto_kind
  /// The radial kinds need at least this many control points (radial;
  /// radial-k2 needs radial_k2_min_points) spread over the image radius
  /// (radial_spread).
  std::size_t radial_min_points = 10;
  std::size_t radial_k2_min_points = 15;
  /// Gross errors: the high-breakdown screen (least median of squares over
  /// minimal sets), then the worst-first residual test (Euclidean px) that
  /// re-admits what the correction explains; <= 0 disables both.
  double outlier_threshold_px = 3.0;
  /// More outliers than this share cannot be separated: refused.
  double max_outlier_fraction = 0.4;
  /// GCPs more than this share of the RPC's ground domain beyond it are
  /// refused (swapped lon/lat, wrong CRS).
  double domain_tolerance = 0.2;
};

/// The leave-one-out score of one correction.
struct CorrectionScore {
  CorrectionKind kind = CorrectionKind::Shift;
  bool scored = false;
  /// Per axis, over the points that any scored correction accepts (its own
  /// outliers among them predicted by its fit without them), so that a
  /// correction cannot score well by rejecting what it cannot explain.
  double loo_rms_px = 0.0;
  std::size_t outliers = 0;
  bool chosen = false;
  std::string error;  ///< why it was not scored (not offered, too few points)
};

/// Whether the control points constrain a radial term: about the image
/// centre, with rho = distance / half diagonal, at least 3 points beyond
/// rho 0.5 in at least 3 of the 4 quadrants and at least 3 points within
/// rho 0.5 (a radial term is told from the affine scale only by how the
/// error grows with the radius).
struct RadialSpread {
  std::size_t points = 0, inner = 0, outer = 0;
  int outer_quadrants = 0;
  double max_rho = 0.0;
  bool well_spread() const { return inner >= 3 && outer >= 3 && outer_quadrants >= 3; }
  /// "12 GCPs: 4 within half the image radius, 8 beyond it in 4 quadrants".
  std::string describe() const;
};
/// The spread of CONTROL (GDAL convention image points) over SOURCE's image.
RadialSpread radial_spread(const RfmModel& source, const FitPoints& control);

/// RMS per axis and the largest Euclidean residual of a set of points.
struct ResidualSummary {
  std::size_t points = 0;
  double rms_px = 0.0;  ///< sqrt(mean(dr^2 + dc^2) / 2)
  double max_px = 0.0;  ///< max sqrt(dr^2 + dc^2)
  double mean_row_px = 0.0, mean_col_px = 0.0;
  double std_row_px = 0.0, std_col_px = 0.0;
};

struct RefinedPoint {
  std::string id;
  bool check = false;
  bool outlier = false;
  double before_row = 0.0, before_col = 0.0;  ///< source RPC - measured, px
  double after_row = 0.0, after_col = 0.0;    ///< corrected model - measured, px
  /// Control points: leave-one-out residual (the correction fitted without
  /// this point); NaN when the others are too few.
  double loo_row = 0.0, loo_col = 0.0;
};

/// How the standard RPC was obtained.
enum class FoldMethod { Offsets, OffsetsAndScales, CommonDenominator, Refit };
const char* to_string(FoldMethod m);

struct FoldedModel {
  RfmModel model;
  FoldMethod method = FoldMethod::Offsets;
  /// Largest |standard - corrected| (Euclidean px) over a dense 3D grid of
  /// the domain (also measured for exact folds: rounding only).
  double max_error_px = 0.0;
};

/// The plain RPC equal (or closest) to SOURCE with CORRECTION applied.
FoldedModel fold_affine_correction(const RfmModel& source, const AffineCorrection& correction);
/// The plain RPC closest to CORRECTED with its whole image correction (a
/// distortion or a grid has no RPC form): an order-3 refit over the domain.
FoldedModel refit_image_correction(const RfmModel& corrected);

/// Ground sample distance (metres per pixel, geometric mean of the axes) at
/// the centre of the model's domain.
double ground_sample_distance_m(const RfmModel& model);

/// The image position of the affine-corrected model (GDAL convention).
ImagePoint corrected_ground_to_image(const RfmModel& model, const AffineCorrection& c,
                                     const GroundPoint& g);

struct RefineResult {
  CorrectionKind kind = CorrectionKind::Affine;
  /// The correction found, relative to SOURCE as given (with its own image
  /// correction, if any): affine(true) = D(SOURCE's image point).
  AffineCorrection correction;
  /// The radial kinds' distortion D (about the image centre).
  std::optional<BrownConradyDistortion> distortion;
  /// SOURCE with the correction: its affine correction composed with the
  /// new one, the distortion set (write as JSON).
  RfmModel corrected;
  FoldedModel standard;
  std::vector<RefinedPoint> points;
  std::vector<GcpOutlier> outliers;
  std::vector<CorrectionScore> scores;  ///< each correction tried (one unless auto_kind)
  ResidualSummary control_before, control_after;
  ResidualSummary check_before, check_after;
  ResidualSummary loo_before, loo_after;  ///< control points, held out one at a time
  double gsd_m = 0.0;
  std::string error_source;  ///< which residuals gave ERR_BIAS/ERR_RAND
  std::vector<std::string> notes;
};

/// Estimates the correction from CONTROL (GDAL convention image points),
/// evaluates it on CHECK, folds it. Throws rfm::Error for too few points.
RefineResult refine_rpc(const RfmModel& source, const FitPoints& control, const FitPoints& check,
                        const RefineOptions& options);

std::string format_refine_text(const RefineResult& r);
std::string format_refine_json(const RefineResult& r);

}  // namespace rfm
