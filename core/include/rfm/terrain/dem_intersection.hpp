// Image point -> ground point on a DEM: the intersection of the line of sight
// with the terrain. The line of sight of an image point is the curve
// h -> image_to_ground(point, h); the ground point is the first height, from
// above, where it meets the DEM (the visible surface):
//   1. scan down from above the DEM's highest height to below its lowest, in
//      steps that move the line of sight by at most half a DEM pixel, until
//      h - DEM(lon(h), lat(h)) changes sign; a step with one end where the
//      DEM has no valid height (outside it, or no data) is bisected to the
//      border of the valid data, so a crossing between the last valid scan
//      point and the border is found too (and one at the border itself only
//      when the height matches there to `height_tolerance_m`);
//   2. refine the bracket (Illinois regula falsi) until the height matches the
//      DEM to `height_tolerance_m` and to the inverse's pixel tolerance (1e-9
//      px by default) through d(col,row)/dh; every point of the curve is an
//      inverse solution to that pixel tolerance.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>

#include "rfm/model/image_to_ground.hpp"
#include "rfm/terrain/dem.hpp"

namespace rfm {

enum class IntersectionStatus : std::uint8_t {
  Converged = 0,
  InvalidInput,   ///< non-finite image coordinates
  InverseFailed,  ///< image_to_ground failed along the line of sight
  Outside,        ///< the line of sight never passes over the DEM
  NoData,         ///< the line of sight meets the DEM only where it has no data
  Missed,         ///< the line of sight stays above or below the DEM's heights
  NotConverged,   ///< the refinement did not reach the tolerance
};
const char* to_string(IntersectionStatus status);

struct IntersectionOptions {
  /// |h - DEM(lon, lat)| at the result, metres. The refinement also goes on
  /// until that mismatch moves the image point by at most the inverse's pixel
  /// tolerance; only this metre tolerance decides failure (NotConverged).
  double height_tolerance_m = 1e-6;
  /// Scan step: at most this many DEM pixels of horizontal movement.
  double step_dem_pixels = 0.5;
  /// Caps the scan (a nearly horizontal line of sight over a huge DEM).
  int max_scan_steps = 100000;
  int max_refinement_iterations = 200;
  /// Overrides the scan range (ellipsoidal metres); default: the DEM's
  /// min_height()/max_height() widened by one metre.
  std::optional<double> min_height, max_height;
};

struct IntersectionResult {
  GroundPoint ground;  ///< lon, lat, ellipsoidal height; NaN when failed
  IntersectionStatus status = IntersectionStatus::InvalidInput;
  double residual_px = 0.0;     ///< image residual of the inverse at the result
  double height_error_m = 0.0;  ///< h - DEM(lon, lat) at the result
  int inverse_solves = 0;       ///< work done (scan + refinement)
  bool ok() const { return status == IntersectionStatus::Converged; }
};

/// Holds references: `inverse` and `dem` must outlive it. Thread safety is
/// that of Dem (const calls may run concurrently).
class DemIntersector {
 public:
  DemIntersector(const ImageToGround& inverse, const Dem& dem, IntersectionOptions options = {});

  IntersectionResult intersect(const ImagePoint& image) const;
  /// n points; `status` may be nullptr; failed points get NaN.
  void intersect(std::size_t n, const double* col, const double* row, double* lon, double* lat,
                 double* height, IntersectionStatus* status) const;

 private:
  const ImageToGround& inverse_;
  const Dem& dem_;
  IntersectionOptions options_;
};

}  // namespace rfm
