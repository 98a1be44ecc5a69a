// Image + height -> ground: the inverse of the RFM (Gong & Zhang 2003, eq. 1-3
// solved for lon/lat at a given height) by Newton iteration with the analytic
// Jacobian of ground_to_image(), started from a cubic polynomial fit of the
// inverse computed once per model, so that a point usually needs one or two
// Newton steps.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "rfm/model/points.hpp"
#include "rfm/model/rfm_model.hpp"

namespace rfm {

/// Why a point was (or was not) solved.
enum class InverseStatus : std::uint8_t {
  Converged = 0,     ///< the solution meets pixel_tolerance (see InverseOptions)
  InvalidInput,      ///< a non-finite column, row or height
  ZeroDenominator,   ///< a denominator vanished (or the model gave no finite value)
  SingularJacobian,  ///< d(col,row)/d(lon,lat) is not invertible at an iterate
  LeftDomain,        ///< an iterate went farther than max_domain_excursion from the domain
  Diverged,          ///< a damped Newton step could not reduce the residual
  MaxIterations,     ///< the tolerance was not reached in max_iterations steps
};

/// A short English explanation, e.g. "singular Jacobian".
const char* to_string(InverseStatus status);

struct InverseOptions {
  /// Convergence: the residual in pixels (Euclidean, col and row) of the
  /// solution. The iteration runs on offset-relative normalized coordinates,
  /// so the solution itself meets the tolerance; the returned lon/lat in
  /// degrees are the best of the doubles next to it, whose residual can exceed
  /// a tolerance this small by the rounding limit of degrees
  /// (degree_rounding_limit_px: about 1.2e-9 px for a 0.5 m pixel at 125 deg).
  double pixel_tolerance = 1e-9;
  /// Newton steps per point (the start usually needs 1 or 2).
  int max_iterations = 30;
  /// An iterate whose normalized longitude or latitude exceeds this (in units
  /// of LONG_SCALE / LAT_SCALE from the offset) has left the model's domain
  /// "far away"; the point fails with LeftDomain.
  double max_domain_excursion = 10.0;
};

/// One solved point.
struct InverseResult {
  GroundPoint ground;  ///< lon, lat (degrees) at the requested height
  InverseStatus status = InverseStatus::InvalidInput;
  int iterations = 0;  ///< Newton steps taken
  /// |ground_to_image(ground) - target| in pixels at the returned (rounded)
  /// degrees; on failure, the residual of the last iterate.
  double residual_px = 0.0;
  bool ok() const { return status == InverseStatus::Converged; }
};

/// The inverse of one model. Construction fits the starting polynomial
/// (a few thousand forward evaluations); solving is const and thread-safe.
class ImageToGround {
 public:
  explicit ImageToGround(const RfmModel& model, InverseOptions options = {});

  const RfmModel& model() const { return model_; }
  const InverseOptions& options() const { return options_; }

  /// The starting guess (lon, lat) for an image point and height, from the
  /// fitted inverse polynomial.
  GroundPoint initial_guess(const ImagePoint& image, double height) const;

  /// One point.
  InverseResult solve(const ImagePoint& image, double height) const;
  /// One point started from a given guess (lon, lat) instead of the fitted
  /// polynomial, e.g. the solution at a neighbouring height.
  InverseResult solve_from(const ImagePoint& image, double height, const GroundPoint& guess) const;

  /// n points, arrays of length n. `status` may be nullptr; failed points get
  /// NaN lon/lat. Runs Newton on several points at a time in SIMD lanes
  /// (AVX-512, AVX2 or SSE2, chosen at run time); a point that does not
  /// converge with plain Newton steps is solved again by the single-point
  /// solver, so results and statuses are those of solve() to within the
  /// tolerance.
  void solve(std::size_t n, const double* col, const double* row, const double* height, double* lon,
             double* lat, InverseStatus* status) const;

  /// Worst residual (pixels) of the starting polynomial over the fitting grid.
  double initial_fit_residual_px() const { return fit_residual_px_; }

 private:
  // Rounds-to-degrees check: the forward residual of g, replacing g by the
  // best of its 3x3 neighbouring doubles when it exceeds the tolerance.
  double polish(const ImagePoint& image, GroundPoint& g) const;

  RfmModel model_;
  InverseOptions options_;
  // Normalized (u = sample, v = line, h) -> normalized (l, p), RPC00B terms.
  std::array<double, kTermCount> fit_l_{}, fit_p_{};
  double fit_residual_px_ = 0.0;
};

/// How far (pixels) an image point can be from the image of the nearest
/// representable (lon, lat) pair of doubles around `ground`: half the longer
/// diagonal of the one-ulp cell mapped through the Jacobian. No solver can
/// return degrees closer than this to an arbitrary image point.
double degree_rounding_limit_px(const RfmModel& model, const GroundPoint& ground);

/// Convenience: one point with a model-specific solver built on the fly
/// (builds the starting fit every call; use ImageToGround for many points).
InverseResult image_to_ground(const RfmModel& model, const ImagePoint& image, double height,
                              const InverseOptions& options = {});

}  // namespace rfm
