#include "rfm/terrain/dem_intersection.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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
  if (!std::isfinite(image.col) || !std::isfinite(image.row)) {
    res.status = IntersectionStatus::InvalidInput;
    return res;
  }
  const double top = options_.max_height.value_or(dem_.max_height() + 1.0);
  const double bottom = options_.min_height.value_or(dem_.min_height() - 1.0);
  if (!std::isfinite(top) || !std::isfinite(bottom) || !(top > bottom)) {
    res.status = IntersectionStatus::NoData;  // a DEM without any valid height
    return res;
  }

  GroundPoint guess = inverse_.initial_guess(image, top);
  auto at = [&](double h) {
    RayPoint r;
    r.h = h;
    r.inverse = inverse_.solve_from(image, h, guess);
    ++res.inverse_solves;
    if (r.inverse.ok()) {
      r.ground = r.inverse.ground;
      guess = r.ground;  // warm start for the next height
      r.terrain = dem_.sample(r.ground.lon, r.ground.lat);
    }
    return r;
  };

  // Scan step from the horizontal movement of the line of sight across the
  // height range, measured in DEM pixels.
  RayPoint upper = at(top);
  const RayPoint lowest = at(bottom);
  if (!upper.inverse.ok() || !lowest.inverse.ok()) {
    res.status = IntersectionStatus::InverseFailed;
    return res;
  }
  int steps = 1000;  // when the DEM pixel positions are unknown
  {
    double x0, y0, x1, y1;
    if (dem_.to_pixel(upper.ground.lon, upper.ground.lat, x0, y0) &&
        dem_.to_pixel(lowest.ground.lon, lowest.ground.lat, x1, y1)) {
      const double d = std::hypot(x1 - x0, y1 - y0) / options_.step_dem_pixels;
      steps = static_cast<int>(std::min<double>(std::ceil(d), options_.max_scan_steps));
      steps = std::max(steps, 1);
    }
  }
  guess = upper.ground;

  bool saw_valid = upper.valid(), saw_nodata = upper.terrain.status == DemStatus::NoData;
  RayPoint lower;
  bool bracketed = false;
  RayPoint prev = upper;
  for (int k = 1; k <= steps && !bracketed; ++k) {
    const double h = k == steps ? bottom : top + (bottom - top) * k / steps;
    const RayPoint cur = k == steps ? lowest : at(h);
    if (!cur.inverse.ok()) {
      res.status = IntersectionStatus::InverseFailed;
      return res;
    }
    saw_valid = saw_valid || cur.valid();
    saw_nodata = saw_nodata || cur.terrain.status == DemStatus::NoData;
    if (prev.valid() && cur.valid() && prev.f() > 0.0 && cur.f() <= 0.0) {
      upper = prev;
      lower = cur;
      bracketed = true;
    }
    prev = cur;
  }
  if (!bracketed) {
    res.status = saw_nodata  ? IntersectionStatus::NoData
                 : saw_valid ? IntersectionStatus::Missed
                             : IntersectionStatus::Outside;
    return res;
  }

  // Illinois regula falsi on f(h) = h - DEM(h) in [lower.h, upper.h], with
  // bisection when the DEM has no data inside the bracket.
  RayPoint best = std::fabs(lower.f()) < std::fabs(upper.f()) ? lower : upper;
  // Done when the height matches the DEM to height_tolerance_m and replacing
  // the height by the DEM's would move the image point by at most the
  // inverse's pixel tolerance (so the result is "on the image point" both as
  // (lon, lat, h) and as (lon, lat, DEM(lon, lat))).
  ImageJacobian jac;
  ground_to_image(inverse_.model(), upper.ground, jac);
  const double px_per_m = std::hypot(jac.dcol_dh, jac.drow_dh);
  const double tol = std::min(
      options_.height_tolerance_m,
      px_per_m > 0.0 ? inverse_.options().pixel_tolerance / px_per_m : options_.height_tolerance_m);
  double fa = upper.f(), fb = lower.f();  // fa > 0 >= fb
  double ha = upper.h, hb = lower.h;
  guess = lower.ground;
  int side = 0;
  for (int it = 0; it < options_.max_refinement_iterations && std::fabs(best.f()) > tol; ++it) {
    double h = (ha * fb - hb * fa) / (fb - fa);
    if (!(h > std::min(ha, hb) && h < std::max(ha, hb))) h = 0.5 * (ha + hb);
    const RayPoint r = at(h);
    if (!r.inverse.ok()) {
      res.status = IntersectionStatus::InverseFailed;
      return res;
    }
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
  res.residual_px = best.inverse.residual_px;
  res.height_error_m = best.f();
  if (!(std::fabs(best.f()) <= options_.height_tolerance_m)) {
    res.status = IntersectionStatus::NotConverged;
    return res;
  }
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
