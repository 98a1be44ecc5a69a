#include "rfm/sensors/orbital_pushbroom.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include "rfm/util/error.hpp"
#include "rfm/util/geodesy.hpp"

namespace rfm {

namespace {

constexpr double kSpeedOfLight = 299792458.0;  // m/s
using wgs84::kEarthRotationRate;

std::string number(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

// The velocity of the camera relative to the ground point, in the inertial
// frame momentarily aligned with ECEF (see the header).
CartesianPoint relative_velocity(const CartesianPoint& position, const CartesianPoint& velocity,
                                 const CartesianPoint& ground) {
  const CartesianPoint omega{0.0, 0.0, kEarthRotationRate};
  return add(velocity, cross(omega, sub(position, ground)));
}

CartesianPoint perpendicular(const CartesianPoint& w, const CartesianPoint& u) {
  return sub(w, scale(u, dot(w, u)));
}

// Index k of the interval [t_k, t_k+1] holding t (clamped to the ends).
template <class Sample>
std::size_t interval_of(const std::vector<Sample>& s, double t) {
  auto it =
      std::upper_bound(s.begin(), s.end(), t, [](double v, const Sample& x) { return v < x.time; });
  std::size_t k = static_cast<std::size_t>(it - s.begin());
  if (k == 0) return 0;
  k -= 1;
  return std::min(k, s.size() - 2);
}

}  // namespace

Matrix3 rotation_matrix(const Quaternion& qi) {
  const double n = std::sqrt(qi.w * qi.w + qi.x * qi.x + qi.y * qi.y + qi.z * qi.z);
  const double w = qi.w / n, x = qi.x / n, y = qi.y / n, z = qi.z / n;
  Matrix3 m{};
  m[0] = {1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)};
  m[1] = {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)};
  m[2] = {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)};
  return m;
}

Quaternion quaternion_from_matrix(const Matrix3& m) {
  // Shepperd's method: pivot on the largest of the four squared components.
  const double tr = m[0][0] + m[1][1] + m[2][2];
  Quaternion q;
  if (tr >= m[0][0] && tr >= m[1][1] && tr >= m[2][2]) {
    const double s = 2.0 * std::sqrt(1.0 + tr);
    q = {0.25 * s, (m[2][1] - m[1][2]) / s, (m[0][2] - m[2][0]) / s, (m[1][0] - m[0][1]) / s};
  } else if (m[0][0] >= m[1][1] && m[0][0] >= m[2][2]) {
    const double s = 2.0 * std::sqrt(1.0 + m[0][0] - m[1][1] - m[2][2]);
    q = {(m[2][1] - m[1][2]) / s, 0.25 * s, (m[0][1] + m[1][0]) / s, (m[0][2] + m[2][0]) / s};
  } else if (m[1][1] >= m[2][2]) {
    const double s = 2.0 * std::sqrt(1.0 + m[1][1] - m[0][0] - m[2][2]);
    q = {(m[0][2] - m[2][0]) / s, (m[0][1] + m[1][0]) / s, 0.25 * s, (m[1][2] + m[2][1]) / s};
  } else {
    const double s = 2.0 * std::sqrt(1.0 + m[2][2] - m[0][0] - m[1][1]);
    q = {(m[1][0] - m[0][1]) / s, (m[0][2] + m[2][0]) / s, (m[1][2] + m[2][1]) / s, 0.25 * s};
  }
  if (q.w < 0) q = {-q.w, -q.x, -q.y, -q.z};
  return q;
}

Quaternion slerp(const Quaternion& a, const Quaternion& bi, double s) {
  Quaternion b = bi;
  double c = a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;
  if (c < 0) {
    b = {-b.w, -b.x, -b.y, -b.z};
    c = -c;
  }
  double wa = 1.0 - s, wb = s;
  if (c < 1.0 - 1e-12) {
    const double angle = std::acos(std::min(1.0, c));
    const double sn = std::sin(angle);
    wa = std::sin((1.0 - s) * angle) / sn;
    wb = std::sin(s * angle) / sn;
  }
  Quaternion q{wa * a.w + wb * b.w, wa * a.x + wb * b.x, wa * a.y + wb * b.y, wa * a.z + wb * b.z};
  const double n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  return {q.w / n, q.x / n, q.y / n, q.z / n};
}

namespace {

// An error naming the file and the element of `d`.
Error fail(const OrbitalPushbroomData& d, const std::string& element, const std::string& what) {
  return Error(ErrorKind::InvalidContent, ErrorLocation(d.where).with_element(element), what);
}

// Enough points for the interpolation, finite, increasing times, orbit radii.
void check_ephemeris(const OrbitalPushbroomData& d) {
  const std::size_t min_eph = d.ephemeris_interpolation == EphemerisInterpolation::Lagrange
                                  ? static_cast<std::size_t>(std::max(2, d.lagrange_points))
                                  : 2;
  if (d.ephemeris.size() < min_eph)
    throw fail(d, d.ephemeris_element,
               "expected at least " + std::to_string(min_eph) + " ephemeris points, found " +
                   std::to_string(d.ephemeris.size()));
  for (std::size_t i = 0; i < d.ephemeris.size(); ++i) {
    const EphemerisSample& e = d.ephemeris[i];
    if (!std::isfinite(e.time) || !finite(e.position) || !finite(e.velocity))
      throw fail(d, d.ephemeris_element,
                 "ephemeris point " + std::to_string(i + 1) + " has a non-finite value");
    if (i > 0 && !(e.time > d.ephemeris[i - 1].time))
      throw fail(d, d.ephemeris_element,
                 "ephemeris times out of order: point " + std::to_string(i + 1) +
                     " (t = " + number(e.time) + " s) is not after point " + std::to_string(i) +
                     " (t = " + number(d.ephemeris[i - 1].time) + " s)");
    if (norm(e.position) < 6.0e6)
      throw fail(d, d.ephemeris_element,
                 "ephemeris point " + std::to_string(i + 1) + " is not an orbit position (|P| = " +
                     number(norm(e.position)) + " m); expected ECEF metres");
  }
}

// At least 2 samples of near-unit quaternions (normalized here), increasing times.
void check_and_normalize_attitude(OrbitalPushbroomData& d) {
  if (d.attitude.size() < 2)
    throw fail(d, d.attitude_element,
               "expected at least 2 attitude samples, found " + std::to_string(d.attitude.size()));
  for (std::size_t i = 0; i < d.attitude.size(); ++i) {
    AttitudeSample& a = d.attitude[i];
    const Quaternion& q = a.body_to_ecef;
    const double n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
    if (!std::isfinite(a.time) || !std::isfinite(n) || n < 0.5 || n > 1.5)
      throw fail(d, d.attitude_element,
                 "attitude sample " + std::to_string(i + 1) + " is not a unit quaternion (norm " +
                     number(n) + ")");
    a.body_to_ecef = {q.w / n, q.x / n, q.y / n, q.z / n};
    if (i > 0 && !(a.time > d.attitude[i - 1].time))
      throw fail(d, d.attitude_element,
                 "attitude times out of order: sample " + std::to_string(i + 1) +
                     " (t = " + number(a.time) + " s) is not after sample " + std::to_string(i) +
                     " (t = " + number(d.attitude[i - 1].time) + " s)");
  }
}

// Rows increase; times increase (forward scan) or decrease (reverse scan).
// Returns whether they increase.
bool check_line_times(const OrbitalPushbroomData& d) {
  if (d.line_times.size() < 2)
    throw fail(d, d.line_time_element, "expected at least 2 (row, time) entries");
  const bool times_increase = d.line_times[1].time > d.line_times[0].time;
  for (std::size_t i = 1; i < d.line_times.size(); ++i) {
    const LineTime& a = d.line_times[i - 1];
    const LineTime& b = d.line_times[i];
    if (!(b.row > a.row) || !(times_increase ? b.time > a.time : b.time < a.time))
      throw fail(d, d.line_time_element,
                 "line dating entries out of order: entry " + std::to_string(i + 1) + " (row " +
                     number(b.row) + ", t = " + number(b.time) + " s) after (row " + number(a.row) +
                     ", t = " + number(a.time) +
                     " s); expected increasing rows and monotonic times");
  }
  return times_increase;
}

// The detector frame (z the mean look, x across the array) and each look
// direction's tangents in it.
struct DetectorGeometry {
  Matrix3 frame;
  std::vector<double> cross_ratio, along_ratio;
  bool cross_increasing = false;
};

DetectorGeometry detector_geometry(const OrbitalPushbroomData& d) {
  const auto& looks = d.look_directions;
  if (looks.size() < 2)
    throw fail(d, d.look_element,
               "expected at least 2 detectors, found " + std::to_string(looks.size()));
  for (std::size_t i = 0; i < looks.size(); ++i)
    if (!finite(looks[i]) || norm(looks[i]) == 0.0)
      throw fail(d, d.look_element,
                 "look direction of detector " + std::to_string(i) + " is zero or not finite");
  const CartesianPoint first = unit(looks.front()), last = unit(looks.back());
  const CartesianPoint z = unit(add(first, last));
  const CartesianPoint x = unit(perpendicular(sub(last, first), z));
  const CartesianPoint y = cross(z, x);
  DetectorGeometry g;
  g.frame = {{{x.x, y.x, z.x}, {x.y, y.y, z.y}, {x.z, y.z, z.z}}};
  g.cross_ratio.resize(looks.size());
  g.along_ratio.resize(looks.size());
  for (std::size_t i = 0; i < looks.size(); ++i) {
    const CartesianPoint v = transposed_times(g.frame, looks[i]);
    if (!(v.z > 0.0))
      throw fail(d, d.look_element,
                 "look direction of detector " + std::to_string(i) + " points backwards");
    g.cross_ratio[i] = v.x / v.z;
    g.along_ratio[i] = v.y / v.z;
  }
  g.cross_increasing = g.cross_ratio.back() > g.cross_ratio.front();
  for (std::size_t i = 1; i < looks.size(); ++i)
    if ((g.cross_ratio[i] > g.cross_ratio[i - 1]) != g.cross_increasing)
      throw fail(d, d.look_element,
                 "the cross-track look angle is not monotonic at detector " + std::to_string(i));
  return g;
}

// The times ti0 .. ti1 of the image's row centres must lie in the span
// t_first .. t_last of the ephemeris or attitude samples (`what`).
void check_image_in_span(const OrbitalPushbroomData& d, const std::string& element,
                         const char* what, double t_first, double t_last, int height, double ti0,
                         double ti1) {
  const double eps = 1e-6;  // s
  if (ti0 < t_first - eps || ti1 > t_last + eps)
    throw fail(d, element,
               "image rows 0.5 .. " + number(height - 0.5) + " (row centres, t = " + number(ti0) +
                   " .. " + number(ti1) + " s) are outside the " + what +
                   " span (t = " + number(t_first) + " .. " + number(t_last) + " s)");
}

}  // namespace

OrbitalPushbroom::OrbitalPushbroom(OrbitalPushbroomData data)
    : SensorModel(resolve_cartesian_crs("EPSG:4978", data.where), data.width, data.height),
      data_(std::move(data)) {
  check_ephemeris(data_);
  check_and_normalize_attitude(data_);
  times_increase_ = check_line_times(data_);
  DetectorGeometry g = detector_geometry(data_);
  detector_frame_ = g.frame;
  cross_ratio_ = std::move(g.cross_ratio);
  along_ratio_ = std::move(g.along_ratio);
  cross_increasing_ = g.cross_increasing;

  // The rows the orbit data cover, and the image inside them.
  const double t0 = std::max(data_.ephemeris.front().time, data_.attitude.front().time);
  const double t1 = std::min(data_.ephemeris.back().time, data_.attitude.back().time);
  // One row of extrapolation beyond the spans: metadata often cover the row
  // centres exactly, not the outer edges of the first and last rows.
  min_row_ = std::min(row_of_time(t0), row_of_time(t1)) - 1.0;
  max_row_ = std::max(row_of_time(t0), row_of_time(t1)) + 1.0;
  const double ta = time_of_row(0.5), tb = time_of_row(static_cast<double>(height()) - 0.5);
  const double ti0 = std::min(ta, tb), ti1 = std::max(ta, tb);
  check_image_in_span(data_, data_.ephemeris_element, "ephemeris", data_.ephemeris.front().time,
                      data_.ephemeris.back().time, height(), ti0, ti1);
  check_image_in_span(data_, data_.attitude_element, "attitude", data_.attitude.front().time,
                      data_.attitude.back().time, height(), ti0, ti1);
}

double OrbitalPushbroom::time_of_row(double row) const {
  const auto& lt = data_.line_times;
  std::size_t k = 0;
  while (k + 2 < lt.size() && row > lt[k + 1].row) ++k;
  const LineTime& a = lt[k];
  const LineTime& b = lt[k + 1];
  return a.time + (row - a.row) * (b.time - a.time) / (b.row - a.row);
}

double OrbitalPushbroom::row_of_time(double time) const {
  const auto& lt = data_.line_times;
  std::size_t k = 0;
  while (k + 2 < lt.size() && (times_increase_ ? time > lt[k + 1].time : time < lt[k + 1].time))
    ++k;
  const LineTime& a = lt[k];
  const LineTime& b = lt[k + 1];
  return a.row + (time - a.time) * (b.row - a.row) / (b.time - a.time);
}

CartesianPoint interpolate_position(const std::vector<EphemerisSample>& e, double t,
                                    EphemerisInterpolation method, int lagrange_points) {
  if (method == EphemerisInterpolation::Lagrange) {
    const std::size_t n =
        std::min(static_cast<std::size_t>(std::max(lagrange_points, 2)), e.size());
    const std::size_t k = interval_of(e, t);
    std::size_t start = k + 1 >= n / 2 ? k + 1 - n / 2 : 0;
    start = std::min(start, e.size() - n);
    CartesianPoint p{};
    for (std::size_t i = start; i < start + n; ++i) {
      double w = 1.0;
      for (std::size_t j = start; j < start + n; ++j)
        if (j != i) w *= (t - e[j].time) / (e[i].time - e[j].time);
      p = add(p, scale(e[i].position, w));
    }
    return p;
  }
  const std::size_t k = interval_of(e, t);
  const double h = e[k + 1].time - e[k].time;
  const double s = (t - e[k].time) / h;
  const double s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2,
               h11 = s3 - s2;
  return add(add(scale(e[k].position, h00), scale(e[k].velocity, h10 * h)),
             add(scale(e[k + 1].position, h01), scale(e[k + 1].velocity, h11 * h)));
}

CartesianPoint interpolate_velocity(const std::vector<EphemerisSample>& e, double t) {
  const std::size_t k = interval_of(e, t);
  const double s = (t - e[k].time) / (e[k + 1].time - e[k].time);
  return add(scale(e[k].velocity, 1.0 - s), scale(e[k + 1].velocity, s));
}

CartesianPoint OrbitalPushbroom::position_at(double t) const {
  return interpolate_position(data_.ephemeris, t, data_.ephemeris_interpolation,
                              data_.lagrange_points);
}

CartesianPoint OrbitalPushbroom::velocity_at(double t) const {
  return interpolate_velocity(data_.ephemeris, t);
}

Quaternion OrbitalPushbroom::attitude_at(double t) const {
  const auto& a = data_.attitude;
  const std::size_t k = interval_of(a, t);
  const double s = (t - a[k].time) / (a[k + 1].time - a[k].time);
  return slerp(a[k].body_to_ecef, a[k + 1].body_to_ecef, s);
}

CartesianPoint OrbitalPushbroom::look_direction(double col) const {
  const auto& looks = data_.look_directions;
  const double s = col - data_.first_detector_col;
  const double n = static_cast<double>(looks.size());
  const double i = std::clamp(std::floor(s), 0.0, n - 2.0);
  const std::size_t k = static_cast<std::size_t>(i);
  const double f = s - i;
  return unit(add(scale(looks[k], 1.0 - f), scale(looks[k + 1], f)));
}

CartesianPoint OrbitalPushbroom::apparent_direction(const ImagePoint& image) const {
  const double t = time_of_row(image.row);
  return unit(matrix_times(rotation_matrix(attitude_at(t)), look_direction(image.col)));
}

double OrbitalPushbroom::column_of_cross_track(double ratio) const {
  // Segment k whose cross ratios bracket `ratio` (end segments extrapolate),
  // then the exact position on the straight segment between the two vectors.
  const std::size_t n = cross_ratio_.size();
  std::size_t k;
  if (cross_increasing_) {
    auto it = std::upper_bound(cross_ratio_.begin(), cross_ratio_.end(), ratio);
    k = static_cast<std::size_t>(it - cross_ratio_.begin());
  } else {
    auto it = std::upper_bound(cross_ratio_.begin(), cross_ratio_.end(), ratio,
                               [](double v, double x) { return v > x; });
    k = static_cast<std::size_t>(it - cross_ratio_.begin());
  }
  k = k == 0 ? 0 : std::min(k - 1, n - 2);
  const CartesianPoint a = transposed_times(detector_frame_, data_.look_directions[k]);
  const CartesianPoint b = transposed_times(detector_frame_, data_.look_directions[k + 1]);
  const CartesianPoint d = sub(b, a);
  // (a.x + s d.x) = ratio (a.z + s d.z)
  const double s = (ratio * a.z - a.x) / (d.x - ratio * d.z);
  return data_.first_detector_col + static_cast<double>(k) + s;
}

CartesianPoint OrbitalPushbroom::refract(const CartesianPoint& u, const CartesianPoint& p,
                                         double ground_height, double ground_radius,
                                         double sign) const {
  const CartesianPoint nadir = scale(p, -1.0 / norm(p));
  const double c = std::clamp(dot(u, nadir), -1.0, 1.0);
  const double a = std::acos(c);
  if (a < 1e-12) return u;
  const CartesianPoint e = unit(sub(u, scale(nadir, c)));
  const double camera_km = height_of(p) / 1000.0, ground_km = ground_height / 1000.0;
  const double dh = camera_km - ground_km;
  if (!(dh > 1.0)) return u;  // not an orbital geometry: no correction
  const double k = 1e-6 * (2335.0 / dh * std::pow(1.0 - 0.02257 * ground_km, 5.256) -
                           std::pow(0.8540, camera_km - 11.0) * (82.2 - 521.0 / dh));
  // The ray's zenith angle where it crosses the atmosphere, at the ground:
  // sin z = |P| sin(a) / |G| (larger than a by the Earth's curvature).
  const double sz = std::min(norm(p) * std::sin(a) / ground_radius, 0.999999);
  const double tan_z = sz / std::sqrt(1.0 - sz * sz);
  const double a2 = a + sign * k * tan_z;
  return add(scale(nadir, std::cos(a2)), scale(e, std::sin(a2)));
}

CartesianPoint OrbitalPushbroom::to_apparent(const CartesianPoint& geometric,
                                             const CartesianPoint& p, const CartesianPoint& v,
                                             const CartesianPoint& ground,
                                             double ground_height) const {
  CartesianPoint u = geometric;
  if (data_.atmospheric_refraction) {
    // d depends on the apparent nadir angle: one fixed-point pass suffices
    // (d changes by ~1e-11 rad between the two).
    const double r = norm(ground);
    const CartesianPoint first = refract(u, p, ground_height, r, 1.0);
    const CartesianPoint back = refract(first, p, ground_height, r, -1.0);
    u = add(first, sub(u, back));
    u = unit(u);
  }
  if (data_.velocity_aberration) {
    const CartesianPoint w = relative_velocity(p, v, ground);
    u = unit(add(u, scale(perpendicular(w, u), 1.0 / kSpeedOfLight)));
  }
  return u;
}

double OrbitalPushbroom::along_track_residual(const CartesianPoint& ground, double ground_height,
                                              double row, double* col) const {
  const double t = time_of_row(row);
  const CartesianPoint p = position_at(t);
  CartesianPoint u = sub(ground, p);
  u = scale(u, 1.0 / norm(u));
  if (data_.velocity_aberration || data_.atmospheric_refraction)
    u = to_apparent(u, p, velocity_at(t), ground, ground_height);
  const CartesianPoint body = transposed_times(rotation_matrix(attitude_at(t)), u);
  const CartesianPoint d = transposed_times(detector_frame_, body);
  if (!(d.z > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  const double c = column_of_cross_track(d.x / d.z);
  // The detector line's along-track ratio at that column (same segment rule).
  const CartesianPoint look = transposed_times(detector_frame_, look_direction(c));
  if (col) *col = c;
  return d.y / d.z - look.y / look.z;
}

ImagePoint OrbitalPushbroom::ground_to_image(const CartesianPoint& ground) const {
  const double gh = data_.atmospheric_refraction ? height_of(ground) : 0.0;
  auto clamp_row = [&](double r) { return std::clamp(r, min_row_, max_row_); };
  double col = 0.0;
  // Newton/secant from the image centre: the residual is nearly linear in
  // the row (the along-track angle changes by about one IFOV per row).
  double r0 = clamp_row(0.5 * height());
  double f0 = along_track_residual(ground, gh, r0, &col);
  double r1 = clamp_row(r0 + 1.0);
  if (r1 == r0) r1 = clamp_row(r0 - 1.0);
  double f1 = along_track_residual(ground, gh, r1, &col);
  for (int i = 0; i < 60 && std::isfinite(f0) && std::isfinite(f1); ++i) {
    if (f1 == 0.0) return {col, r1};
    const double slope = (f1 - f0) / (r1 - r0);
    if (slope == 0.0 || !std::isfinite(slope)) break;
    const double r2 = clamp_row(r1 - f1 / slope);
    const double f2 = along_track_residual(ground, gh, r2, &col);
    if (std::abs(r2 - r1) < 1e-9) {
      if (std::isfinite(f2)) return {col, r2};
      break;
    }
    r0 = r1;
    f0 = f1;
    r1 = r2;
    f1 = f2;
  }
  // Fallback: scan the covered rows for a sign change, then Illinois.
  const int steps = 256;
  double lo = min_row_, flo = along_track_residual(ground, gh, lo, &col);
  for (int i = 1; i <= steps; ++i) {
    const double hi = min_row_ + (max_row_ - min_row_) * i / steps;
    const double fhi = along_track_residual(ground, gh, hi, &col);
    if (std::isfinite(flo) && std::isfinite(fhi) && (flo <= 0.0) != (fhi <= 0.0)) {
      double a = lo, fa = flo, b = hi, fb = fhi;
      int side = 0;
      for (int it = 0; it < 200 && std::abs(b - a) > 1e-9; ++it) {
        const double c = (a * fb - b * fa) / (fb - fa);
        const double fc = along_track_residual(ground, gh, c, &col);
        if ((fc <= 0.0) == (fb <= 0.0)) {
          b = c;
          fb = fc;
          if (side == -1) fa *= 0.5;
          side = -1;
        } else {
          a = c;
          fa = fc;
          if (side == 1) fb *= 0.5;
          side = 1;
        }
      }
      const double r = 0.5 * (a + b);
      along_track_residual(ground, gh, r, &col);
      return {col, r};
    }
    lo = hi;
    flo = fhi;
  }
  throw Error(ErrorKind::Numerical, data_.where,
              "the ground point (" + number(ground.x) + ", " + number(ground.y) + ", " +
                  number(ground.z) +
                  ") is not imaged at any time of the ephemeris and attitude spans "
                  "(rows " +
                  number(min_row_) + " .. " + number(max_row_) + ")");
}

CartesianPoint OrbitalPushbroom::image_to_ground(const ImagePoint& image, double h) const {
  const double t = time_of_row(image.row);
  if (image.row < min_row_ || image.row > max_row_)
    throw Error(ErrorKind::Numerical,
                ErrorLocation(data_.where).with_element(data_.ephemeris_element),
                "image row " + number(image.row) + " (t = " + number(t) +
                    " s) is outside the ephemeris and attitude spans (rows " + number(min_row_) +
                    " .. " + number(max_row_) + ")");
  const CartesianPoint p = position_at(t);
  const CartesianPoint seen =
      unit(matrix_times(rotation_matrix(attitude_at(t)), look_direction(image.col)));
  if (!data_.velocity_aberration && !data_.atmospheric_refraction)
    return intersect_height_surface(crs(), p, seen, h, true);
  const CartesianPoint v = velocity_at(t);
  // Undo the aberration, then the refraction; the light-time term needs the
  // ground point, so iterate (it changes the ray by ~1e-7 rad; converged
  // after 2-3 passes).
  CartesianPoint ground = intersect_height_surface(crs(), p, seen, h, true);
  CartesianPoint u = seen;
  for (int i = 0; i < 4; ++i) {
    CartesianPoint g = seen;
    if (data_.velocity_aberration) {
      const CartesianPoint w = relative_velocity(p, v, ground);
      g = unit(sub(seen, scale(perpendicular(w, u), 1.0 / kSpeedOfLight)));
    }
    u = g;
    if (data_.atmospheric_refraction) g = refract(g, p, h, norm(ground), -1.0);
    ground = intersect_height_surface(crs(), p, g, h, true);
  }
  return ground;
}

}  // namespace rfm
