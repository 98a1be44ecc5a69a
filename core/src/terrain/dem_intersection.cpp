#include "rfm/terrain/dem_intersection.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "rfm/model/ground_to_image.hpp"
#include "rfm/util/error.hpp"

namespace rfm {

const char* to_string(IntersectionStatus status) {
  switch (status) {
    case IntersectionStatus::Converged:
      return "converged";
    case IntersectionStatus::InvalidInput:
      return "non-finite image coordinate";
    case IntersectionStatus::InverseFailed:
      return "image to ground failed along the line of sight";
    case IntersectionStatus::Outside:
      return "the line of sight does not pass over the DEM";
    case IntersectionStatus::NoData:
      return "the line of sight meets the DEM only where it has no data";
    case IntersectionStatus::Missed:
      return "the line of sight does not meet the DEM surface";
    case IntersectionStatus::NotConverged:
      return "the intersection did not converge";
  }
  return "unknown";
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One point of the line of sight and the terrain under it.
struct RayPoint {
  double h = kNaN;
  GroundPoint ground;
  InverseResult inverse;
  DemSample terrain;
  bool valid() const { return inverse.ok() && terrain.ok(); }
  double f() const { return h - terrain.height; }  // > 0 above the terrain
};

// The line of sight of one image point, h -> ground point and the terrain
// there; each inverse starts from the last ground point found.
class LineOfSight {
 public:
  LineOfSight(const ImageToGround& inverse, const Dem& dem, const ImagePoint& image, double top,
              int& solves)
      : inverse_(inverse),
        dem_(dem),
        image_(image),
        guess_(inverse.initial_guess(image, top)),
        solves_(solves) {}

  RayPoint at(double h) {
    RayPoint r;
    r.h = h;
    r.inverse = inverse_.solve_from(image_, h, guess_);
    ++solves_;
    if (r.inverse.ok()) {
      r.ground = r.inverse.ground;
      guess_ = r.ground;  // warm start for the next height
      r.terrain = dem_.sample(r.ground.lon, r.ground.lat);
    }
    return r;
  }
  /// The next inverse starts from `ground`.
  void start_from(const GroundPoint& ground) { guess_ = ground; }

 private:
  const ImageToGround& inverse_;
  const Dem& dem_;
  const ImagePoint image_;
  GroundPoint guess_;
  int& solves_;
};

// Scan steps from the horizontal movement of the line of sight across the
// height range, measured in DEM pixels.
int scan_steps(const Dem& dem, const IntersectionOptions& options, const RayPoint& upper,
               const RayPoint& lowest) {
  double x0, y0, x1, y1;
  if (!dem.to_pixel(upper.ground.lon, upper.ground.lat, x0, y0) ||
      !dem.to_pixel(lowest.ground.lon, lowest.ground.lat, x1, y1))
    return 1000;  // the DEM pixel positions are unknown
  const double d = std::hypot(x1 - x0, y1 - y0) / options.step_dem_pixels;
  const int steps = static_cast<int>(std::min<double>(std::ceil(d), options.max_scan_steps));
  return std::max(steps, 1);
}

// The first pair of scan points, from above, with the line of sight above
// the terrain at `upper` and on or below it at `lower`. `on_border` instead
// marks a crossing found on the border of the DEM's valid data itself
// (`upper` is then the result).
struct Bracket {
  RayPoint upper, lower;
  bool on_border = false;
};

// Bisection steps between a valid and an invalid scan point: 2^-48 of a
// half-pixel step is far below the refinement's tolerances.
constexpr int kBorderBisections = 48;

// `valid` and `invalid` are neighbouring scan points, the line of sight
// leaving the DEM's valid data (outside it, or no data) between them, with
// `valid` above the terrain (it leaves downwards) or on or below it (it
// enters downwards). Bisects towards the border of the valid data, stopping
// at a valid point on the other side of the terrain from `valid` (a bracket
// with it). Without one, the valid point at the border is a crossing only
// when it meets the terrain to `tol` metres. False when there is no crossing
// or an inverse fails (`failed` set).
bool bracket_at_border(LineOfSight& line, RayPoint valid, RayPoint invalid, double tol,
                       Bracket& bracket, bool& failed) {
  const bool above = valid.f() > 0.0;
  for (int i = 0; i < kBorderBisections; ++i) {
    const RayPoint mid = line.at(0.5 * (valid.h + invalid.h));
    if (!mid.inverse.ok()) return !(failed = true);
    if (!mid.valid()) {
      invalid = mid;
    } else if ((mid.f() > 0.0) == above) {
      valid = mid;
    } else {
      bracket = above ? Bracket{valid, mid, false} : Bracket{mid, valid, false};
      return true;
    }
  }
  if (std::fabs(valid.f()) > tol) return false;
  bracket = {valid, valid, true};
  return true;
}

// Scans down from `upper` (at top) to `lowest` (at bottom) in `steps`
// steps. Converged when a bracket is found, else why not. A step with one
// end outside the valid data is bisected to the border, so that a crossing
// between the last (or first) valid point and the border is not skipped.
IntersectionStatus find_bracket(LineOfSight& line, const RayPoint& upper, const RayPoint& lowest,
                                int steps, double border_tol, Bracket& bracket) {
  const double top = upper.h, bottom = lowest.h;
  bool saw_valid = upper.valid(), saw_nodata = upper.terrain.status == DemStatus::NoData;
  RayPoint prev = upper;
  for (int k = 1; k <= steps; ++k) {
    const double h = k == steps ? bottom : top + (bottom - top) * k / steps;
    const RayPoint cur = k == steps ? lowest : line.at(h);
    if (!cur.inverse.ok()) return IntersectionStatus::InverseFailed;
    saw_valid = saw_valid || cur.valid();
    saw_nodata = saw_nodata || cur.terrain.status == DemStatus::NoData;
    bool failed = false;
    if (prev.valid() && cur.valid()) {
      if (prev.f() > 0.0 && cur.f() <= 0.0) {
        bracket = {prev, cur, false};
        return IntersectionStatus::Converged;
      }
    } else if (prev.valid() && prev.f() > 0.0) {  // leaves the valid data above the terrain
      if (bracket_at_border(line, prev, cur, border_tol, bracket, failed))
        return IntersectionStatus::Converged;
    } else if (cur.valid() && cur.f() <= 0.0) {  // enters it on or below the terrain
      if (bracket_at_border(line, cur, prev, border_tol, bracket, failed))
        return IntersectionStatus::Converged;
    }
    if (failed) return IntersectionStatus::InverseFailed;
    line.start_from(cur.ground);  // the bisections moved the warm start
    prev = cur;
  }
  return saw_nodata  ? IntersectionStatus::NoData
         : saw_valid ? IntersectionStatus::Missed
                     : IntersectionStatus::Outside;
}

// Done when the height matches the DEM to height_tolerance_m and replacing
// the height by the DEM's would move the image point by at most the
// inverse's pixel tolerance (so the result is "on the image point" both as
// (lon, lat, h) and as (lon, lat, DEM(lon, lat))).
double refinement_tolerance(const ImageToGround& inverse, const IntersectionOptions& options,
                            const GroundPoint& ground) {
  ImageJacobian jac;
  ground_to_image(inverse.model(), ground, jac);
  const double px_per_m = std::hypot(jac.dcol_dh, jac.drow_dh);
  return std::min(options.height_tolerance_m, px_per_m > 0.0
                                                  ? inverse.options().pixel_tolerance / px_per_m
                                                  : options.height_tolerance_m);
}

// Illinois regula falsi on f(h) = h - DEM(h) in [lower.h, upper.h], with
// bisection when the DEM has no data inside the bracket. `best` is the
// point of smallest |f| seen; false when an inverse fails.
bool refine(LineOfSight& line, const Bracket& bracket, double tol, int max_iterations,
            RayPoint& best) {
  const RayPoint &upper = bracket.upper, &lower = bracket.lower;
  best = std::fabs(lower.f()) < std::fabs(upper.f()) ? lower : upper;
  double fa = upper.f(), fb = lower.f();  // fa > 0 >= fb
  double ha = upper.h, hb = lower.h;
  line.start_from(lower.ground);
  int side = 0;
  for (int it = 0; it < max_iterations && std::fabs(best.f()) > tol; ++it) {
    double h = (ha * fb - hb * fa) / (fb - fa);
    if (!(h > std::min(ha, hb) && h < std::max(ha, hb))) h = 0.5 * (ha + hb);
    const RayPoint r = line.at(h);
    if (!r.inverse.ok()) return false;
    if (!r.valid()) {
      // No data inside the bracket: bisect towards the upper end.
      hb = 0.5 * (ha + hb);
      fb = 0.5 * fb;
      continue;
    }
    const double fr = r.f();
    if (std::fabs(fr) < std::fabs(best.f())) best = r;
    if (fr > 0.0) {
      ha = h;
      fa = fr;
      if (side == 1) fb *= 0.5;  // Illinois: halve the stale end
      side = 1;
    } else {
      hb = h;
      fb = fr;
      if (side == -1) fa *= 0.5;
      side = -1;
    }
    if (std::fabs(ha - hb) <= 1e-15 * (1.0 + std::fabs(ha))) break;
  }
  return true;
}

}  // namespace

DemIntersector::DemIntersector(const ImageToGround& inverse, const Dem& dem,
                               IntersectionOptions options)
    : inverse_(inverse), dem_(dem), options_(options) {
  if (!(options_.height_tolerance_m > 0.0))
    throw Error(ErrorKind::Usage,
                ErrorLocation().with_option("IntersectionOptions.height_tolerance_m"),
                "must be > 0, found " + std::to_string(options_.height_tolerance_m));
  if (!(options_.step_dem_pixels > 0.0))
    throw Error(ErrorKind::Usage,
                ErrorLocation().with_option("IntersectionOptions.step_dem_pixels"),
                "must be > 0, found " + std::to_string(options_.step_dem_pixels));
}

IntersectionResult DemIntersector::intersect(const ImagePoint& image) const {
  IntersectionResult res;
  res.ground = {kNaN, kNaN, kNaN};
  const auto failed = [&res](IntersectionStatus status) {
    res.status = status;
    return res;
  };
  if (!std::isfinite(image.col) || !std::isfinite(image.row))
    return failed(IntersectionStatus::InvalidInput);
  const double top = options_.max_height.value_or(dem_.max_height() + 1.0);
  const double bottom = options_.min_height.value_or(dem_.min_height() - 1.0);
  if (!std::isfinite(top) || !std::isfinite(bottom) || !(top > bottom))
    return failed(IntersectionStatus::NoData);  // a DEM without any valid height

  LineOfSight line(inverse_, dem_, image, top, res.inverse_solves);
  const RayPoint upper = line.at(top);
  const RayPoint lowest = line.at(bottom);
  if (!upper.inverse.ok() || !lowest.inverse.ok()) return failed(IntersectionStatus::InverseFailed);
  const int steps = scan_steps(dem_, options_, upper, lowest);
  line.start_from(upper.ground);
  Bracket bracket;
  const IntersectionStatus scanned =
      find_bracket(line, upper, lowest, steps, options_.height_tolerance_m, bracket);
  if (scanned != IntersectionStatus::Converged) return failed(scanned);

  RayPoint best = bracket.upper;
  if (!bracket.on_border) {
    const double tol = refinement_tolerance(inverse_, options_, bracket.upper.ground);
    if (!refine(line, bracket, tol, options_.max_refinement_iterations, best))
      return failed(IntersectionStatus::InverseFailed);
  }
  res.residual_px = best.inverse.residual_px;
  res.height_error_m = best.f();
  if (!(std::fabs(best.f()) <= options_.height_tolerance_m))
    return failed(IntersectionStatus::NotConverged);
  res.ground = {best.ground.lon, best.ground.lat, best.h};
  res.status = IntersectionStatus::Converged;
  return res;
}

void DemIntersector::intersect(std::size_t n, const double* col, const double* row, double* lon,
                               double* lat, double* height, IntersectionStatus* status) const {
  for (std::size_t i = 0; i < n; ++i) {
    const IntersectionResult r = intersect({col[i], row[i]});
    lon[i] = r.ground.lon;
    lat[i] = r.ground.lat;
    height[i] = r.ground.height;
    if (status) status[i] = r.status;
  }
}

}  // namespace rfm
