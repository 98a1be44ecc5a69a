// The geodesy the sensor models and the fit share: WGS 84 constants, the
// Earth's rotation rate, geodetic <-> Earth-centred Earth-fixed (ECEF)
// coordinates on any ellipsoid, and the longitude wrap. Metres per degree are
// in metres_per_degree.hpp.
#pragma once

#include "rfm/util/vec3.hpp"

namespace rfm {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadiansPerDegree = kPi / 180.0;

namespace wgs84 {
constexpr double kSemiMajorAxis = 6378137.0;               ///< a, metres
constexpr double kInverseFlattening = 298.257223563;       ///< 1 / f
constexpr double kEccentricitySquared = 6.69437999014e-3;  ///< e^2 = f (2 - f)
/// Rotation rate of the Earth (WGS 84 / IERS), rad/s: the ECEF frame turns
/// by it relative to an inertial one.
constexpr double kEarthRotationRate = 7.2921150e-5;
}  // namespace wgs84

/// An ellipsoid by its semi-axes, metres.
struct Ellipsoid {
  double semi_major = wgs84::kSemiMajorAxis;
  double semi_minor = wgs84::kSemiMajorAxis * (1.0 - 1.0 / wgs84::kInverseFlattening);
  /// e^2 = 1 - b^2 / a^2.
  double eccentricity_squared() const {
    return 1.0 - (semi_minor * semi_minor) / (semi_major * semi_major);
  }
};

/// Longitude and geodetic latitude (degrees), height above the ellipsoid
/// (metres).
struct Geodetic {
  double lon = 0.0, lat = 0.0, height = 0.0;
};

/// ECEF (metres) of a geodetic point: ((N + h) cos(lat) cos(lon), (N + h)
/// cos(lat) sin(lon), (N (1 - e^2) + h) sin(lat)), N the prime vertical
/// radius of curvature.
Vec3 geodetic_to_ecef(const Ellipsoid& ellipsoid, const Geodetic& point);

/// The geodetic point of an ECEF position: the latitude iterated to
/// convergence, the height as p cos(lat) + z sin(lat) - a^2 / N (stable at
/// all latitudes, p the distance from the axis).
Geodetic ecef_to_geodetic(const Ellipsoid& ellipsoid, const Vec3& ecef);

/// The outward unit normal of the ellipsoid at a geodetic longitude and
/// latitude (degrees): the gradient of the ellipsoidal height in ECEF.
Vec3 ellipsoid_normal(double lon_deg, double lat_deg);

/// Longitude in degrees brought into (-180, 180].
double wrap180(double lon_deg);

}  // namespace rfm
