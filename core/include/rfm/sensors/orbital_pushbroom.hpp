// The general orbital pushbroom (linescan) model that vendor metadata
// describe: an ephemeris and an attitude sampled over time, a line-dating
// table and per-detector look directions, in ECEF (EPSG:4978).
//
// * Time: seconds from an epoch the reader chooses (double; keep it near the
//   image so that microseconds are exact).
// * Ephemeris: ECEF position and velocity samples, interpolated by cubic
//   Hermite between the two neighbouring samples (uses both; exact for a
//   cubic, ~1e-3 m for 1 s spacing and ~2 cm for 30 s on a low orbit), or by
//   Lagrange over `lagrange_points` samples of positions and of velocities.
// * Attitude: unit quaternions (w, x, y, z) turning body vectors into ECEF,
//   spherically interpolated (SLERP) between neighbours.
// * Line dating: (row, time) pairs, piecewise linear (first-line time + line
//   period is a two-entry table); rows in GDAL's convention, continuous,
//   increasing; times increasing (forward scan) or decreasing (reverse).
// * Look directions: one body-frame vector per detector (not necessarily
//   unit), detector i seen at GDAL column first_detector_col + i; linear
//   interpolation between neighbours (exact for a straight detector array)
//   and linear extrapolation beyond the ends.
// * Corrections: velocity aberration together with light time, the way DG's
//   and ASP's models apply it: the camera sees the ground along
//   u_app = normalize(u + w_perp / c), w = V + omega_E x (P - G), with u the
//   geometric unit vector camera -> ground in ECEF, V the ECEF velocity, P the
//   camera, G the ground point (the omega term is the inertial velocity of
//   the camera relative to the ground point, i.e. aberration plus the Earth's
//   rotation during the light time).
// * Atmospheric refraction (optional), the photogrammetric form of
//   Saastamoinen's model that ASP also uses: the camera sees a ground point
//   at a nadir angle larger by d = K tan(z), z the ray's zenith angle at the
//   ground (sin z = |P| sin(a) / |G|, a the nadir angle at the camera),
//   K = 1e-6 [2335/(H-h) (1 - 0.02257 h)^5.256 - 0.8540^(H-11) (82.2 -
//   521/(H-h))], H and h the camera and ground heights in km (about 2e-6 rad,
//   a metre on the ground, at 22 degrees off nadir from 500 km).
//
// Ground -> image: the row is the root of the along-track angle between the
// ground direction (in the detector frame) and the detector line at the
// matching cross-track angle, solved by Newton/secant from the image centre
// with a bracketing scan as fallback (the root must lie where the
// ephemeris and attitude are defined). Image + height -> ground: the look ray
// intersected with the ellipsoid raised by h.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "rfm/sensors/sensor_model.hpp"

namespace rfm {

/// A rotation as a unit quaternion, scalar first.
struct Quaternion {
  double w = 1.0, x = 0.0, y = 0.0, z = 0.0;
};

/// The rotation matrix of a (normalized) quaternion: v' = q v q*.
Matrix3 rotation_matrix(const Quaternion& q);
/// The quaternion of a rotation matrix (w >= 0).
Quaternion quaternion_from_matrix(const Matrix3& m);
/// Spherical linear interpolation, the shorter way; s in [0, 1].
Quaternion slerp(const Quaternion& a, const Quaternion& b, double s);

struct EphemerisSample {
  double time = 0.0;                  ///< seconds from the model epoch
  CartesianPoint position, velocity;  ///< ECEF, m and m/s
};

struct AttitudeSample {
  double time = 0.0;
  Quaternion body_to_ecef;
};

struct LineTime {
  double row = 0.0;  ///< GDAL convention
  double time = 0.0;
};

enum class EphemerisInterpolation { Hermite, Lagrange };

/// The interpolated position (Hermite: from positions and velocities of the
/// two neighbours; Lagrange: over `lagrange_points` positions around t) of
/// samples with increasing times; beyond the ends the end pieces extrapolate.
CartesianPoint interpolate_position(const std::vector<EphemerisSample>& samples, double t,
                                    EphemerisInterpolation method, int lagrange_points = 8);
/// The velocity, linear between the two neighbouring samples.
CartesianPoint interpolate_velocity(const std::vector<EphemerisSample>& samples, double t);

struct OrbitalPushbroomData {
  int width = 0, height = 0;
  std::vector<EphemerisSample> ephemeris;  ///< increasing times
  EphemerisInterpolation ephemeris_interpolation = EphemerisInterpolation::Hermite;
  int lagrange_points = 8;
  std::vector<AttitudeSample> attitude;         ///< increasing times
  std::vector<LineTime> line_times;             ///< >= 2, increasing rows and times
  std::vector<CartesianPoint> look_directions;  ///< body frame, one per detector
  double first_detector_col = 0.5;              ///< GDAL column of detector 0
  bool velocity_aberration = true;
  /// Atmospheric refraction (Saastamoinen's model, see the header comment).
  bool atmospheric_refraction = false;

  /// Names used in errors: the file and the elements the data came from.
  std::string where = "orbital pushbroom";
  std::string ephemeris_element = "ephemeris";
  std::string attitude_element = "attitude";
  std::string line_time_element = "line dating";
  std::string look_element = "look directions";
};

class OrbitalPushbroom : public SensorModel {
 public:
  /// Checks the data: at least 2 ephemeris and attitude samples (4 for
  /// Lagrange), strictly increasing times, finite values, a line table with
  /// increasing rows and times, at least 2 look directions, a monotonic
  /// cross-track angle along the array, and the image's row centres inside
  /// the ephemeris and attitude spans. Each error names `where` and the
  /// element.
  explicit OrbitalPushbroom(OrbitalPushbroomData data);

  const char* type() const override { return "orbital_pushbroom"; }
  ImagePoint ground_to_image(const CartesianPoint& ground) const override;
  CartesianPoint image_to_ground(const ImagePoint& image, double height) const override;

  /// The time of a row (GDAL convention), linear extrapolation beyond the table.
  double time_of_row(double row) const;
  double row_of_time(double time) const;
  CartesianPoint position_at(double time) const;
  CartesianPoint velocity_at(double time) const;
  Quaternion attitude_at(double time) const;
  /// The body-frame look direction (unit) of a column.
  CartesianPoint look_direction(double col) const;
  /// The ECEF unit direction in which the camera sees image point (col, row)
  /// before any correction.
  CartesianPoint apparent_direction(const ImagePoint& image) const;

  /// Rows (GDAL convention) whose times lie in both the ephemeris and the
  /// attitude spans, plus one row of extrapolation at each end.
  double min_row() const { return min_row_; }
  double max_row() const { return max_row_; }

  const OrbitalPushbroomData& data() const { return data_; }

 private:
  // The along-track residual at a row and the column of the cross-track match.
  double along_track_residual(const CartesianPoint& ground, double ground_height, double row,
                              double* col) const;
  // The direction the camera sees (apparent) of the geometric direction u
  // from p to the ground point, and the inverse.
  CartesianPoint to_apparent(const CartesianPoint& u, const CartesianPoint& p,
                             const CartesianPoint& v, const CartesianPoint& ground,
                             double ground_height) const;
  CartesianPoint refract(const CartesianPoint& u, const CartesianPoint& p, double ground_height,
                         double ground_radius, double sign) const;
  double column_of_cross_track(double ratio) const;

  OrbitalPushbroomData data_;
  Matrix3 detector_frame_;                         // columns: detector-frame axes in the body frame
  std::vector<double> cross_ratio_, along_ratio_;  // per detector, detector frame
  bool cross_increasing_ = true;
  bool times_increase_ = true;
  double min_row_ = 0.0, max_row_ = 0.0;
};

}  // namespace rfm
