#include "rfm/util/metres_per_degree.hpp"

#include <cmath>

#include "rfm/util/geodesy.hpp"

namespace rfm {

MetresPerDegree metres_per_degree(double lat_deg, double height_m) {
  constexpr double kA = wgs84::kSemiMajorAxis;
  constexpr double kE2 = wgs84::kEccentricitySquared;
  const double phi = lat_deg * kPi / 180.0;
  const double w = 1.0 - kE2 * std::sin(phi) * std::sin(phi);
  const double prime = kA / std::sqrt(w);                         // N
  const double meridian = kA * (1.0 - kE2) / (w * std::sqrt(w));  // M
  return {(prime + height_m) * std::cos(phi) * kPi / 180.0, (meridian + height_m) * kPi / 180.0};
}

}  // namespace rfm
