#include "rfm/util/metres_per_degree.hpp"

#include <cmath>

namespace rfm {

MetresPerDegree metres_per_degree(double lat_deg, double height_m) {
  constexpr double kPi = 3.14159265358979323846;
  constexpr double kA = 6378137.0;          // WGS84 semi-major axis
  constexpr double kE2 = 6.69437999014e-3;  // WGS84 first eccentricity squared
  const double phi = lat_deg * kPi / 180.0;
  const double w = 1.0 - kE2 * std::sin(phi) * std::sin(phi);
  const double prime = kA / std::sqrt(w);                         // N
  const double meridian = kA * (1.0 - kE2) / (w * std::sqrt(w));  // M
  return {(prime + height_m) * std::cos(phi) * kPi / 180.0, (meridian + height_m) * kPi / 180.0};
}

}  // namespace rfm
