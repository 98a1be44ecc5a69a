#include "rfm/util/geodesy.hpp"

#include <cmath>

namespace rfm {

Vec3 geodetic_to_ecef(const Ellipsoid& ellipsoid, const Geodetic& g) {
  const double a = ellipsoid.semi_major;
  const double e2 = ellipsoid.eccentricity_squared();
  const double sl = std::sin(g.lat * kRadiansPerDegree), cl = std::cos(g.lat * kRadiansPerDegree);
  const double n = a / std::sqrt(1.0 - e2 * sl * sl);
  return {(n + g.height) * cl * std::cos(g.lon * kRadiansPerDegree),
          (n + g.height) * cl * std::sin(g.lon * kRadiansPerDegree),
          (n * (1.0 - e2) + g.height) * sl};
}

Geodetic ecef_to_geodetic(const Ellipsoid& ellipsoid, const Vec3& p) {
  const double a = ellipsoid.semi_major;
  const double e2 = ellipsoid.eccentricity_squared();
  const double rho = std::hypot(p.x, p.y);
  // Fixed point of lat = atan2(z + e^2 N sin(lat), p), from the geocentric
  // latitude corrected for the flattening.
  double lat = std::atan2(p.z, rho * (1.0 - e2));
  for (int i = 0; i < 20; ++i) {
    const double s = std::sin(lat);
    const double n = a / std::sqrt(1.0 - e2 * s * s);
    const double next = std::atan2(p.z + e2 * n * s, rho);
    const bool done = std::abs(next - lat) < 1e-15;
    lat = next;
    if (done) break;
  }
  const double s = std::sin(lat), c = std::cos(lat);
  const double w = std::sqrt(1.0 - e2 * s * s);
  return {std::atan2(p.y, p.x) / kRadiansPerDegree, lat / kRadiansPerDegree,
          rho * c + p.z * s - a * w};
}

Vec3 ellipsoid_normal(double lon_deg, double lat_deg) {
  const double lon = lon_deg * kRadiansPerDegree, lat = lat_deg * kRadiansPerDegree;
  const double c = std::cos(lat);
  return {c * std::cos(lon), c * std::sin(lon), std::sin(lat)};
}

double wrap180(double d) {
  // fmod is exact, so in-range steps give the same doubles as subtracting
  // 360; non-finite values pass through (a zero denominator upstream).
  if (!std::isfinite(d) || (d <= 180.0 && d > -180.0)) return d;
  d = std::fmod(d, 360.0);
  if (d > 180.0) return d - 360.0;
  if (d <= -180.0) return d + 360.0;
  return d;
}

}  // namespace rfm
