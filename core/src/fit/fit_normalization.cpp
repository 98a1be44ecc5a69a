#include "rfm/fit/fit_normalization.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "fit/unwrapped_longitude.hpp"
#include "rfm/util/error.hpp"
#include "rfm/util/number_text.hpp"

namespace rfm {

namespace {

// RPC00B's fixed-width fields: offsets to a resolution, scales rounded up so
// that the normalized points stay within [-1, 1].
struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
};

// `steps` per unit (1e4: 4 decimals). Dividing by an exact power of ten
// gives the double nearest the decimal, which writers print short.
void offset_and_scale(const Range& r, double steps, bool round, double& off, double& scale) {
  off = 0.5 * (r.lo + r.hi);
  scale = 0.5 * (r.hi - r.lo);
  if (!round) return;
  off = std::round(off * steps) / steps;
  const double reach = std::max(r.hi - off, off - r.lo);
  // The tolerance keeps a range that is a whole number of steps up to
  // round-off (heights through PROJ) from being rounded one step up.
  scale = std::max(1.0, std::ceil(reach * steps - 1e-6)) / steps;
}

[[noreturn]] void no_range(const char* what, double v) {
  throw Error(ErrorKind::InvalidContent, {},
              std::string("control points: the points span no ") + what + " range (all at " +
                  format_double(v) + "); a fit needs points spread over the scene");
}

}  // namespace

Normalization normalization_from_points(const FitPoints& points, bool round) {
  if (points.empty()) throw Error(ErrorKind::InvalidContent, {}, "control points: no points given");
  const double ref = points.front().lon;
  Range lon, lat, h, col, row;
  for (const FitPoint& p : points) {
    if (!std::isfinite(p.lon) || !std::isfinite(p.lat) || !std::isfinite(p.height) ||
        !std::isfinite(p.col) || !std::isfinite(p.row))
      throw Error(ErrorKind::InvalidContent, {},
                  "control point " + (p.id.empty() ? std::string("?") : p.id) +
                      ": expected finite coordinates");
    lon.add(detail::unwrapped_longitude(p.lon, ref));
    lat.add(p.lat);
    h.add(p.height);
    col.add(p.col - kRpcToGdalPixelShift);
    row.add(p.row - kRpcToGdalPixelShift);
  }
  if (!(lon.hi > lon.lo)) no_range("longitude", points.front().lon);
  if (!(lat.hi > lat.lo)) no_range("latitude", lat.lo);
  if (!(col.hi > col.lo)) no_range("column", col.lo + kRpcToGdalPixelShift);
  if (!(row.hi > row.lo)) no_range("row", row.lo + kRpcToGdalPixelShift);
  Normalization n;
  offset_and_scale(lon, 1e4, round, n.lon_off, n.lon_scale);
  n.lon_off = detail::unwrapped_longitude(n.lon_off, 0.0);  // into (-180, 180]
  offset_and_scale(lat, 1e4, round, n.lat_off, n.lat_scale);
  offset_and_scale(h, 1.0, round, n.height_off, n.height_scale);
  // One height layer: any positive scale (the height terms are dropped).
  if (!(n.height_scale > 0.0)) n.height_scale = 1.0;
  offset_and_scale(col, 1.0, round, n.samp_off, n.samp_scale);
  offset_and_scale(row, 1.0, round, n.line_off, n.line_scale);
  return n;
}

}  // namespace rfm
